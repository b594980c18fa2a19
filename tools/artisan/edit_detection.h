#pragma once
/// \file
/// What an operator does to a detection after recognition: refine a nudged
/// pose by ICP against the run's scene, and fit a scale-parameterized model
/// (a pipe run or cylinder: radius and length) to the scene points it covers.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "artisan/modeldb/model_database.h"
#include "artisan/pose/fit_cylinder.h"
#include "artisan/scene/process_scene.h"

namespace artisan::tools {

/// `pose` (model -> sensor) moved by `translate_m` (sensor axes, m) and
/// turned by `rotate_deg` about the sensor's x, then y, then z axis through
/// the model's origin (degrees); the rotation re-orthonormalized, so that
/// many nudges stay a rigid transform.
Eigen::Matrix4d nudged(const Eigen::Matrix4d& pose, const Eigen::Vector3d& translate_m,
                       const Eigen::Vector3d& rotate_deg);

/// Result of refine_pose().
struct RefinedPose {
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  ///< model -> scan sensor
    double matched_fraction = 0;  ///< model vertices matched to the scene
    double rms_m = 0;             ///< RMS distance of the matched pairs
    int iterations = 0;
};

/// The recognizer's verification ICP (pose/verify_pose.h) from `initial`,
/// every model vertex a seed: the pose the scene's surface pulls the model
/// to. \throws InputError when the scene is empty
RefinedPose refine_pose(const modeldb::ModelRecord& model, const Eigen::Matrix4d& initial,
                        const ProcessedScene& scene);

/// The model's cylinder in its own frame: its longest principal axis through
/// the vertices' centroid, the median vertex distance from that axis as the
/// radius, the vertices' extent along it as the length.
Cylinder model_cylinder(const modeldb::ModelRecord& model);

/// Fits a cylinder to the scene points near the model's cylinder posed by
/// `pose` (fit_cylinder(): radius and axis), finds the run of its surface the
/// scan shows along that axis (cylinder_extent(): the pipe's length, however
/// long), fits again over that run with a narrow band, and takes its run
/// again (rounds: the fits made). Returns the fit as stored in a
/// workspace: {"kind": "cylinder", "frame": "scan", "centre_m", "axis",
/// "radius_m", "length_m", "rms_m", "inliers", "considered", "status",
/// "rounds", "model_radius_m", "model_length_m"}.
nlohmann::json fit_cylinder_dimensions(const modeldb::ModelRecord& model,
                                       const Eigen::Matrix4d& pose, const ProcessedScene& scene);

}  // namespace artisan::tools
