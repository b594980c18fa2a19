#pragma once
/// \file
/// One scan's region of interest -> ModelRecord: the object seen in it,
/// processed as a scene, its support plane removed on request, remeshed to a
/// uniform edge as CAD models are, with oriented points and a spin stack. The
/// model is in the scan's own frame, so recognizing it in the same scan gives
/// the identity pose (docs/modules/capture.md).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/pose/scene_planes.h"
#include "artisan/scene/process_scene.h"
#include "artisan/spin/model_stack.h"
#include "artisan/spin/spin_image_params.h"
#include "artisan/scene_input.h"

namespace artisan::tools {

/// Parameters of capture_model().
struct CaptureParams {
    ProcessSceneParams process;  ///< region of interest, sub-sampling, removals, smoothing
    bool remove_planes = false;  ///< remove the region's largest planes (the support)
    int max_planes = 1;          ///< planes removed with remove_planes, largest first
    double min_plane_share = 0.1;  ///< a plane needs this share (0-1) of the region's points
    double plane_tolerance_resolutions = 2.0;  ///< its points lie this near it, in scan resolutions
    /// Remeshing; target_edge_m 0 = an edge for about target_vertices
    /// vertices, never finer than the scan's own resolution.
    RemeshParams remesh{.target_vertices = 3000};
    SpinImageParams spin;    ///< bin_size_m 0 = the remeshed resolution
    ModelStackParams stack;  ///< the surface sample that fills the images
    int threads = 0;         ///< 0 = all cores
};

/// What capture_model() did, for its report and `--json`.
struct CaptureReport {
    Eigen::Index region_vertices = 0;  ///< processed region, before plane removal
    Eigen::Index plane_vertices = 0;   ///< removed as support planes
    Eigen::Index patch_vertices = 0;   ///< removed as small patches after that
    Eigen::Index kept_vertices = 0;    ///< the captured surface, before remeshing
    double scan_resolution_m = 0;      ///< median edge of the processed region
    double process_s = 0, planes_s = 0, remesh_s = 0, normals_s = 0, spin_s = 0;
};

/// Stage "planes": the region's largest planes (the floor or table the object
/// stands on) removed, then the patches that leaves too small; the oriented
/// points follow. \throws InputError naming `path` when nothing is left
void remove_support_planes(ProcessedScene& region, const CaptureParams& params,
                           CaptureReport& report, const std::string& path);

/// Stage "region": `in` processed as a scene (process_input() with
/// params.process). \throws InputError naming the scan when nothing is left
ProcessedScene capture_region(const SceneInput& in, const CaptureParams& params);

/// Captures the object in `in` (within params.process.grid.roi) as model
/// `name`; `roi_text` is recorded as given ("" = the whole scan).
/// `progress` gets stage names. \throws InputError naming the scan when the
/// region holds no surface (or none is left after plane removal)
/// \throws NumericalError when remeshing fails
modeldb::ModelRecord capture_model(
    const SceneInput& in, const std::string& name, const std::string& roi_text,
    const CaptureParams& params, CaptureReport& report,
    const std::function<void(const std::string&)>& progress = {});

/// The same from the region capture_region() gave for `in`.
modeldb::ModelRecord capture_model(
    const SceneInput& in, ProcessedScene region, const std::string& name,
    const std::string& roi_text, const CaptureParams& params, CaptureReport& report,
    const std::function<void(const std::string&)>& progress = {});

/// The last stages of every capture: a measured surface (`points`,
/// `faces`, in the model's frame; kept as the model's detail mesh) remeshed
/// as CAD models are but never finer than `scan_resolution_m`, given
/// oriented points and a spin stack, with its source scans (at least one)
/// recorded. `capture_json` is stored as the report's "capture" section;
/// `what` names the input in errors. \throws InputError / NumericalError
modeldb::ModelRecord captured_record(const Points3& points, const Faces3& faces,
                                     double scan_resolution_m,
                                     std::vector<modeldb::SourceScan> scans,
                                     const std::string& name, const CaptureParams& params,
                                     CaptureReport& report, const nlohmann::json& capture_json,
                                     const std::string& what,
                                     const std::function<void(const std::string&)>& progress = {});

}  // namespace artisan::tools
