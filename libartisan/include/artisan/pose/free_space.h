#pragma once
/// \file
/// Free-space consistency of a pose hypothesis: a range sensor at the origin
/// sees the first surface along each ray, so where the scene shows a surface
/// *behind* the posed model's sensor-facing surface, the model cannot be
/// there (it would have hidden that surface). A model matched on one shared
/// part (an elbow's flange on a valve's flange) puts the rest of itself in
/// such free space and is refused. Needs the scene in the sensor frame.
#include <memory>

#include <Eigen/Geometry>

#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// Counts over the model vertices that face the sensor and have a scene
/// point along (near) their ray.
struct FreeSpaceCount {
    int agree = 0;     ///< scene surface within the margin of the vertex (or
                       ///< its tangent plane; on any of the rays compared)
    int behind = 0;    ///< scene surface farther than the margin: conflict
    int in_front = 0;  ///< scene surface nearer: the vertex is occluded
    /// behind / (agree + behind), 0 when both are 0.
    double conflict_fraction() const {
        return agree + behind > 0 ? double(behind) / double(agree + behind)
                                  : 0.0;
    }
};

/// The scene's points seen from the sensor (origin of their frame).
class SensorView {
public:
    /// \param scene_points #P by 3, sensor frame, m
    /// \param resolution_m the scene's mesh resolution (sets the ray tolerance)
    SensorView(const Points3& scene_points, double resolution_m);
    ~SensorView();
    SensorView(SensorView&&) noexcept;
    SensorView& operator=(SensorView&&) noexcept;

    /// Checks `model` (model frame) under `model_to_sensor`; a scene point is
    /// along a vertex's ray when their directions differ by less than 1.5
    /// scene resolutions at the vertex's range; `margin_m` separates agree
    /// from behind and in front.
    ///
    /// The scene point's range is compared with the vertex's, or, with
    /// `along_tangent_plane`, with the range at which the scene point's own
    /// ray meets the vertex's tangent plane: on a surface seen obliquely the
    /// nearest ray, up to 1.5 resolutions aside, reaches the surface farther
    /// or nearer by that offset times the tangent of the incidence angle
    /// (1.8 resolutions at 50 degrees), which the plane accounts for.
    ///
    /// With `rays` > 1, the `rays` scene points nearest in direction (within
    /// the 1.5 resolutions) are compared: the vertex agrees when one of them
    /// agrees, else is occluded when one is in front, and is in seen free
    /// space only when all of them are behind. At the edge of a thin wall (a
    /// flange's neck, 6.5 mm thick beside its bore) the nearest ray may pass
    /// the wall and meet the background while its neighbours meet the wall.
    FreeSpaceCount check(const OrientedPoints& model,
                         const Eigen::Isometry3d& model_to_sensor,
                         double margin_m, bool along_tangent_plane = false,
                         int rays = 1) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan
