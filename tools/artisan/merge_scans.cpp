#include "artisan/merge_scans.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/scene_input.h"
#include "common/cli.h"

namespace artisan::tools {
namespace {

/// Stage "views": every scan read and processed as a scene, its support
/// planes removed on request.
std::vector<ProcessedScene> prepare_views(const std::vector<std::string>& files,
                                          const CaptureParams& P,
                                          std::vector<CaptureReport>& reports,
                                          const std::function<void(const std::string&)>& say) {
    const std::vector<SceneInput> inputs = read_scene_inputs(files);
    std::vector<ProcessedScene> views;
    for (std::size_t k = 0; k < files.size(); ++k) {
        say(fmt::format("[{}/{}] {}: processing", k + 1, files.size(), files[k]));
        const SceneInput& in = inputs[k];
        CaptureReport r;
        const auto t0 = std::chrono::steady_clock::now();
        ProcessedScene v = capture_region(in, P);
        r.process_s = seconds_since(t0);
        r.region_vertices = v.surface.vertex_count();
        r.scan_resolution_m = v.resolution_m;
        if (P.remove_planes) {
            const auto t1 = std::chrono::steady_clock::now();
            remove_support_planes(v, P, r, in.path);
            r.planes_s = seconds_since(t1);
        }
        r.kept_vertices = v.surface.vertex_count();
        reports.push_back(r);
        views.push_back(std::move(v));
    }
    return views;
}

}  // namespace

MergedScans merge_scans(const std::vector<std::string>& files,
                        const std::vector<Eigen::Isometry3d>& to_first,
                        const MergeScansParams& P,
                        const std::function<void(const std::string&)>& progress) {
    auto say = [&](const std::string& s) {
        if (progress) progress(s);
    };
    if (files.empty()) throw InputError("merge: no scans");
    if (to_first.size() != files.size())
        throw InputError(fmt::format("merge: {} poses for {} scans", to_first.size(), files.size()));
    MergedScans out;
    out.files = files;
    out.to_first = to_first;
    auto t0 = std::chrono::steady_clock::now();
    const std::vector<ProcessedScene> views = prepare_views(files, P.capture, out.views, say);
    out.seconds_views = seconds_since(t0);

    std::vector<MergeView> mv;
    for (std::size_t k = 0; k < views.size(); ++k)
        mv.push_back({.surface = &views[k].surface,
                      .normals = &views[k].points.normals,
                      .to_first = to_first[k]});
    say(fmt::format("merging {} views", views.size()));
    VolumetricMergeParams vp = P.volume;
    if (vp.threads == 0) vp.threads = P.capture.threads;
    try {
        out.merge = merge_views(mv, vp);
    } catch (const InputError& e) {
        throw InputError(fmt::format("merge of {} and {} other views: {}", files.front(),
                                     files.size() - 1, e.what()));
    }
    if (out.merge.faces.rows() == 0)
        throw NumericalError(fmt::format(
            "merge: no surface was extracted from the {} views (voxel {} m): do the poses "
            "bring them together?",
            files.size(), out.merge.voxel_m));
    return out;
}

modeldb::ModelRecord merged_record(const MergedScans& M, const std::string& name,
                                   const std::string& roi_text, const MergeScansParams& P,
                                   CaptureReport& report,
                                   const std::function<void(const std::string&)>& progress) {
    std::vector<modeldb::SourceScan> scans;
    for (std::size_t k = 0; k < M.files.size(); ++k)
        scans.push_back(
            {.path = std::filesystem::absolute(M.files[k]).lexically_normal().string(),
             .sha256 = modeldb::sha256_file(M.files[k]),
             .roi = roi_text,
             .scan_to_model = M.to_first[k].matrix()});
    nlohmann::json views = nlohmann::json::array();
    for (const CaptureReport& r : M.views)
        views.push_back({{"scan_resolution_m", r.scan_resolution_m},
                         {"region_vertices", r.region_vertices},
                         {"plane_vertices", r.plane_vertices},
                         {"kept_vertices", r.kept_vertices}});
    const VolumetricMerge& v = M.merge;
    const nlohmann::json capture_json = {
        {"method", "volumetric merge"},
        {"roi", roi_text},
        {"remove_planes", P.capture.remove_planes},
        {"views", views},
        {"voxel_m", v.voxel_m},
        {"truncation_m", v.truncation_m},
        {"min_weight", P.volume.min_weight},
        {"carve", P.volume.carve},
        {"taper_behind", P.volume.taper_behind},
        {"band_voxels", v.band_voxels},
        {"observed_voxels", v.observed_voxels},
        {"merged_vertices", v.points.rows()},
        {"merged_faces", v.faces.rows()}};
    report.process_s = M.seconds_views;
    report.scan_resolution_m = v.voxel_m;
    report.kept_vertices = v.points.rows();
    // The merged mesh is sampled at the voxel: never remesh finer than that.
    return captured_record(v.points, v.faces, v.voxel_m, std::move(scans), name, P.capture,
                           report, capture_json,
                           fmt::format("the mesh merged from {} and {} other views",
                                       M.files.front(), M.files.size() - 1),
                           progress);
}

}  // namespace artisan::tools
