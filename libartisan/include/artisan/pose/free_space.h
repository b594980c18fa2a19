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

#include "artisan/core/types.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// Counts over the model vertices that face the sensor and have a scene
/// point along (near) their ray.
struct FreeSpaceCount {
    /// Scene surface within the margin of the vertex (or of its tangent
    /// plane, or of the posed model along the ray; on any of the rays
    /// compared).
    int agree = 0;
    int behind = 0;    ///< scene surface farther than the margin: conflict
    int in_front = 0;  ///< scene surface nearer: the vertex is occluded
    /// With triangles given to SensorView::check: vertices whose nearest
    /// rays all miss the posed model (not counted above).
    int missed = 0;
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
    ///
    /// With `faces` (the model's triangles over `model.points`), the model's
    /// range along a scene point's ray is where that ray first meets the
    /// posed triangles, as a renderer would put it (this overrides
    /// `along_tangent_plane`), and a ray that meets none of them says nothing
    /// about the vertex (FreeSpaceCount::missed). So a ray passing beside a
    /// thin wall into the model's own bore is compared with the bore, not
    /// with the wall.
    /// \throws InputError if a face names a vertex `model` does not have
    FreeSpaceCount check(const OrientedPoints& model,
                         const Eigen::Isometry3d& model_to_sensor,
                         double margin_m, bool along_tangent_plane = false,
                         int rays = 1, const Faces3* faces = nullptr) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan
