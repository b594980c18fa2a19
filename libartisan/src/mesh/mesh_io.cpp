#include "artisan/mesh/mesh_io.h"

#include <cstdint>
#include <fstream>

#include "artisan/core/error.h"

namespace artisan {

void write_mesh_ply(const std::filesystem::path& path, const Mesh& mesh,
                    const Normals3& normals) {
    const bool with_normals = normals.rows() > 0;
    if (with_normals &&
        normals.rows() != static_cast<Eigen::Index>(mesh.n_vertices()))
        throw InputError(path.string() + ": " + std::to_string(normals.rows()) +
                         " normals for " + std::to_string(mesh.n_vertices()) +
                         " vertices");
    std::ofstream os(path, std::ios::binary);
    if (!os) throw FormatError(path.string() + ": cannot open for writing");
    os << "ply\nformat binary_little_endian 1.0\ncomment artisan mesh, units: "
          "metres\n"
       << "element vertex " << mesh.n_vertices() << "\n"
       << "property double x\nproperty double y\nproperty double z\n";
    if (with_normals)
        os << "property double nx\nproperty double ny\nproperty double nz\n";
    os << "element face " << mesh.n_faces()
       << "\nproperty list uchar int vertex_indices\n"
       << "end_header\n";
    for (auto vh : mesh.vertices()) {
        const auto& p = mesh.point(vh);
        double xyz[3] = {p[0], p[1], p[2]};
        os.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
        if (with_normals) {
            double n[3] = {normals(vh.idx(), 0), normals(vh.idx(), 1),
                           normals(vh.idx(), 2)};
            os.write(reinterpret_cast<const char*>(n), sizeof n);
        }
    }
    for (auto fh : mesh.faces()) {
        std::uint8_t three = 3;
        os.write(reinterpret_cast<const char*>(&three), 1);
        for (auto vh : mesh.fv_range(fh)) {
            std::int32_t i = vh.idx();
            os.write(reinterpret_cast<const char*>(&i), sizeof i);
        }
    }
    if (!os) throw FormatError(path.string() + ": write failed (disk full?)");
}

}  // namespace artisan
