#pragma once
// Internal to the simulated scanner (src/sensor/simulate_scan.cpp): first-hit
// ray queries against the triangles of a scene. The implementation
// (ray_caster_cgal.cpp) is the only file that sees CGAL; this header names no
// CGAL type.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "artisan/sensor/simulate_scan.h"

namespace artisan::detail {

/// Static scene of triangles in the world frame (each object's mesh moved by
/// its model_to_world), with an AABB tree for first-hit queries. Queries are
/// const and thread-safe (the tree is built in the constructor).
class RayCaster {
public:
    /// First surface along a ray.
    struct Hit {
        bool hit = false;  ///< false: the ray meets no triangle
        double t = 0;      ///< distance from the origin along the unit ray, m
        int object = -1;   ///< index into the scene
        int face = -1;     ///< face index (OpenMesh idx) in that object's mesh
        Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit geometric
                                                           ///< face normal,
                                                           ///< world frame
    };

    /// Builds the tree over every non-degenerate triangle of every object.
    /// \throws InputError when the scene has no triangle at all
    explicit RayCaster(const std::vector<SceneObject>& scene);
    ~RayCaster();
    RayCaster(const RayCaster&) = delete;
    RayCaster& operator=(const RayCaster&) = delete;

    /// First hit of the ray origin + t * dir, t > 0 (`dir` need not be unit;
    /// t is returned in units of |dir| = 1, i.e. metres along the ray).
    Hit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan::detail
