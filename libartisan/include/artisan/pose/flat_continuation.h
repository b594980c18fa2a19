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
/// vertices, with normals along the plane's normal (either sign).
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

/// Parameters of flat_continuation(); lengths in metres.
struct FlatContinuationParams {
    double radius_m = 0.3;  ///< scene points within this of the posed centre
    double plane_tolerance_m = 0.005;  ///< ... and this of the plane ...
    /// ... and with normals within this of the plane's normal, degrees,
    /// either sign (the fitted plane's normal has none). A floor the face
    /// stands on meets the plane in a line; its points there face across
    /// the plane and are not the plane going on.
    double normal_deg = 30.0;
    /// A counted point is on the model when a model vertex is this near.
    double surface_distance_m = 0.02;
};

/// The plane is the least-squares plane of the model vertices `matched`
/// (rows of `model_points`, model frame) under `model_to_scene`. Every scene
/// point of `scene` (sensor frame; `scene_tree` is the tree of its points)
/// within params.radius_m of the posed `centre` (model frame), within
/// params.plane_tolerance_m of that plane and with its normal within
/// params.normal_deg of the plane's is counted: on the model when a model
/// vertex (`model_tree`, the tree of `model_points`) is within
/// params.surface_distance_m of it, off it otherwise. Fewer than 3 matched
/// vertices give an empty count.
/// \throws InputError if a matched index is out of range, the scene's normals
///         and points differ in number, or a tree's size differs from its
///         points'
FlatContinuation flat_continuation(
    const Points3& model_points, const std::vector<int>& matched,
    const KdTree& model_tree, const OrientedPoints& scene,
    const KdTree& scene_tree, const Eigen::Isometry3d& model_to_scene,
    const Eigen::Vector3d& centre, const FlatContinuationParams& params);

}  // namespace artisan
