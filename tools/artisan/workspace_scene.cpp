// A workspace's scans as files and processed scenes (workspace_scene.h).
#include "artisan/workspace_scene.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/modeldb/model_database.h"

namespace artisan::tools {

namespace fs = std::filesystem;

fs::path scan_file(const modeldb::Workspace& ws, const modeldb::ScanRecord& scan) {
    return ws.directory() / scan.path;
}

std::string workspace_relative(const fs::path& directory, const fs::path& file) {
    std::error_code ec;
    const fs::path dir = fs::weakly_canonical(directory, ec);
    const fs::path abs = fs::weakly_canonical(fs::absolute(file), ec);
    const fs::path rel = abs.lexically_relative(dir);
    if (ec || rel.empty() || *rel.begin() == ".." || rel.is_absolute())
        throw InputError(fmt::format("{}: outside the workspace directory {}", file.string(),
                                     dir.string()));
    return rel.generic_string();
}

modeldb::ScanRecord scan_record(const fs::path& directory, const fs::path& file,
                                SceneInput* input) {
    modeldb::ScanRecord s;
    s.path = workspace_relative(directory, file);
    const fs::path abs = directory / s.path;
    SceneInput in = read_scene_input(abs.string());
    s.sha256 = modeldb::sha256_file(abs);
    if (in.image) {
        s.width = in.image->width();
        s.height = in.image->height();
        s.sensor_to_world = in.image->sensor_to_world.matrix();
    } else if (in.cloud) {
        s.width = in.cloud->width;
        s.height = in.cloud->height;
        s.sensor_to_world = in.cloud->sensor_to_world.matrix();
    }
    if (input) *input = std::move(in);
    return s;
}

nlohmann::json process_params_json(const ProcessSceneParams& p) {
    return {{"subsample", p.grid.subsample},
            {"max_edge_ratio", p.grid.max_edge_ratio},
            {"max_incidence_deg", p.max_incidence_deg},
            {"min_component_vertices", p.min_component_vertices},
            {"smooth_iterations", p.taubin.iterations}};
}

RunSceneSpec run_scene_spec(const modeldb::Workspace& ws, const modeldb::RunRecord& run) {
    const std::optional<modeldb::ScanRecord> scan = ws.scan(run.scan_id);
    if (!scan) throw InputError(fmt::format("{}: run {} has no scan", ws.path().string(), run.id));
    RunSceneSpec spec{scan_file(ws, *scan), {}};
    if (run.roi_id) {
        const std::optional<modeldb::RoiRecord> r = ws.roi(*run.roi_id);
        if (r) spec.params.grid.roi = {r->x0, r->y0, r->x1, r->y1};
    }
    const nlohmann::json result = nlohmann::json::parse(run.result_json, nullptr, false);
    if (result.is_object() && result.contains("subsample") && result["subsample"].is_number())
        spec.params.grid.subsample = std::max(1, result["subsample"].get<int>());
    const nlohmann::json params = nlohmann::json::parse(run.params_json, nullptr, false);
    if (params.is_object() && params.contains("process") && params["process"].is_object()) {
        const nlohmann::json& p = params["process"];
        ProcessSceneParams& q = spec.params;
        q.grid.subsample = std::max(1, p.value("subsample", q.grid.subsample));
        q.grid.max_edge_ratio = p.value("max_edge_ratio", q.grid.max_edge_ratio);
        q.max_incidence_deg = p.value("max_incidence_deg", q.max_incidence_deg);
        q.min_component_vertices = p.value("min_component_vertices", q.min_component_vertices);
        q.taubin.iterations = p.value("smooth_iterations", q.taubin.iterations);
    }
    return spec;
}

ProcessedScene process_run_scene(const RunSceneSpec& spec) {
    return process_input(read_scene_input(spec.file.string()), spec.params);
}

}  // namespace artisan::tools
