#pragma once
/// \file
/// Several scans of one object, with no initial poses -> each scan's pose in
/// the first scan's frame. Every view becomes a model (capture_model()) and
/// is recognized in every other view; a pair counts when each of its views
/// finds the other at the same relative pose; a pose graph over those pairs
/// closes the loops (registration/pose_graph.h). docs/modules/capture.md.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "artisan/capture_model.h"
#include "artisan/recognition/recognize_params.h"

namespace artisan::tools {

/// Parameters of register_views().
/// The recognizer's defaults, less what a view of one object does not need:
/// no near-symmetric turns or rings (the pair's pose is refined by ICP
/// anyway), no second pass.
RecognizeParams register_recognize_params();

struct RegisterParams {
    /// How each view becomes a model (and is processed as a scene): models of
    /// about 1500 vertices; the pair poses are refined on the full views.
    CaptureParams capture{.remesh = {.target_vertices = 1500}};
    RecognizeParams recognize = register_recognize_params();  ///< how each view's model is looked for in the others
    double max_disagreement_deg = 2.0;          ///< the two directions of a pair agree within this, degrees
    double max_disagreement_resolutions = 3.0;  ///< ... and this, at the pair's overlap, in model resolutions
    double min_overlap = 0.05;  ///< share (0-1) of each view's model the other must match
    /// Starting poses (view k -> view 0), one per view: every pair is then
    /// refined by ICP from them instead of being found by recognition.
    std::optional<std::vector<Eigen::Isometry3d>> init;
};

/// One pair of views and what its two recognitions gave.
struct ViewPair {
    int a = 0, b = 0;                 ///< views, a < b
    bool found_ab = false, found_ba = false;  ///< b found in a; a found in b
    Eigen::Isometry3d b_to_a = Eigen::Isometry3d::Identity();  ///< p_a = b_to_a p_b
    /// The ICP's information matrix over a small motion of view b in its
    /// frame (rotation vector, translation): sum of J^T J over its matches,
    /// over the RMS squared; zero until refined.
    Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
    double overlap = 0;  ///< the smaller matched share of the two directions
    double rms_m = 0;    ///< the larger RMS distance of the two, m
    double disagreement_deg = -1, disagreement_m = -1;  ///< between the two directions; -1 = not both found
    bool used = false;   ///< an edge of the pose graph
    std::string why;     ///< why not, when not used
    /// After the pose graph: how far the poses disagree with this pair
    /// (rotation; translation at view b's centroid).
    double final_rotation_deg = -1, final_translation_m = -1;
};

/// Result of register_views().
struct Registration {
    std::vector<std::string> files;
    std::vector<Eigen::Isometry3d> to_first;  ///< view k -> view 0, m
    std::vector<ViewPair> pairs;
    std::vector<double> resolution_m;         ///< each view's model resolution
    std::vector<OrientedPoints> points;       ///< each processed view, its own frame (for pictures)
    Eigen::Vector3d first_sensor = Eigen::Vector3d::Zero();  ///< the first view's sensor, its frame
    double seconds_views = 0, seconds_pairs = 0, seconds_graph = 0;
};

/// Registers `files` (at least 2). `progress` gets one line per step.
/// \throws InputError naming the views that no pair links to the first, or
///         two views of different sensors (formats or image sizes)
Registration register_views(const std::vector<std::string>& files,
                            const RegisterParams& params,
                            const std::function<void(const std::string&)>& progress = {});

}  // namespace artisan::tools
