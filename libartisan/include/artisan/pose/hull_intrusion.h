#pragma once
/// \file
/// Whether a scene surface passes through the space a posed model of
/// revolution (a flange) claims for itself. Solid objects do not pass through
/// one another, and a model's hull of revolution (at each height along its
/// axis, everything out to its largest radius there) holds only the model:
/// its bore is open, and nothing but the model stands in it. A flange posed
/// on a standing cylinder's top, a box edge or a pipe end matches its rim and
/// face there, and the look-alike's own surface then fills the bore or cuts
/// through the hull away from the model's surface. A true flange's scene
/// points lie on its surface, and what is seen through its bore lies beyond
/// its hull.
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/match/ring_correspondences.h"
#include "artisan/search/kd_tree.h"

namespace artisan {

/// A model's hull of revolution about its axis (model frame).
struct RevolutionHull {
    RevolutionAxis axis;
    double z_min = 0, z_max = 0;  ///< extent along the axis, m
    double slice_m = 0;           ///< height of each slice, m
    /// Largest distance from the axis of the surface in each slice (and its
    /// two neighbours), m; slice k spans z_min + k slice_m onwards.
    std::vector<double> r_max;
};

/// The hull of `samples` (dense samples of the model's surface, model frame)
/// about `axis`, in slices of `slice_m`.
/// \throws InputError if samples is empty or slice_m <= 0
RevolutionHull revolution_hull(const Points3& samples,
                               const RevolutionAxis& axis, double slice_m);

/// Scene points inside a posed hull.
struct HullIntrusion {
    /// Inside the hull by at least the margin (radially and along the axis).
    int inside = 0;
    /// Of those, farther than the surface distance from the model's surface.
    int intruding = 0;
};

/// Counts the scene points (kd-tree `scene_tree` over `scene`, sensor frame)
/// inside `hull` posed by `model_to_scene`, by at least `margin_m`, and those
/// of them farther than `surface_distance_m` from `surface` (dense samples of
/// the model's surface, model frame, kd-tree). An empty hull counts nothing.
/// \throws InputError if the hull has slices of height <= 0
HullIntrusion hull_intrusion(const RevolutionHull& hull, const KdTree& surface,
                             const Points3& scene, const KdTree& scene_tree,
                             const Eigen::Isometry3d& model_to_scene,
                             double margin_m, double surface_distance_m);

}  // namespace artisan
