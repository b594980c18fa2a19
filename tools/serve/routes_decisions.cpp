// The operator's decisions: GET /api/detections[/ID], POST
// /api/detections/ID/decision|pose|nudge|refine|fit, POST /api/undo,
// GET /api/history, GET /api/world, POST /api/export.
#include <fmt/format.h>

#include <Eigen/Geometry>

#include "artisan/core/error.h"
#include "artisan/edit_detection.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/workspace_scene.h"
#include "artisan/world_export.h"
#include "common/pose_json.h"
#include "serve/api.h"

namespace artisan::tools::serve {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

modeldb::DetectionRecord detection_or_404(modeldb::Workspace& ws, std::int64_t id) {
    const auto d = ws.detection(id);
    if (!d) throw ApiError(404, fmt::format("no detection {}", id));
    return *d;
}

Eigen::Vector3d vec3_field(const json& b, const char* name) {
    if (!b.contains(name) || b[name].is_null()) return Eigen::Vector3d::Zero();
    const json& v = b[name];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number())
        throw ApiError(400, fmt::format("field '{}' must be three numbers", name));
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

modeldb::ModelRecord load_model(const ServeContext& ctx, const std::string& name) {
    const modeldb::ModelDatabase db(ctx.options().db, {.create = false, .read_only = true});
    if (!db.find(name)) throw ApiError(404, fmt::format("no model '{}' in {}", name, ctx.options().db));
    return db.load(name, false);
}

/// The current state of a detection a long computation starts from (outside
/// the workspace lock; the change names its version, so a concurrent change
/// makes it a 409).
modeldb::DetectionRecord snapshot(ServeContext& ctx, std::int64_t id,
                                  std::optional<std::int64_t> if_version) {
    const modeldb::DetectionRecord d =
        ctx.with_workspace([&](modeldb::Workspace& ws) { return detection_or_404(ws, id); });
    if (if_version && *if_version != d.version)
        throw modeldb::VersionConflict(fmt::format(
            "detection {} is at version {}, not {} (changed by another client)", id, d.version,
            *if_version));
    return d;
}

json refine(ServeContext& ctx, std::int64_t id, const json& body) {
    const modeldb::DetectionRecord d = snapshot(ctx, id, optional_int(body, "if_version"));
    const auto scene = ctx.run_scene(d.run_id);
    const RefinedPose r = refine_pose(load_model(ctx, d.found.model), d.pose(), *scene);
    const modeldb::DetectionRecord after = ctx.with_workspace(
        [&](modeldb::Workspace& ws) { return ws.adjust_pose(id, r.pose, "icp", d.version); });
    return {{"detection", detection_json(after)},
            {"matched_fraction", r.matched_fraction},
            {"rms_m", r.rms_m},
            {"iterations", r.iterations}};
}

json fit(ServeContext& ctx, std::int64_t id, const json& body) {
    const std::string kind = string_field(body, "kind", "cylinder");
    if (kind != "cylinder")
        throw ApiError(400, "field 'kind': the scale-parameterized models are: cylinder");
    const modeldb::DetectionRecord d = snapshot(ctx, id, optional_int(body, "if_version"));
    const auto scene = ctx.run_scene(d.run_id);
    const json f = fit_cylinder_dimensions(load_model(ctx, d.found.model), d.pose(), *scene);
    const modeldb::DetectionRecord after = ctx.with_workspace(
        [&](modeldb::Workspace& ws) { return ws.set_fit(id, f.dump(), d.version); });
    return {{"detection", detection_json(after)}, {"fit", f}};
}

json world(modeldb::Workspace& ws) {
    json out = json::array();
    for (const modeldb::DetectionRecord& d : ws.accepted()) {
        const modeldb::RunRecord run = *ws.run(d.run_id);
        json j = detection_json(d);
        j["model_to_world"] = pose_to_json(model_to_world(d, *ws.scan(run.scan_id)));
        out.push_back(std::move(j));
    }
    return out;
}

/// POST /api/export writes into the workspace directory's exports/ folder,
/// by a plain file name: the page cannot replace a scan or any other file.
json export_route(ServeContext& ctx, const json& body) {
    const std::string out = string_field(body, "out", "world.gltf");
    const std::string surface = string_field(body, "surface", "cad");
    const fs::path name(out);
    if (out.empty() || name.has_parent_path() || name.is_absolute() || out == "." ||
        out == ".." || name.extension() != ".gltf")
        throw ApiError(403, out + ": give a file name ending in .gltf (it is written to the "
                                  "workspace's exports/ folder)");
    const fs::path dir = ctx.directory() / "exports";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw ApiError(500, dir.string() + ": cannot be created: " + ec.message());
    return ctx.with_workspace([&](modeldb::Workspace& ws) {
        // Under the lock: the export is one consistent state of the decisions.
        const WorldExportReport r =
            export_world(ws, dir / name, {.db = ctx.options().db, .surface = surface});
        json j = r.json;
        j["gltf"] = (fs::path("exports") / name).generic_string();
        return j;
    });
}

}  // namespace

void add_decision_routes(httplib::Server& server, ServeContext& ctx) {
    server.Get("/api/detections", json_route([&ctx](const httplib::Request& req,
                                                    httplib::Response&) {
                   std::optional<std::int64_t> run;
                   if (req.has_param("run")) {
                       try {
                           run = std::stoll(req.get_param_value("run"));
                       } catch (const std::exception&) {
                           throw ApiError(400, "parameter 'run' must be a run id");
                       }
                   }
                   json out = json::array();
                   ctx.with_workspace([&](modeldb::Workspace& ws) {
                       for (const auto& d : ws.detections(run)) out.push_back(detection_json(d));
                   });
                   return out;
               }));
    server.Get(R"(/api/detections/(\d+))",
               json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                   return ctx.with_workspace([&](modeldb::Workspace& ws) {
                       return detection_json(detection_or_404(ws, path_id(req)));
                   });
               }));
    server.Post(R"(/api/detections/(\d+)/decision)",
                json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                    const json b = body_object(req);
                    const modeldb::Decision decision =
                        modeldb::parse_decision(string_field(b, "decision"));
                    return ctx.with_workspace([&](modeldb::Workspace& ws) {
                        const std::int64_t id = path_id(req);
                        detection_or_404(ws, id);
                        return detection_json(ws.decide(id, decision, optional_int(b, "if_version")));
                    });
                }));
    server.Post(R"(/api/detections/(\d+)/pose)",
                json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                    const json b = body_object(req);
                    if (!b.contains("pose")) throw ApiError(400, "missing field 'pose'");
                    const Eigen::Matrix4d pose = pose_from_json(b["pose"], "field 'pose'").matrix();
                    const std::string how = string_field(b, "how", "set");
                    return ctx.with_workspace([&](modeldb::Workspace& ws) {
                        const std::int64_t id = path_id(req);
                        detection_or_404(ws, id);
                        return detection_json(
                            ws.adjust_pose(id, pose, how, optional_int(b, "if_version")));
                    });
                }));
    server.Post(R"(/api/detections/(\d+)/nudge)",
                json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                    const json b = body_object(req);
                    const Eigen::Vector3d t = vec3_field(b, "translate_m");
                    const Eigen::Vector3d r = vec3_field(b, "rotate_deg");
                    if (t.norm() > 10 || r.cwiseAbs().maxCoeff() > 180)
                        throw ApiError(400, "a nudge moves at most 10 m and turns at most 180 deg");
                    return ctx.with_workspace([&](modeldb::Workspace& ws) {
                        const modeldb::DetectionRecord d = detection_or_404(ws, path_id(req));
                        const auto v = optional_int(b, "if_version");
                        return detection_json(
                            ws.adjust_pose(d.id, nudged(d.pose(), t, r), "nudge", v ? v : d.version));
                    });
                }));
    server.Post(R"(/api/detections/(\d+)/refine)",
                json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                    return refine(ctx, path_id(req),
                                  req.body.empty() ? json::object() : body_object(req));
                }));
    server.Post(R"(/api/detections/(\d+)/fit)",
                json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                    return fit(ctx, path_id(req),
                               req.body.empty() ? json::object() : body_object(req));
                }));
    server.Post("/api/undo", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                    return ctx.with_workspace([&](modeldb::Workspace& ws) {
                        const auto h = ws.undo();
                        if (!h) return json{{"undone", nullptr}};
                        return json{{"undone", h->id},
                                    {"action", h->action},
                                    {"detection", detection_json(*ws.detection(h->detection_id))},
                                    {"summary", h->summary}};
                    });
                }));
    server.Get("/api/history", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                   json out = json::array();
                   ctx.with_workspace([&](modeldb::Workspace& ws) {
                       for (const auto& h : ws.history(200)) out.push_back(history_json(h));
                   });
                   return out;
               }));
    server.Get("/api/world", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                   return ctx.with_workspace([](modeldb::Workspace& ws) { return world(ws); });
               }));
    server.Post("/api/export", json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                    return export_route(ctx, req.body.empty() ? json::object() : body_object(req));
                }));
}

}  // namespace artisan::tools::serve
