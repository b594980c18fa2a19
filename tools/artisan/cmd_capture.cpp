// artisan capture SCAN --name NAME --db DB: the object in one scan's region of
// interest becomes a model of the library.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "artisan/capture_model.h"
#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/scene_input.h"
#include "common/cli.h"

namespace artisan::tools {
namespace {

struct CaptureOptions {
    std::string scan, db, name;
    ProcessOptions process;
    CaptureParams params;
    bool replace = false;
    bool json = false;
    bool quiet = false;
};

int run_capture(CaptureOptions& o) {
    CaptureParams p = o.params;
    p.process = resolve(o.process);
    if (o.name.empty()) throw UsageError("--name must not be empty");
    // Refuse an existing name before any work; the insert checks again.
    // (Read-write: a database of an older schema is migrated, as the insert
    // below would.)
    if (!o.replace && std::filesystem::exists(o.db) &&
        modeldb::ModelDatabase(o.db, {.create = false}).find(o.name))
        throw InputError(fmt::format(
            "model '{}' already exists in {} (use --replace)", o.name, o.db));
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&](const std::string& stage) {
        if (!o.quiet) std::cerr << fmt::format("{}: {}...\n", o.name, stage);
    };
    const SceneInput in = read_scene_input(o.scan);
    CaptureReport r;
    modeldb::ModelRecord rec =
        capture_model(in, o.name, o.process.roi, p, r, progress);
    progress("write");
    modeldb::ModelDatabase db(o.db);
    db.insert(rec, {.replace = o.replace, .on_stage = {}});
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    const auto& info = rec.info;
    if (o.json) {
        std::cout << nlohmann::json{
                         {"name", info.name},
                         {"db", o.db},
                         {"scan", info.source_path},
                         {"sha256", info.source_sha256},
                         {"roi", o.process.roi},
                         {"vertices", info.vertices},
                         {"faces", info.faces},
                         {"resolution_m", info.resolution_m},
                         {"diameter_m", info.diameter_m},
                         {"hausdorff_m", info.hausdorff_m},
                         {"spin_params", params_key(rec.stacks[0].params)},
                         {"seconds", secs},
                         {"report", nlohmann::json::parse(info.report_json)}}
                         .dump(2)
                  << "\n";
        return kExitOk;
    }
    std::cout << fmt::format(
        "{}: captured from {} ({}): {} vertices processed at {}{}, {} kept; "
        "remeshed to {} vertices, {} faces, resolution {} (target {}), "
        "Hausdorff {}; {} spin images; diameter {}; {:.2f} s\n",
        info.name, o.scan,
        o.process.roi.empty() ? "whole scan" : "region " + o.process.roi,
        r.region_vertices, format_length(r.scan_resolution_m),
        p.remove_planes ? fmt::format(", {} on support planes and {} in small "
                                      "patches removed",
                                      r.plane_vertices, r.patch_vertices)
                        : std::string(),
        r.kept_vertices, info.vertices, info.faces,
        format_length(info.resolution_m), format_length(info.target_edge_m),
        format_length(info.hausdorff_m), rec.stacks[0].images.rows(),
        format_length(info.diameter_m), secs);
    return kExitOk;
}

}  // namespace

void add_capture_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<CaptureOptions>();
    CLI::App* sub = app.add_subcommand(
        "capture",
        "capture the object in a scan's region of interest as a model: "
        "process, remove the support plane, remesh, spin stack, store");
    sub->add_option("SCAN", o->scan,
                    "the scan: .arimg, organized .pcd, range-grid .ply or a "
                    ".ply mesh (the model is kept in its frame)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--db", o->db, "model database file (created if missing)")
        ->required();
    sub->add_option("--name", o->name, "model name")->required();
    add_process_options(sub, o->process);
    sub->add_flag("--remove-planes", o->params.remove_planes,
                  "remove the region's largest plane (the floor or table the "
                  "object stands on)");
    sub->add_option("--max-planes", o->params.max_planes,
                    "planes removed with --remove-planes, largest first")
        ->capture_default_str()
        ->check(CLI::Range(1, 10));
    sub->add_option("--min-plane-share", o->params.min_plane_share,
                    "share (0-1) of the region's points a removed plane needs")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    sub->add_option("--resolution", o->params.remesh.target_edge_m,
                    "target edge length in metres (default: about "
                    "--target-vertices vertices, never finer than the scan)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--target-vertices", o->params.remesh.target_vertices,
                    "vertex count aimed at when --resolution is not given")
        ->capture_default_str()
        ->check(CLI::Range(4, 5000000));
    sub->add_option("--image-width", o->params.spin.image_width_bins,
                    "spin-image width in bins")
        ->capture_default_str()
        ->check(CLI::Range(2, 256));
    sub->add_option("--support-angle", o->params.spin.support_angle_deg,
                    "spin-image support angle in degrees")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 180.0));
    sub->add_option("--threads", o->params.threads,
                    "threads for spin images (0 = all cores)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1024));
    sub->add_flag("--replace", o->replace, "replace a model of the same name");
    sub->add_flag("--json", o->json, "print a JSON report");
    sub->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
    actions.emplace_back(sub, [o] { return run_capture(*o); });
}

}  // namespace artisan::tools
