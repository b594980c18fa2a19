#pragma once
/// \file
/// A quick look at a pose before it is verified: which model vertices land
/// on scene surface that faces the same way, with the pose left as it is (no
/// ICP, no spreading). Verification costs a few milliseconds a hypothesis;
/// this screen costs one nearest-point query per vertex, so many more
/// hypotheses can be screened than verified.
#include <vector>

#include <Eigen/Geometry>

#include "artisan/mesh/oriented_points.h"
#include "artisan/mesh/thinnest_spread.h"
#include "artisan/search/kd_tree.h"

namespace artisan {

/// Result of screen_pose().
struct PoseScreen {
    int matched = 0;  ///< screened vertices with a scene point near and alike
    /// RMS spread of the matched vertices (model frame) along their thinnest
    /// direction, m (0 = flat or fewer than 3)
    double thickness_m = 0;
};

/// Screens `model_to_scene`: a model vertex is matched when its nearest scene
/// point is within `distance_m` and their normals within `normal_deg`. At
/// most `max_vertices` vertices are looked at (every k-th; 0 = all), and
/// `matched` counts those.
PoseScreen screen_pose(const OrientedPoints& model, const OrientedPoints& scene,
                       const KdTree& scene_tree,
                       const Eigen::Isometry3d& model_to_scene,
                       double distance_m, double normal_deg,
                       int max_vertices = 0);

}  // namespace artisan
