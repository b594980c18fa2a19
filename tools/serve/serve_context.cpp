// Shared state of `artisan serve` (serve_context.h).
#include "serve/serve_context.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "artisan/core/error.h"
#include "artisan/mesh/mesh.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/workspace_scene.h"
#include "artisan/scan_pictures.h"

namespace artisan::tools::serve {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// The cached value of `key`, made by `make()` outside the lock when missing
/// (two requests may make it at once; the first stored wins).
template <class Key, class T, class Make>
std::shared_ptr<const T> cached(std::mutex& mutex,
                                std::map<Key, std::shared_ptr<const T>>& cache, const Key& key,
                                Make make) {
    {
        std::lock_guard<std::mutex> lock(mutex);
        const auto it = cache.find(key);
        if (it != cache.end()) return it->second;
    }
    auto value = std::make_shared<const T>(make());
    std::lock_guard<std::mutex> lock(mutex);
    return cache.emplace(key, std::move(value)).first->second;
}

}  // namespace

std::vector<std::uint8_t> mesh_bytes(const Points3& V, const Normals3& N, const Faces3& F) {
    const std::uint32_t nv = std::uint32_t(V.rows()), nf = std::uint32_t(F.rows());
    std::vector<std::uint8_t> out(12 + 24 * std::size_t(nv) + 12 * std::size_t(nf));
    std::memcpy(out.data(), "AMSH", 4);
    std::memcpy(out.data() + 4, &nv, 4);
    std::memcpy(out.data() + 8, &nf, 4);
    auto* p = reinterpret_cast<float*>(out.data() + 12);
    for (std::uint32_t i = 0; i < nv; ++i)
        for (int c = 0; c < 3; ++c) *p++ = float(V(i, c));
    for (std::uint32_t i = 0; i < nv; ++i)
        for (int c = 0; c < 3; ++c) *p++ = float(N(i, c));
    auto* q = reinterpret_cast<std::uint32_t*>(p);
    for (std::uint32_t f = 0; f < nf; ++f)
        for (int c = 0; c < 3; ++c) *q++ = std::uint32_t(F(f, c));
    return out;
}

std::vector<std::uint8_t> edge_bytes(const Mesh& mesh, double crease_deg) {
    const double crease = crease_deg * M_PI / 180.0;
    std::vector<float> xyz;
    for (const auto e : mesh.edges()) {
        if (!mesh.is_boundary(e) && std::abs(mesh.calc_dihedral_angle(e)) <= crease) continue;
        const auto h = mesh.halfedge_handle(e, 0);
        for (const auto v : {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h)})
            for (int c = 0; c < 3; ++c) xyz.push_back(float(mesh.point(v)[c]));
    }
    const std::uint32_t n = std::uint32_t(xyz.size() / 6);
    std::vector<std::uint8_t> out(8 + 4 * xyz.size());
    std::memcpy(out.data(), "AEDG", 4);
    std::memcpy(out.data() + 4, &n, 4);
    std::memcpy(out.data() + 8, xyz.data(), 4 * xyz.size());
    return out;
}

ServeContext::ServeContext(ServeOptions options) : options_(std::move(options)) {
    ws_ = std::make_unique<modeldb::Workspace>(options_.workspace);
    directory_ = ws_->directory();
    const modeldb::ModelDatabase db(options_.db, {.create = false, .read_only = true});
    models_ = json::array();
    for (const modeldb::ModelInfo& m : db.list())
        models_.push_back({{"name", m.name},
                           {"vertices", m.vertices},
                           {"faces", m.faces},
                           {"resolution_m", m.resolution_m},
                           {"diameter_m", m.diameter_m},
                           {"source_kind", m.source_kind}});
    jobs_ = std::make_unique<RecognitionJobs>(options_.artisan, [this](const JobState& job) {
        with_workspace([&](modeldb::Workspace& ws) { ws.fail_run(job.run_id, job.error); });
    });
}

ServeContext::~ServeContext() = default;

json ServeContext::models_json() const { return models_; }

bool ServeContext::has_model(const std::string& name) const {
    return std::any_of(models_.begin(), models_.end(),
                       [&](const json& m) { return m["name"] == name; });
}

std::shared_ptr<const std::vector<std::uint8_t>> ServeContext::model_edges(const std::string& name) {
    if (!has_model(name)) throw ApiError(404, fmt::format("no model '{}' in {}", name, options_.db));
    return cached(cache_mutex_, model_edges_, name, [&] {
        const modeldb::ModelDatabase db(options_.db, {.create = false, .read_only = true});
        const modeldb::ModelRecord rec = db.load(name, false);
        // The detailed (CAD) surface when stored: its outline is the model's own.
        return edge_bytes(rec.detail.n_faces() > 0 ? rec.detail : rec.mesh, 25.0);
    });
}

std::shared_ptr<const ScanView> ServeContext::scan_view(std::int64_t scan_id) {
    return cached(cache_mutex_, scan_views_, scan_id, [&] {
        const std::optional<modeldb::ScanRecord> rec =
            with_workspace([&](modeldb::Workspace& ws) { return ws.scan(scan_id); });
        if (!rec) throw ApiError(404, fmt::format("no scan {}", scan_id));
        const SceneInput in = read_scene_input((directory_ / rec->path).string());
        ScanView view;
        if (in.cloud) {
            const ScanPictures pictures = scan_pictures(*in.cloud);
            view.range_png = pictures.range.encode();
            view.intensity_png = pictures.intensity.encode();
        }
        const ProcessedScene scene = process_input(in, ProcessSceneParams{});
        view.mesh = mesh_bytes(scene.surface.points, scene.points.normals, scene.surface.faces);
        view.resolution_m = scene.resolution_m;
        view.vertices = std::size_t(scene.surface.points.rows());
        view.faces = std::size_t(scene.surface.faces.rows());
        return view;
    });
}

std::shared_ptr<const ProcessedScene> ServeContext::run_scene(std::int64_t run_id) {
    return cached(cache_mutex_, run_scenes_, run_id, [&] {
        const RunSceneSpec spec = with_workspace([&](modeldb::Workspace& ws) {
            const std::optional<modeldb::RunRecord> run = ws.run(run_id);
            if (!run) throw ApiError(404, fmt::format("no run {}", run_id));
            return run_scene_spec(ws, *run);
        });
        return process_run_scene(spec);
    });
}

}  // namespace artisan::tools::serve
