#pragma once
/// \file
/// Whether a flat match is a face of the model or a patch of a larger flat
/// surface. A pose matched on one flat face (a flange seen face on) has flat
/// support; so has a pose that puts that face on the floor, a wall or a box
/// top, with the rest of the model sunk behind it. They differ around the
/// face and in its holes: a real face ends where the model ends (its rim) and
/// is open where the model is (a flange's bore), so the scene's points in its
/// plane near the model all lie on the model; a floor goes on past the rim,
/// and a floor or box top fills the bore.
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/mesh/oriented_points.h"
#include "artisan/search/kd_tree.h"

namespace artisan {

/// Scene points near a posed model that lie in the plane of its matched
/// vertices and face the same way.
struct FlatContinuation {
    int on_model = 0;   ///< in the plane and on the model
    int off_model = 0;  ///< in the plane but away from the model's surface
    /// Of off_model, those with matched vertices on all four sides (in each
    /// quadrant about them in the plane, within the search radius): in a
    /// hole of the matched face.
    int enclosed = 0;
    /// off_model / (on_model + off_model); 0 when both are 0.
    double share() const {
        return on_model + off_model > 0
                   ? double(off_model) / double(on_model + off_model)
                   : 0.0;
    }
};

/// The plane is the least-squares plane of the model vertices `matched`
/// (rows of `model_points`, model frame) under `model_to_scene`. Every scene
/// point of `scene` (sensor frame; `scene_tree` is its points' tree) within
/// `radius_m` of the posed `centre` (model frame), within
/// `plane_tolerance_m` of that plane and with its normal within `normal_deg`
/// of the plane's (either way: a floor the face stands on meets the plane
/// in a line, and its points there are not the plane going on) is counted:
/// on the model when a model vertex (`model_tree`, the tree of
/// `model_points`) is within `surface_distance_m` of it, off it otherwise.
/// Fewer than 3 matched vertices give an empty count.
FlatContinuation flat_continuation(
    const Points3& model_points, const std::vector<int>& matched,
    const KdTree& model_tree, const OrientedPoints& scene,
    const KdTree& scene_tree, const Eigen::Isometry3d& model_to_scene,
    const Eigen::Vector3d& centre, double radius_m, double plane_tolerance_m,
    double surface_distance_m, double normal_deg);

}  // namespace artisan
