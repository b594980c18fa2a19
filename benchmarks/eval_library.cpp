#include "eval_library.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/import/import_mesh.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/edge_length_stats.h"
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
        if (m.contains("to_model")) {
            const auto& t = m.at("to_model");
            if (!t.is_array() || t.size() != 4)
                throw FormatError(path.string() + ": " + e.name + ": to_model must be 4 x 4");
            for (int r = 0; r < 4; ++r) {
                if (!t[std::size_t(r)].is_array() || t[std::size_t(r)].size() != 4)
                    throw FormatError(path.string() + ": " + e.name + ": to_model must be 4 x 4");
                for (int c = 0; c < 4; ++c) e.to_model(r, c) = t[std::size_t(r)][std::size_t(c)].get<double>();
            }
            const Eigen::Matrix3d R = e.to_model.topLeftCorner<3, 3>();
            if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
                R.determinant() < 0 ||
                (e.to_model.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
                throw FormatError(path.string() + ": " + e.name + ": to_model is not rigid");
        }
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

namespace {

/// The recognizer's model of `surface`, as `artisan import` builds it.
RecognitionModel recognition_model(const std::string& name, const Mesh& surface, int threads,
                                   bool detail, const ModelStackParams& stack,
                                   const RemeshParams& remesh = {}) {
    RecognitionModel rec;
    RemeshResult rem = remesh_isotropic(surface, remesh);
    OrientedPoints op = make_oriented_points(rem.mesh);
    SpinImageParams sp;
    sp.bin_size_m = rem.after.median_m;
    rec.name = name;
    rec.faces = mesh_faces(rem.mesh);
    rec.stack = compute_model_stack(op, rec.faces, sp, stack, threads);
    rec.points = std::move(op);
    rec.params = sp;
    rec.resolution_m = rem.after.median_m;
    if (detail) {
        rec.detail_vertices = mesh_vertices(surface);
        rec.detail_faces = mesh_faces(surface);
    }
    return rec;
}

}  // namespace

LibraryModel build_library_model(const std::filesystem::path& dir,
                                 const ManifestEntry& e, int threads,
                                 bool cad_detail, const ModelStackParams& stack) {
    const auto t0 = Clock::now();
    LibraryModel m;
    m.name = e.name;
    m.cad = import_entry(dir, e);
    m.cad_vertices = mesh_vertices(m.cad);
    m.rec = recognition_model(e.name, m.cad, threads, cad_detail, stack);
    m.build_s = seconds_since(t0);
    return m;
}

void use_captured_model(LibraryModel& m, const std::filesystem::path& dir,
                        const ManifestEntry& e, int threads, const ModelStackParams& stack) {
    const auto t0 = Clock::now();
    Mesh captured = import_entry(dir, e);
    const Eigen::Isometry3d T(e.to_model);
    for (auto vh : captured.vertices()) {
        const auto& p = captured.point(vh);
        const Eigen::Vector3d q = T * Eigen::Vector3d(p[0], p[1], p[2]);
        captured.set_point(vh, {q.x(), q.y(), q.z()});
    }
    // As `artisan merge --db` remeshes (captured_record()): an edge for about
    // 3000 vertices, never finer than the captured surface's own median edge
    // (merge bounds it by its voxel, which that edge is about).
    RemeshParams rp;
    rp.target_edge_m = std::max(edge_length_stats(captured).median_m,
                                default_target_edge_length(captured, rp.target_vertices));
    m.rec = recognition_model(m.name, captured, threads, true, stack, rp);
    m.build_s = seconds_since(t0);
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
