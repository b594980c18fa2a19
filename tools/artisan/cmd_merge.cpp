// artisan merge VIEW... --poses poses.json --out model.ply: registered scans
// of one object merged into one mesh, and on request into the library.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/merge_scans.h"
#include "artisan/mesh/mesh_io.h"
#include "artisan/scene_input.h"
#include "common/cli.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

struct MergeOptions {
    std::vector<std::string> views;
    std::string poses, out, db, name;
    ProcessOptions process;
    MergeScansParams params;
    bool no_carve = false;
    bool no_taper = false;
    bool replace = false;
    bool json = false;
    bool quiet = false;
};

nlohmann::json merge_json(const MergedScans& M, const MergeOptions& o, double seconds) {
    const VolumetricMerge& v = M.merge;
    nlohmann::json views = nlohmann::json::array();
    for (std::size_t k = 0; k < M.files.size(); ++k)
        views.push_back({{"file", M.files[k]},
                         {"pose", pose_to_json(M.to_first[k])},
                         {"scan_resolution_m", M.views[k].scan_resolution_m},
                         {"vertices", M.views[k].kept_vertices},
                         {"plane_vertices", M.views[k].plane_vertices}});
    return {{"out", o.out},
            {"views", views},
            {"voxel_m", v.voxel_m},
            {"truncation_m", v.truncation_m},
            {"min_weight", o.params.volume.min_weight},
            {"carve", !o.no_carve},
            {"taper_behind", !o.no_taper},
            {"band_voxels", v.band_voxels},
            {"observed_voxels", v.observed_voxels},
            {"meshed_cells", v.meshed_cells},
            {"dropped_faces", v.dropped_faces},
            {"vertices", v.points.rows()},
            {"faces", v.faces.rows()},
            {"seconds",
             {{"views", M.seconds_views},
              {"lines_of_sight", v.seconds_sight},
              {"band", v.seconds_band},
              {"integrate", v.seconds_integrate},
              {"extract", v.seconds_extract},
              {"total", seconds}}}};
}

int run_merge(MergeOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    // --threads bounds every parallel loop, the nested ones too.
    std::optional<tbb::global_control> limit;
    if (o.params.capture.threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism,
                      std::size_t(o.params.capture.threads));
    if (o.db.empty() != o.name.empty()) throw UsageError("--db and --name go together");
    MergeScansParams p = o.params;
    p.capture.process = resolve(o.process);
    p.volume.carve = !o.no_carve;
    p.volume.taper_behind = !o.no_taper;
    if (!o.db.empty() && !o.replace && std::filesystem::exists(o.db) &&
        modeldb::ModelDatabase(o.db, {.create = false}).find(o.name))
        throw InputError(fmt::format("model '{}' already exists in {} (use --replace)", o.name,
                                     o.db));
    const std::vector<Eigen::Isometry3d> poses = read_view_poses(o.poses, o.views);
    auto progress = [&](const std::string& line) {
        if (!o.quiet) std::cerr << line << "\n";
    };
    const MergedScans M = merge_scans(o.views, poses, p, progress);
    // The model first (it may fail); then the mesh file and the database
    // entry, the file removed again if the entry cannot be written.
    std::optional<modeldb::ModelRecord> rec;
    if (!o.db.empty()) {
        CaptureReport r;
        rec = merged_record(M, o.name, o.process.roi, p, r, [&](const std::string& s) {
            progress(fmt::format("{}: {}", o.name, s));
        });
    }
    const std::filesystem::path tmp = o.out + ".tmp";
    try {
        write_ply(tmp, M.merge.points, M.merge.faces);
        if (rec) modeldb::ModelDatabase(o.db).insert(*rec, {.replace = o.replace, .on_stage = {}});
    } catch (...) {
        std::filesystem::remove(tmp);
        throw;
    }
    std::filesystem::rename(tmp, o.out);
    nlohmann::json model;
    if (rec)
        model = {{"name", rec->info.name},
                 {"db", o.db},
                 {"vertices", rec->info.vertices},
                 {"faces", rec->info.faces},
                 {"resolution_m", rec->info.resolution_m},
                 {"diameter_m", rec->info.diameter_m},
                 {"hausdorff_m", rec->info.hausdorff_m},
                 {"spin_images", rec->stacks[0].images.rows()}};
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.json) {
        nlohmann::json j = merge_json(M, o, secs);
        if (!model.is_null()) j["model"] = model;
        std::cout << j.dump(2) << "\n";
        return kExitOk;
    }
    const VolumetricMerge& v = M.merge;
    std::cout << fmt::format(
        "merged {} views at voxel {} (truncation {}): {} band voxels, {} seen; wrote {} "
        "({} vertices, {} faces; {} faces in small pieces dropped)\n",
        M.files.size(), format_length(v.voxel_m), format_length(v.truncation_m), v.band_voxels,
        v.observed_voxels, o.out, v.points.rows(), v.faces.rows(), v.dropped_faces);
    if (!model.is_null())
        std::cout << fmt::format(
            "{}: stored in {}: {} vertices, resolution {}, Hausdorff {} to the merged mesh, "
            "{} spin images\n",
            o.name, o.db, model["vertices"].get<long>(),
            format_length(model["resolution_m"].get<double>()),
            format_length(model["hausdorff_m"].get<double>()),
            model["spin_images"].get<long>());
    std::cout << fmt::format(
        "{:.1f} s (views {:.1f}, lines of sight {:.2f}, band {:.2f}, integrate {:.2f}, extract "
        "{:.2f})\n",
        secs, M.seconds_views, v.seconds_sight, v.seconds_band, v.seconds_integrate,
        v.seconds_extract);
    return kExitOk;
}

}  // namespace

void add_merge_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<MergeOptions>();
    CLI::App* sub = app.add_subcommand(
        "merge",
        "merge registered scans of one object into one mesh: signed distances along each "
        "view's lines of sight averaged in a sparse volume (Curless and Levoy), the zero set "
        "extracted; with --db, remeshed and stored as a model");
    sub->add_option("VIEW", o->views,
                    "the scans (.arimg, organized .pcd, range-grid .ply, .ply mesh) of one "
                    "sensor, in the order of --poses; the first is the frame")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--poses", o->poses,
                    "poses.json (as `artisan register` or `scan --turntable` write it): each "
                    "view's pose into the first view's frame")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--out", o->out, "the merged mesh, binary PLY, m, in the first view's frame")
        ->required();
    sub->add_option("--voxel", o->params.volume.voxel_m,
                    "voxel edge, m (default: the views' median edge length)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--truncation", o->params.volume.truncation_voxels,
                    "signed distances are cut at +- this many voxels")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 50.0));
    sub->add_option("--min-weight", o->params.volume.min_weight,
                    "a cell is meshed when each corner has this summed weight (1 = one view "
                    "seen head-on)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sub->add_flag("--no-carve", o->no_carve,
                  "do not count space seen in front of a view's surface as empty");
    sub->add_flag("--no-taper", o->no_taper,
                  "give a view its full weight behind its surface too (not tapered to 0 at the "
                  "truncation distance)");
    add_process_options(sub, o->process);
    sub->add_flag("--remove-planes", o->params.capture.remove_planes,
                  "remove each view's largest plane (a floor or turntable) before merging");
    sub->add_option("--db", o->db, "also store the merged model in this database");
    sub->add_option("--name", o->name, "the stored model's name (with --db)");
    sub->add_option("--resolution", o->params.capture.remesh.target_edge_m,
                    "the stored model's edge length, m (default: about --target-vertices "
                    "vertices, never finer than the voxel)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--target-vertices", o->params.capture.remesh.target_vertices,
                    "vertex count of the stored model when --resolution is not given")
        ->capture_default_str()
        ->check(CLI::Range(4, 5000000));
    sub->add_flag("--replace", o->replace, "replace a model of the same name");
    sub->add_option("--threads", o->params.capture.threads, "threads (0 = all cores)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1024));
    sub->add_flag("--json", o->json, "print a JSON report");
    sub->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
    actions.emplace_back(sub, [o] { return run_merge(*o); });
}

}  // namespace artisan::tools
