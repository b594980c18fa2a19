#pragma once
/// \file
/// Geometric consistency for a model with a symmetry of revolution (a flange,
/// a pipe): its spin images repeat around the axis, so a scene point's
/// correspondences land anywhere on the ring of equal model points, and two
/// true correspondences are consistent only after one of them is turned
/// along its ring. ring_consistency() finds that turn in closed form (the
/// distance between the two model points fixes the angle between them up to
/// sign); filter_ring_correspondences() is filter_correspondences() with it.
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "artisan/match/correspondences.h"

namespace artisan {

/// An axis of revolution, model frame.
struct RevolutionAxis {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< a point on it, m
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit direction
};

/// An oriented point in cylinder coordinates about an axis.
struct RingPoint {
    double r = 0;    ///< distance from the axis, m
    double z = 0;    ///< height along the axis, m
    double phi = 0;  ///< angle about the axis, radians
    /// Normal in the local (radial, tangential, axial) frame.
    double nr = 0, nt = 0, nz = 0;
};

/// Cylinder coordinates of each model point about the axis.
std::vector<RingPoint> ring_points(const RevolutionAxis& axis,
                                   const OrientedPoints& model);

/// The rigid turn by `rad` about the axis (model frame -> model frame).
Eigen::Isometry3d turn_about(const RevolutionAxis& axis, double rad);

/// The model point of `m` turned to the angle of the (model frame) point q,
/// and its normal: the point of m's ring nearest q.
void ring_point_towards(const RevolutionAxis& axis, const RingPoint& m,
                        const Eigen::Vector3d& q, Eigen::Vector3d& point,
                        Eigen::Vector3d& normal);

/// d_gc of scene (p1, n1), (p2, n2) against model m1 and m2 turned along its
/// ring: of the two turns that make |m1 - m2'| = |p1 - p2| (or the nearest
/// one when none does), the one with the smaller d_gc (the larger of its two
/// directions); turn_rad is that turn of m2 about the axis.
struct RingConsistency {
    double distance = 0;  ///< d_gc, dimensionless; infinity when undefined
    double turn_rad = 0;  ///< turn of m2 about the axis
};
/// When even the nearest turn leaves the two distances so unlike that d_gc
/// must exceed `give_up_above` (|dm - ds| / mean is a lower bound of it), that
/// bound is returned at once.
RingConsistency ring_consistency(
    const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
    const Eigen::Vector3d& p2, const Eigen::Vector3d& n2, const RingPoint& m1,
    const RingPoint& m2,
    double give_up_above = std::numeric_limits<double>::infinity());

/// d_gc (the larger of both directions) of two correspondences given as
/// explicit oriented points: scene (p1, n1), (p2, n2) and model (q1, u1),
/// (q2, u2).
double consistency_distance(
    const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
    const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
    const Eigen::Vector3d& q1, const Eigen::Vector3d& u1,
    const Eigen::Vector3d& q2, const Eigen::Vector3d& u2);

/// filter_correspondences() with ring_consistency() in place of d_gc
/// (filter_by_consistency()); `rings` = ring_points() of the model.
std::vector<PointCorrespondence> filter_ring_correspondences(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const std::vector<RingPoint>& rings, const CorrespondenceParams& params);

}  // namespace artisan
