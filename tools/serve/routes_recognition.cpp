// Recognition from the page: POST /api/recognize, GET /api/jobs/ID,
// GET /api/runs, GET /api/runs/ID.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "artisan/world_export.h"
#include "serve/api.h"

namespace artisan::tools::serve {

using nlohmann::json;

namespace {

json run_json(const modeldb::RunRecord& r) {
    return {{"id", r.id},
            {"scan_id", r.scan_id},
            {"roi_id", r.roi_id ? json(*r.roi_id) : json(nullptr)},
            {"db_path", r.db_path},
            {"models", r.models},
            {"params", json::parse(r.params_json, nullptr, false)},
            {"status", r.status},
            {"message", r.message},
            {"started_utc", r.started_utc},
            {"finished_utc", r.finished_utc}};
}

/// The models a request names: a list of known names, or "all".
std::vector<std::string> requested_models(const json& body, const ServeContext& ctx) {
    if (!body.contains("models")) throw ApiError(400, "missing field 'models' (a list, or \"all\")");
    const json& m = body["models"];
    if (m.is_string() && m == "all") return {};
    if (!m.is_array() || m.empty())
        throw ApiError(400, "field 'models' must be a non-empty list of model names, or \"all\"");
    std::vector<std::string> names;
    for (const json& n : m) {
        if (!n.is_string()) throw ApiError(400, "field 'models' must hold model names (strings)");
        if (!ctx.has_model(n.get<std::string>()))
            throw ApiError(400, fmt::format("no model '{}' in {}", n.get<std::string>(),
                                            ctx.options().db));
        names.push_back(n.get<std::string>());
    }
    return names;
}

json start_recognition(ServeContext& ctx, const json& body) {
    const std::int64_t scan_id = int_field(body, "scan_id");
    const std::optional<std::int64_t> roi_id = optional_int(body, "roi_id");
    const std::vector<std::string> models = requested_models(body, ctx);
    const std::int64_t seed = int_field(body, "seed", 1);
    const double fraction = number_field(body, "scene_fraction", 0.1);
    if (!(fraction > 0 && fraction <= 1))
        throw ApiError(400, "field 'scene_fraction' must be in (0, 1]");
    if (seed < 0) throw ApiError(400, "field 'seed' must be >= 0");
    std::vector<std::string> args;
    const modeldb::RunRecord run = ctx.with_workspace([&](modeldb::Workspace& ws) {
        const std::optional<modeldb::ScanRecord> scan = ws.scan(scan_id);
        if (!scan) throw ApiError(404, fmt::format("no scan {}", scan_id));
        args = {"recognize", "--db", ctx.options().db, "--scene",
                (ctx.directory() / scan->path).string(), "--seed", std::to_string(seed),
                "--scene-fraction", fmt::format("{}", fraction), "--workspace",
                ws.path().string()};
        if (models.empty())
            args.push_back("--all");
        else
            args.insert(args.end(), {"--models", fmt::format("{}", fmt::join(models, ","))});
        if (roi_id) {
            const std::optional<modeldb::RoiRecord> r = ws.roi(*roi_id);
            if (!r || r->scan_id != scan_id)
                throw ApiError(400, fmt::format("region {} is not one of scan {}'s", *roi_id,
                                                scan_id));
            args.insert(args.end(), {"--roi", fmt::format("{},{},{},{}", r->x0, r->y0, r->x1,
                                                          r->y1)});
        }
        modeldb::RunRecord r;
        r.scan_id = scan_id;
        r.roi_id = roi_id;
        r.db_path = std::filesystem::absolute(ctx.options().db).string();
        r.models = models.empty() ? std::string("*") : fmt::format("{}", fmt::join(models, ","));
        r.params_json = json{{"seed", seed}, {"scene_fraction", fraction}, {"from", "serve"}}.dump();
        return ws.begin_run(r);
    });
    args.insert(args.end(), {"--workspace-run", std::to_string(run.id)});
    const std::int64_t job = ctx.jobs().submit(run.id, args);
    return {{"job_id", job}, {"run_id", run.id}};
}

}  // namespace

void add_recognition_routes(httplib::Server& server, ServeContext& ctx) {
    server.Post("/api/recognize",
                json_route([&ctx](const httplib::Request& req, httplib::Response& res) {
                    const json out = start_recognition(ctx, body_object(req));
                    res.status = 202;
                    return out;
                }));
    server.Get(R"(/api/jobs/(\d+))",
               json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                   const auto s = ctx.jobs().state(path_id(req));
                   if (!s) throw ApiError(404, fmt::format("no job {}", path_id(req)));
                   return s->to_json();
               }));
    server.Get("/api/runs", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                   json out = json::array();
                   ctx.with_workspace([&](modeldb::Workspace& ws) {
                       for (const auto& r : ws.runs()) out.push_back(run_json(r));
                   });
                   return out;
               }));
    server.Get(R"(/api/runs/(\d+))",
               json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                   const std::int64_t id = path_id(req);
                   return ctx.with_workspace([&](modeldb::Workspace& ws) {
                       const auto r = ws.run(id);
                       if (!r) throw ApiError(404, fmt::format("no run {}", id));
                       json j = run_json(*r);
                       j["detections"] = json::array();
                       for (const auto& d : ws.detections(id))
                           j["detections"].push_back(detection_json(d));
                       return j;
                   });
               }));
}

}  // namespace artisan::tools::serve
