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
#include "common/png_canvas.h"

namespace artisan::tools::serve {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Range per pixel of a scan (NaN = no return), and its intensity (empty =
/// none).
struct Pixels {
    int width = 0, height = 0;
    std::vector<float> range, intensity;
};

Pixels pixels_of(const SceneInput& in) {
    Pixels p;
    if (in.image) {
        p.width = in.image->width();
        p.height = in.image->height();
        p.range = in.image->range_m;
        p.intensity = in.image->intensity;
    } else if (in.cloud) {
        p.width = in.cloud->width;
        p.height = in.cloud->height;
        p.range.resize(std::size_t(in.cloud->points.rows()));
        for (Eigen::Index i = 0; i < in.cloud->points.rows(); ++i)
            p.range[std::size_t(i)] =
                float((in.cloud->points.row(i).transpose() - in.cloud->sensor_origin).norm());
        p.intensity = in.cloud->intensity;
    }
    return p;
}

/// Grey levels 255 (lowest value) to 40 (highest) over the finite values,
/// black where there is none; `invert` = false maps the highest to white.
std::vector<std::uint8_t> grey_png(int w, int h, const std::vector<float>& v, bool near_bright) {
    PngCanvas c(std::max(w, 1), std::max(h, 1), 0);
    float lo = INFINITY, hi = -INFINITY;
    for (float x : v)
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    const float span = hi > lo ? hi - lo : 1.0f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float r = v[std::size_t(y) * std::size_t(w) + std::size_t(x)];
            if (!std::isfinite(r)) continue;
            const float t = (r - lo) / span;
            const auto g = std::uint8_t(40 + 215 * (near_bright ? 1 - t : t));
            c.set(x, y, g, g, g);
        }
    return c.encode();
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

std::vector<std::uint8_t> edge_bytes(const Points3& V, const Faces3& F, double crease_deg) {
    // Each undirected edge with the faces on its sides.
    std::map<std::pair<int, int>, std::array<int, 2>> sides;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3);
            auto [it, fresh] = sides.try_emplace({std::min(a, b), std::max(a, b)},
                                                 std::array<int, 2>{int(f), -1});
            if (!fresh) it->second[1] = int(f);
        }
    std::vector<Eigen::Vector3d> normal(std::size_t(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
        normal[std::size_t(f)] = (b - a).cross(c - a).normalized();
    }
    const double crease_cos = std::cos(crease_deg * M_PI / 180.0);
    std::vector<float> xyz;
    for (const auto& [e, f] : sides) {
        const bool outline = f[1] < 0 || !(normal[std::size_t(f[0])].dot(
                                               normal[std::size_t(f[1])]) >= crease_cos);
        if (!outline) continue;
        for (int v : {e.first, e.second})
            for (int c = 0; c < 3; ++c) xyz.push_back(float(V(v, c)));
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
    {
        std::lock_guard<std::mutex> lock(cache_mutex_);
        const auto it = model_meshes_.find(name);
        if (it != model_meshes_.end()) return it->second;
    }
    if (!has_model(name)) throw ApiError(404, fmt::format("no model '{}' in {}", name, options_.db));
    const modeldb::ModelDatabase db(options_.db, {.create = false, .read_only = true});
    const modeldb::ModelRecord rec = db.load(name, false);
    // The detailed (CAD) surface when stored: its outline is the model's own.
    const Mesh& mesh = rec.detail.n_faces() > 0 ? rec.detail : rec.mesh;
    auto bytes = std::make_shared<const std::vector<std::uint8_t>>(
        edge_bytes(mesh_vertices(mesh), mesh_faces(mesh), 25.0));
    std::lock_guard<std::mutex> lock(cache_mutex_);
    return model_meshes_.emplace(name, bytes).first->second;
}

std::shared_ptr<const ScanView> ServeContext::scan_view(std::int64_t scan_id) {
    {
        std::lock_guard<std::mutex> lock(cache_mutex_);
        const auto it = scan_views_.find(scan_id);
        if (it != scan_views_.end()) return it->second;
    }
    const std::optional<modeldb::ScanRecord> rec =
        with_workspace([&](modeldb::Workspace& ws) { return ws.scan(scan_id); });
    if (!rec) throw ApiError(404, fmt::format("no scan {}", scan_id));
    const SceneInput in = read_scene_input((directory_ / rec->path).string());
    auto view = std::make_shared<ScanView>();
    const Pixels px = pixels_of(in);
    view->width = px.width;
    view->height = px.height;
    if (px.width > 0) {
        view->range_png = grey_png(px.width, px.height, px.range, true);
        view->intensity_png = grey_png(px.width, px.height,
                                       px.intensity.empty() ? px.range : px.intensity,
                                       px.intensity.empty());
    }
    const ProcessedScene scene = process_input(in, ProcessSceneParams{});
    view->mesh = mesh_bytes(scene.surface.points, scene.points.normals, scene.surface.faces);
    view->resolution_m = scene.resolution_m;
    view->vertices = std::size_t(scene.surface.points.rows());
    view->faces = std::size_t(scene.surface.faces.rows());
    std::lock_guard<std::mutex> lock(cache_mutex_);
    return scan_views_.emplace(scan_id, view).first->second;
}

std::shared_ptr<const ProcessedScene> ServeContext::run_scene(std::int64_t run_id) {
    {
        std::lock_guard<std::mutex> lock(cache_mutex_);
        const auto it = run_scenes_.find(run_id);
        if (it != run_scenes_.end()) return it->second;
    }
    const RunSceneSpec spec = with_workspace([&](modeldb::Workspace& ws) {
        const std::optional<modeldb::RunRecord> run = ws.run(run_id);
        if (!run) throw ApiError(404, fmt::format("no run {}", run_id));
        return run_scene_spec(ws, *run);
    });
    auto scene = std::make_shared<const ProcessedScene>(process_run_scene(spec));
    std::lock_guard<std::mutex> lock(cache_mutex_);
    return run_scenes_.emplace(run_id, scene).first->second;
}

}  // namespace artisan::tools::serve
