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
    int agree = 0;     ///< scene surface within the margin of the vertex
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
    FreeSpaceCount check(const OrientedPoints& model,
                         const Eigen::Isometry3d& model_to_sensor,
                         double margin_m) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan
