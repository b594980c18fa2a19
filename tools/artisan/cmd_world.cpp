// artisan world list|decide|refine|fit|undo|export --workspace W: the
// operator's decisions on recognized objects, and the world model of the
// accepted ones for robot planners (glTF 2).
#include <fmt/format.h>

#include <iostream>
#include <limits>
#include <vector>
#include <memory>
#include <nlohmann/json.hpp>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/edit_detection.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/modeldb/workspace.h"
#include "artisan/workspace_scene.h"
#include "artisan/world_export.h"
#include "common/cli.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

using nlohmann::json;

}  // namespace

json detection_json(const modeldb::DetectionRecord& d) {
    return {{"id", d.id},
            {"run_id", d.run_id},
            {"rank", d.rank},
            {"model", d.found.model},
            {"score", d.found.score},
            {"found_pose", pose_to_json(d.found.pose)},
            {"pose", pose_to_json(d.pose())},
            {"decision", modeldb::to_string(d.decision)},
            {"adjusted", d.adjusted_pose.has_value()},
            {"adjusted_how", d.adjusted_how},
            {"fit", d.fit_json.empty() ? json(nullptr) : json::parse(d.fit_json, nullptr, false)},
            {"details", json::parse(d.found.details_json, nullptr, false)},
            {"version", d.version},
            {"changed_utc", d.changed_utc}};
}

json history_json(const modeldb::HistoryEntry& h) {
    return {{"id", h.id},           {"at_utc", h.at_utc},   {"action", h.action},
            {"detection_id", h.detection_id}, {"summary", h.summary}, {"undone", h.undone}};
}

namespace {

modeldb::Workspace open_workspace(const std::string& path, bool write) {
    return modeldb::Workspace(path, {.create = false, .read_only = !write});
}

modeldb::DetectionRecord find_detection(const modeldb::Workspace& ws, std::int64_t id) {
    const std::optional<modeldb::DetectionRecord> d = ws.detection(id);
    if (!d) throw InputError(fmt::format("{}: no detection {}", ws.path().string(), id));
    return *d;
}

/// The model record of a detection, from the run's database or `db`.
modeldb::ModelRecord detection_model(const modeldb::Workspace& ws,
                                     const modeldb::DetectionRecord& d, const std::string& db) {
    const modeldb::RunRecord run = *ws.run(d.run_id);
    const std::string path = db.empty() ? run.db_path : db;
    modeldb::ModelDatabase mdb(path, {.create = false, .read_only = true});
    if (!mdb.find(d.found.model))
        throw InputError(fmt::format("{}: no model '{}'", path, d.found.model));
    return mdb.load(d.found.model, false);
}

void print_detection(const modeldb::DetectionRecord& d) {
    const Eigen::Vector3d t = d.pose().topRightCorner<3, 1>();
    std::cout << fmt::format("{:>5}  run {:<3} {:<14} score {:.3f}  {:<8}{}  t ({:.3f}, {:.3f}, "
                             "{:.3f}) m{}\n",
                             d.id, d.run_id, d.found.model, d.found.score,
                             modeldb::to_string(d.decision),
                             d.adjusted_pose ? " (" + d.adjusted_how + ")" : std::string(),
                             t.x(), t.y(), t.z(), d.fit_json.empty() ? "" : "  [fit]");
}

struct WorldCmd {
    std::string workspace, db, out, surface = "cad", decision;
    std::int64_t detection = 0;
    int limit = 20;
    std::vector<double> translate{0, 0, 0}, rotate{0, 0, 0};
    bool json = false;
};

int run_list(const WorldCmd& o) {
    const modeldb::Workspace ws = open_workspace(o.workspace, false);
    const auto dets = ws.detections();
    if (o.json) {
        json j = json::array();
        for (const auto& d : dets) j.push_back(detection_json(d));
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    if (dets.empty()) std::cout << o.workspace << ": no detections\n";
    for (const auto& d : dets) print_detection(d);
    return 0;
}

int run_decide(const WorldCmd& o) {
    modeldb::Workspace ws = open_workspace(o.workspace, true);
    const modeldb::DetectionRecord d =
        ws.decide(o.detection, modeldb::parse_decision(o.decision));
    if (o.json)
        std::cout << detection_json(d).dump(2) << "\n";
    else
        print_detection(d);
    return 0;
}

int run_nudge(const WorldCmd& o) {
    modeldb::Workspace ws = open_workspace(o.workspace, true);
    const modeldb::DetectionRecord d = find_detection(ws, o.detection);
    const Eigen::Matrix4d pose =
        nudged(d.pose(), Eigen::Vector3d(o.translate[0], o.translate[1], o.translate[2]),
               Eigen::Vector3d(o.rotate[0], o.rotate[1], o.rotate[2]));
    const modeldb::DetectionRecord after = ws.adjust_pose(d.id, pose, "nudge", d.version);
    if (o.json)
        std::cout << detection_json(after).dump(2) << "\n";
    else
        std::cout << fmt::format("detection {}: {}\n", d.id, ws.history(1)[0].summary);
    return 0;
}

/// What refine and fit work on: the detection, its model and its run's scene.
struct Target {
    modeldb::DetectionRecord d;
    modeldb::ModelRecord model;
    ProcessedScene scene;
};
Target target(const modeldb::Workspace& ws, const WorldCmd& o) {
    modeldb::DetectionRecord d = find_detection(ws, o.detection);
    modeldb::ModelRecord model = detection_model(ws, d, o.db);
    ProcessedScene scene = run_scene(ws, *ws.run(d.run_id));
    return {std::move(d), std::move(model), std::move(scene)};
}

int run_refine(const WorldCmd& o) {
    modeldb::Workspace ws = open_workspace(o.workspace, true);
    const auto [d, model, scene] = target(ws, o);
    const RefinedPose r = refine_pose(model, d.pose(), scene);
    const modeldb::DetectionRecord after = ws.adjust_pose(d.id, r.pose, "icp", d.version);
    const json j = {{"detection", detection_json(after)},
                    {"matched_fraction", r.matched_fraction},
                    {"rms_m", r.rms_m},
                    {"iterations", r.iterations}};
    if (o.json)
        std::cout << j.dump(2) << "\n";
    else
        std::cout << fmt::format("detection {}: ICP matched {:.1f} % of the model, rms {}, {} "
                                 "iterations; {}\n",
                                 d.id, 100 * r.matched_fraction, format_length(r.rms_m),
                                 r.iterations, ws.history(1)[0].summary);
    return 0;
}

int run_fit(const WorldCmd& o) {
    modeldb::Workspace ws = open_workspace(o.workspace, true);
    const auto [d, model, scene] = target(ws, o);
    const json fit = fit_cylinder_dimensions(model, d.pose(), scene);
    ws.set_fit(d.id, fit.dump(), d.version);
    if (o.json)
        std::cout << fit.dump(2) << "\n";
    else
        std::cout << fmt::format(
            "detection {} ({}): cylinder radius {} length {} (the model's: {} x {}), rms {}, "
            "{} of {} points, {}\n",
            d.id, d.found.model, format_length(fit["radius_m"]), format_length(fit["length_m"]),
            format_length(fit["model_radius_m"]), format_length(fit["model_length_m"]),
            format_length(fit["rms_m"]), fit["inliers"].get<int>(),
            fit["considered"].get<int>(), fit["status"].get<std::string>());
    return 0;
}

int run_undo(const WorldCmd& o) {
    modeldb::Workspace ws = open_workspace(o.workspace, true);
    const std::optional<modeldb::HistoryEntry> h = ws.undo();
    if (o.json) {
        std::cout << (h ? json{{"undone", h->id}, {"action", h->action},
                               {"detection_id", h->detection_id}, {"summary", h->summary}}
                        : json{{"undone", nullptr}})
                         .dump(2)
                  << "\n";
        return 0;
    }
    if (!h)
        std::cout << o.workspace << ": nothing to undo\n";
    else
        std::cout << fmt::format("undone: {} of detection {} ({})\n", h->action,
                                 h->detection_id, h->summary);
    return 0;
}

int run_history(const WorldCmd& o) {
    const modeldb::Workspace ws = open_workspace(o.workspace, false);
    const auto entries = ws.history(o.limit == 0 ? std::numeric_limits<int>::max() : o.limit);
    if (o.json) {
        json j = json::array();
        for (const auto& h : entries) j.push_back(history_json(h));
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    for (const auto& h : entries)
        std::cout << fmt::format("{:>6}  {}  {:<7} detection {:<5} {}{}\n", h.id, h.at_utc,
                                 h.action, h.detection_id, h.summary, h.undone ? "  (undone)" : "");
    return 0;
}

int run_export(const WorldCmd& o) {
    const modeldb::Workspace ws = open_workspace(o.workspace, false);
    const WorldExportReport r = export_world(ws, o.out, {.db = o.db, .surface = o.surface});
    if (o.json) {
        std::cout << r.json.dump(2) << "\n";
        return 0;
    }
    std::cout << fmt::format("{}: {} accepted object(s), {} mesh(es); buffer {}, summary {}\n",
                             r.gltf.string(), r.objects, r.meshes,
                             r.bin.empty() ? std::string("none") : r.bin.string(),
                             r.summary.string());
    return 0;
}

}  // namespace

void add_world_commands(CLI::App& app, Actions& actions) {
    CLI::App* world = app.add_subcommand(
        "world", "the operator's decisions on detections recorded in a workspace, and the "
                 "world model of the accepted ones (glTF 2)");
    world->require_subcommand(1);
    auto add = [&](const char* name, const char* help, int (*run)(const WorldCmd&)) {
        auto o = std::make_shared<WorldCmd>();
        CLI::App* s = world->add_subcommand(name, help);
        s->add_option("--workspace", o->workspace, "workspace file")->required();
        s->add_flag("--json", o->json, "print JSON");
        actions.emplace_back(s, [o, run] { return run(*o); });
        return std::make_pair(s, o);
    };
    add("list", "every detection with its decision, newest run last", run_list);
    {
        auto [s, o] = add("decide", "accept or reject a detection", run_decide);
        s->add_option("--detection", o->detection, "detection id (see `world list`)")->required();
        s->add_option("decision", o->decision, "accepted, rejected or pending")->required();
    }
    {
        auto [s, o] = add("nudge", "move and turn a detection's pose by hand", run_nudge);
        s->add_option("--detection", o->detection, "detection id")->required();
        s->add_option("--translate", o->translate, "x,y,z in the sensor frame, m")
            ->delimiter(',')
            ->expected(3);
        s->add_option("--rotate", o->rotate,
                      "rx,ry,rz about the sensor's axes through the model's origin, degrees")
            ->delimiter(',')
            ->expected(3);
    }
    {
        auto [s, o] = add("refine", "refine a detection's pose by ICP against its run's scene",
                          run_refine);
        s->add_option("--detection", o->detection, "detection id")->required();
        s->add_option("--db", o->db, "model database (default: the run's)");
    }
    {
        auto [s, o] = add("fit",
                          "fit a cylinder (radius and length, metres) to the scene points a "
                          "detected pipe or cylinder covers, and store it with the decision",
                          run_fit);
        s->add_option("--detection", o->detection, "detection id")->required();
        s->add_option("--db", o->db, "model database (default: the run's)");
    }
    {
        auto [s, o] = add("history", "the latest changes, newest first", run_history);
        s->add_option("--limit", o->limit, "changes to show (0 = all)")
            ->check(CLI::NonNegativeNumber)
            ->capture_default_str();
    }
    add("undo", "reverse the latest decision, pose adjustment or fit not yet undone", run_undo);
    {
        auto [s, o] = add("export",
                          "write the accepted objects as a glTF 2 scene (one named node per "
                          "object, meshes stored once) with a JSON summary beside it",
                          run_export);
        s->add_option("--out", o->out, "the .gltf file (its buffer: .bin, summary: .json)")
            ->required();
        s->add_option("--db", o->db, "model database for the meshes (default: each run's)");
        s->add_option("--surface", o->surface,
                      "cad: the imported CAD surface when stored; remeshed: the model's mesh")
            ->check(CLI::IsMember({"cad", "remeshed"}))
            ->capture_default_str();
    }
}

}  // namespace artisan::tools
