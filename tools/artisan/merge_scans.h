#pragma once
/// \file
/// Registered scans of one object -> one mesh and, on request, a library
/// model. The stages: each scan processed as a scene (its support plane
/// removed on request), the views merged volumetrically along their lines of
/// sight (registration/volumetric_merge.h), then, for the library, the usual
/// remeshing, oriented points and spin stack (captured_record()). The mesh is
/// in the first view's frame. docs/modules/capture.md.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "artisan/capture_model.h"
#include "artisan/registration/volumetric_merge.h"

namespace artisan::tools {

/// Parameters of merge_scans().
struct MergeScansParams {
    /// How each scan is processed (and --remove-planes), and how the merged
    /// mesh is remeshed into the library (about 3000 vertices).
    CaptureParams capture;
    VolumetricMergeParams volume;  ///< voxel, truncation, weights
};

/// Result of merge_scans().
struct MergedScans {
    std::vector<std::string> files;
    std::vector<Eigen::Isometry3d> to_first;  ///< view k -> view 0, as given
    std::vector<CaptureReport> views;         ///< each view's processing
    VolumetricMerge merge;                    ///< the mesh, view 0's frame
    double seconds_views = 0;
};

/// Merges `files` (at least one) at `to_first` (one pose per file).
/// `progress` gets one line per step. \throws InputError on a pose count that
/// does not match, scans of different sensors, or a view with nothing left;
/// NumericalError when nothing can be meshed
MergedScans merge_scans(const std::vector<std::string>& files,
                        const std::vector<Eigen::Isometry3d>& to_first,
                        const MergeScansParams& params,
                        const std::function<void(const std::string&)>& progress = {});

/// The library model of a merge: the merged mesh remeshed, with every scan
/// and its pose recorded as its source; `roi_text` is the region of interest
/// each scan was cut to ("" = whole scans).
modeldb::ModelRecord merged_record(const MergedScans& merged, const std::string& name,
                                   const std::string& roi_text, const MergeScansParams& params,
                                   CaptureReport& report,
                                   const std::function<void(const std::string&)>& progress = {});

}  // namespace artisan::tools
