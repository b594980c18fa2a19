#include "artisan/capture_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "artisan/build_model.h"
#include "artisan/core/error.h"
#include "artisan/scene/remove_small_components.h"
#include "common/cli.h"

namespace artisan::tools {
namespace {

/// Stage "remesh": the captured surface to a uniform edge, never finer than
/// the scan sampled it.
RemeshResult remesh_capture(const SceneSurface& surface, double scan_res_m,
                            const CaptureParams& P, const std::string& path) {
    const Mesh mesh = mesh_from_arrays(surface.points, surface.faces);
    RemeshParams rp = P.remesh;
    if (rp.target_edge_m <= 0)
        rp.target_edge_m = std::max(
            scan_res_m, default_target_edge_length(mesh, rp.target_vertices));
    try {
        return remesh_isotropic(mesh, rp);
    } catch (const InputError& e) {
        throw InputError(path + ": " + e.what());
    } catch (const NumericalError& e) {
        throw NumericalError(path + ": " + e.what());
    }
}

}  // namespace

void remove_support_planes(ProcessedScene& region, const CaptureParams& P,
                           CaptureReport& report, const std::string& path) {
    const ScenePlaneParams pp{
        .max_planes = P.max_planes,
        .min_share = P.min_plane_share,
        .tolerance_m = P.plane_tolerance_resolutions * region.resolution_m,
        .normal_deg = 20.0,
        .iterations = 300,
        .seed = 1};
    std::vector<char> keep(std::size_t(region.surface.vertex_count()), 1);
    for (const ScenePlane& plane : find_scene_planes(region.points, pp))
        for (int v : plane.inliers) keep[std::size_t(v)] = 0;
    report.plane_vertices = keep_vertices(region.surface, keep);
    report.patch_vertices = remove_small_components(
        region.surface, P.process.min_component_vertices);
    if (region.surface.face_count() == 0)
        throw InputError(fmt::format(
            "{}: nothing is left of the region of interest once its support "
            "plane is removed",
            path));
    // The oriented points follow the surface that is left.
    region.points.points = region.surface.points;
    region.points.normals =
        normals_toward_sensor(region.surface, vertex_adjacency(region.surface));
}

ProcessedScene capture_region(const SceneInput& in, const CaptureParams& P) {
    ProcessedScene region;
    try {
        region = process_input(in, P.process);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", in.path, e.what()));
    }
    if (region.surface.face_count() == 0)
        throw InputError(fmt::format(
            "{}: the region of interest holds no surface to capture", in.path));
    return region;
}

modeldb::ModelRecord capture_model(
    const SceneInput& in, const std::string& name, const std::string& roi_text,
    const CaptureParams& P, CaptureReport& report,
    const std::function<void(const std::string&)>& progress) {
    if (progress) progress("region");
    const auto t0 = std::chrono::steady_clock::now();
    ProcessedScene region = capture_region(in, P);
    report.process_s = seconds_since(t0);
    return capture_model(in, std::move(region), name, roi_text, P, report, progress);
}

modeldb::ModelRecord capture_model(
    const SceneInput& in, ProcessedScene region, const std::string& name,
    const std::string& roi_text, const CaptureParams& P, CaptureReport& report,
    const std::function<void(const std::string&)>& progress) {
    auto say = [&](const std::string& s) {
        if (progress) progress(s);
    };
    report.region_vertices = region.surface.vertex_count();
    report.scan_resolution_m = region.resolution_m;
    auto t0 = std::chrono::steady_clock::now();
    if (P.remove_planes) {
        t0 = std::chrono::steady_clock::now();
        say("support planes");
        remove_support_planes(region, P, report, in.path);
        report.planes_s = seconds_since(t0);
    }
    report.kept_vertices = region.surface.vertex_count();

    const std::string path = std::filesystem::absolute(in.path).lexically_normal().string();
    std::vector<modeldb::SourceScan> scans = {{.path = path,
                                               .sha256 = modeldb::sha256_file(in.path),
                                               .roi = roi_text,
                                               .scan_to_model = Eigen::Matrix4d::Identity()}};
    const nlohmann::json capture_json = {{"format", in.format},
                                         {"roi", roi_text},
                                         {"scan_resolution_m", report.scan_resolution_m},
                                         {"region_vertices", report.region_vertices},
                                         {"remove_planes", P.remove_planes},
                                         {"plane_vertices", report.plane_vertices},
                                         {"patch_vertices", report.patch_vertices},
                                         {"kept_vertices", report.kept_vertices}};
    return captured_record(region.surface.points, region.surface.faces, region.resolution_m,
                           std::move(scans), name, P, report, capture_json, in.path, progress);
}

modeldb::ModelRecord captured_record(const Points3& points, const Faces3& faces,
                                     double scan_resolution_m,
                                     std::vector<modeldb::SourceScan> scans,
                                     const std::string& name, const CaptureParams& P,
                                     CaptureReport& report, const nlohmann::json& capture_json,
                                     const std::string& what,
                                     const std::function<void(const std::string&)>& progress) {
    auto say = [&](const std::string& s) {
        if (progress) progress(s);
    };
    if (scans.empty()) throw InputError(what + ": a captured model needs its source scans");
    SceneSurface surface;
    surface.points = points;
    surface.faces = faces;
    auto t0 = std::chrono::steady_clock::now();
    say("remesh");
    RemeshResult rem = remesh_capture(surface, scan_resolution_m, P, what);
    report.remesh_s = seconds_since(t0);

    say("normals and spin images");
    OrientedModel om =
        orient_and_stack(rem.mesh, rem.after.median_m, P.spin, P.stack,
                         P.threads, what, report.normals_s, report.spin_s);

    modeldb::ModelRecord rec;
    auto& info = rec.info;
    info.name = name;
    info.source_kind = "scans";
    info.source_path = scans.front().path;
    info.source_sha256 = scans.front().sha256;
    info.scans = std::move(scans);
    info.unit = "m";
    info.unit_source = "scan";
    info.metres_per_unit = 1.0;
    set_geometry(info, rem);
    const nlohmann::json json_report = {
        {"capture", capture_json},
        {"remesh",
         {{"target_edge_m", rem.target_edge_m},
          {"iterations", P.remesh.iterations},
          {"sharp_angle_deg", P.remesh.sharp_angle_deg},
          {"before", stats_json(rem.before)},
          {"after", stats_json(rem.after)},
          {"hausdorff_m", rem.hausdorff_m}}},
        {"spin",
         {{"surface_density", P.stack.surface_density},
          {"surface_seed", P.stack.seed}}},
        {"timing_s",
         {{"region", report.process_s},
          {"planes", report.planes_s},
          {"remesh_and_hausdorff", report.remesh_s},
          {"normals", report.normals_s},
          {"spin", report.spin_s}}}};
    info.report_json = json_report.dump();
    // The surface as measured: the model's detailed shape.
    rec.detail = mesh_from_arrays(points, faces);
    rec.mesh = std::move(rem.mesh);
    rec.points = std::move(om.points);
    rec.stacks.push_back(std::move(om.stack));
    return rec;
}

}  // namespace artisan::tools
