#include "eval_library.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/import/import_mesh.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/spin/compute_spin_images.h"

namespace artisan::eval {

std::vector<ManifestEntry> read_manifest(const std::filesystem::path& dir) {
    const std::filesystem::path path = dir / "models.json";
    std::ifstream in(path);
    if (!in) throw FormatError(path.string() + ": cannot open the model list");
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw FormatError(path.string() + ": " + e.what());
    }
    if (!doc.is_array())
        throw FormatError(path.string() + ": expected a JSON array of models");
    std::vector<ManifestEntry> entries;
    for (const auto& m : doc) {
        if (!m.contains("name") || !m.contains("file") || !m.contains("unit"))
            throw FormatError(path.string() +
                              ": a model lacks name, file or unit");
        ManifestEntry e{m.at("name").get<std::string>(),
                        m.at("file").get<std::string>(),
                        m.at("unit").get<std::string>(),
                        m.value("role", std::string("model"))};
        if (e.role != "model" && e.role != "clutter")
            throw FormatError(path.string() + ": " + e.name + " has role '" +
                              e.role + "' (expected model or clutter)");
        entries.push_back(std::move(e));
    }
    return entries;
}

Mesh import_entry(const std::filesystem::path& dir, const ManifestEntry& e) {
    import::ImportParams ip;
    ip.unit = e.unit;
    return import::import_mesh(dir / e.file, ip).mesh;
}

LibraryModel build_library_model(const std::filesystem::path& dir,
                                 const ManifestEntry& e, int threads,
                                 bool cad_detail, const ModelStackParams& stack) {
    const auto t0 = Clock::now();
    LibraryModel m;
    m.name = e.name;
    m.cad = import_entry(dir, e);
    m.cad_vertices = mesh_vertices(m.cad);
    RemeshResult rem = remesh_isotropic(m.cad, RemeshParams{});
    OrientedPoints op = make_oriented_points(rem.mesh);
    SpinImageParams sp;
    sp.bin_size_m = rem.after.median_m;
    m.rec.name = e.name;
    m.rec.faces = mesh_faces(rem.mesh);
    m.rec.stack = compute_model_stack(op, m.rec.faces, sp, stack, threads);
    m.rec.points = std::move(op);
    m.rec.params = sp;
    m.rec.resolution_m = rem.after.median_m;
    if (cad_detail) {
        m.rec.detail_vertices = m.cad_vertices;
        m.rec.detail_faces = mesh_faces(m.cad);
    }
    m.build_s = seconds_since(t0);
    return m;
}

std::vector<ClutterShape> load_clutter_shapes(
    const std::filesystem::path& dir) {
    std::vector<ClutterShape> shapes;
    for (const ManifestEntry& e : read_manifest(dir)) {
        if (e.role != "clutter") continue;
        ClutterShape s;
        s.name = e.name;
        s.mesh = import_entry(dir, e);
        s.vertices = mesh_vertices(s.mesh);
        shapes.push_back(std::move(s));
    }
    return shapes;
}

}  // namespace artisan::eval
