#include "artisan/mesh/mesh_io.h"

#include <bit>
#include <cstdint>
#include <fstream>

#include "artisan/core/error.h"

namespace artisan {

static_assert(std::endian::native == std::endian::little,
              "write_ply writes little-endian PLY with native stores");

void write_ply(const std::filesystem::path& path, const Points3& points,
               const Faces3& faces, const Normals3& normals,
               const std::vector<float>& intensity) {
    const std::string file = path.string();
    const Eigen::Index n = points.rows();
    const bool with_n = normals.rows() > 0, with_i = !intensity.empty();
    if (with_n && normals.rows() != n)
        throw InputError(file + ": " + std::to_string(normals.rows()) +
                         " normals for " + std::to_string(n) + " points");
    if (with_i && Eigen::Index(intensity.size()) != n)
        throw InputError(file + ": " + std::to_string(intensity.size()) +
                         " intensities for " + std::to_string(n) + " points");
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            if (faces(f, k) < 0 || faces(f, k) >= n)
                throw InputError(
                    file + ": face " + std::to_string(f) +
                    " has vertex index " + std::to_string(faces(f, k)) +
                    " out of range (" + std::to_string(n) + " points)");
    std::ofstream os(path, std::ios::binary);
    if (!os) throw FormatError(file + ": cannot open for writing");
    os << "ply\nformat binary_little_endian 1.0\ncomment artisan, units: "
          "metres\n"
       << "element vertex " << n << "\n"
       << "property double x\nproperty double y\nproperty double z\n";
    if (with_n)
        os << "property double nx\nproperty double ny\nproperty double nz\n";
    if (with_i) os << "property float intensity\n";
    if (faces.rows() > 0)
        os << "element face " << faces.rows()
           << "\nproperty list uchar int vertex_indices\n";
    os << "end_header\n";
    auto put = [&os](const auto& v) {
        os.write(reinterpret_cast<const char*>(&v), sizeof v);
    };
    for (Eigen::Index i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) put(double(points(i, a)));
        if (with_n)
            for (int a = 0; a < 3; ++a) put(double(normals(i, a)));
        if (with_i) put(intensity[std::size_t(i)]);
    }
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
        put(std::uint8_t(3));
        for (int k = 0; k < 3; ++k) put(std::int32_t(faces(f, k)));
    }
    if (!os) throw FormatError(file + ": write failed (disk full?)");
}

void write_mesh_ply(const std::filesystem::path& path, const Mesh& mesh,
                    const Normals3& normals) {
    write_ply(path, mesh_vertices(mesh), mesh_faces(mesh), normals);
}

}  // namespace artisan
