// Recording a recognition run in a workspace (record_run.h).
#include "artisan/record_run.h"

#include <fmt/format.h>

#include "artisan/core/error.h"
#include "artisan/workspace_scene.h"
#include "common/pose_json.h"

namespace artisan::tools {

using nlohmann::json;

std::vector<modeldb::FoundObject> found_objects(const json& report) {
    std::vector<modeldb::FoundObject> out;
    for (const char* list : {"detections", "ambiguous"}) {
        if (!report.contains(list)) continue;
        for (const json& d : report.at(list)) {
            json details = d;
            details.erase("pose");
            if (std::string(list) == "ambiguous") details["turn_ambiguous"] = true;
            out.push_back({d.at("model").get<std::string>(),
                           pose_from_json(d.at("pose"), "the recognize report").matrix(),
                           d.at("score").get<double>(), details.dump()});
        }
    }
    return out;
}

modeldb::RunRecord record_run(const RunToRecord& where, const std::string& scene,
                              const std::optional<PixelRect>& roi, const std::string& db,
                              const std::string& models, const json& params,
                              const json& report) {
    modeldb::Workspace ws(where.workspace);
    const modeldb::ScanRecord scan = ws.add_scan(scan_record(ws.directory(), scene));
    std::int64_t run_id = where.run_id;
    if (run_id == 0) {
        modeldb::RunRecord r;
        r.scan_id = scan.id;
        if (roi) {
            const PixelRect p = resolve_roi(*roi, scan.width, scan.height);
            r.roi_id = ws.add_roi({.scan_id = scan.id, .x0 = p.x0, .y0 = p.y0, .x1 = p.x1,
                                   .y1 = p.y1})
                           .id;
        }
        r.db_path = std::filesystem::absolute(db).string();
        r.models = models;
        r.params_json = params.dump();
        run_id = ws.begin_run(r).id;
    } else {
        const std::optional<modeldb::RunRecord> r = ws.run(run_id);
        if (!r || r->scan_id != scan.id)
            throw InputError(fmt::format("{}: run {} is not a run of {}", where.workspace.string(),
                                         run_id, scene));
    }
    try {
        return ws.finish_run(run_id, report.dump(), found_objects(report));
    } catch (const std::exception& e) {
        ws.fail_run(run_id, e.what());
        throw;
    }
}

}  // namespace artisan::tools
