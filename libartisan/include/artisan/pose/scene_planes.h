#pragma once
/// \file
/// The large planes of a scene (a floor, a wall) and whether a posed model
/// sinks through one. A range sensor cannot see behind a floor, so a model
/// matched on a look-alike part with the rest of itself under the floor
/// (a tee whose run lies along a standing cylinder, its branch and one end
/// sunk 20 cm into the ground) passes the free-space test: all of it that
/// is not matched is hidden. Solid floors and walls hide nothing, though.
/// A plane counts as such a surface for a model only when the sensor saw it
/// all around the model, beyond the model's extent (a pump's flat side, with
/// the pump's body behind it, ends where the pump does), and when the model
/// stands through it, partly in front (a model behind an occluding box's
/// face is hidden by it, not sunk into it).
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// A plane n . x = d of the scene (sensor frame), n a unit normal facing
/// the sensor (d < 0: the sensor, at the origin, is on its positive side).
struct ScenePlane {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double offset = 0;         ///< d, m
    std::vector<int> inliers;  ///< scene points on it, ascending
    double tolerance_m = 0;    ///< the inliers' distance bound, m
    /// Signed distance of `x` from the plane, positive on the sensor's side.
    double distance(const Eigen::Vector3d& x) const {
        return normal.dot(x) - offset;
    }
};

/// Parameters of find_scene_planes(); lengths in metres.
struct ScenePlaneParams {
    int max_planes = 3;  ///< found one after the other, largest first
    /// A plane needs at least this share of the scene's points.
    double min_share = 0.05;
    double tolerance_m = 0.01;  ///< inliers lie this near the plane ...
    double normal_deg = 20.0;   ///< ... with normals within this of its
    int iterations = 300;       ///< RANSAC samples per plane
    Seed seed = 1;
};

/// The largest planes among the scene's points (sensor frame), found by
/// RANSAC one after the other on the points left by the ones before (each
/// sample scored on about 2000 of them), each refined by least squares on
/// its inliers. Deterministic for the seed.
/// \throws InputError if the scene's normals and points differ in number
std::vector<ScenePlane> find_scene_planes(const OrientedPoints& scene,
                                          const ScenePlaneParams& params);

/// How far a posed model sinks through a scene plane.
struct PlanePenetration {
    /// Whether the plane was seen around the model. About the model's
    /// centre (in the plane), between 1 and 2 model radii from it, the 8
    /// sectors of 45 degrees are looked at: at least 4 show the plane (3 of
    /// its inliers or more), and none shows surface behind it (3 scene
    /// points or more farther than 3 inlier tolerances behind the plane).
    /// Where the plane ends beside the model (a box top's edge, with the
    /// floor beyond it, or the model's own flat side), the sensor sees past
    /// it; sectors that show neither are hidden (the model's shadow on the
    /// floor, an occluder).
    bool surrounds = false;
    int below = 0;  ///< model vertices farther than the margin behind it
    int above = 0;  ///< ... and in front of it (on the sensor's side)
    int vertices = 0;
    /// Whether the model stands through the plane: at least 5 percent of
    /// its vertices more than the margin in front of it. A model wholly behind
    /// a plane (behind an occluding box's face, which the sensor saw around it)
    /// is hidden by it, not sunk into it.
    bool crosses() const { return above > 0 && 20 * above >= vertices; }
    /// below / vertices when the plane surrounds the model and the model
    /// crosses it, else 0.
    double share() const {
        return surrounds && crosses() ? double(below) / double(vertices) : 0.0;
    }
};

/// `model` (model frame) under `model_to_sensor` against `plane`, whose
/// inliers are rows of `scene_points`: the model's centre is the mean of its
/// vertices and its radius the largest vertex distance from it. A vertex is
/// below when it lies more than `margin_m` behind the plane, above when more
/// than `margin_m` in front of it.
/// \throws InputError if an inlier index is out of range
PlanePenetration plane_penetration(const ScenePlane& plane,
                                   const Points3& scene_points,
                                   const Points3& model,
                                   const Eigen::Isometry3d& model_to_sensor,
                                   double margin_m);

}  // namespace artisan
