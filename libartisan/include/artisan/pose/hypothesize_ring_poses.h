#pragma once
/// \file
/// hypothesize_poses() for a model with a symmetry of revolution: its
/// correspondences land anywhere on the ring of equal model points, so each
/// seed's partners are first turned along their rings to agree with the seed
/// (match/ring_correspondences.h), triples of the turned points give poses,
/// and a correspondence is an inlier of a pose when its model point, turned
/// to the scene point's angle about the axis, lands on it. The pose about the
/// axis is left to the detailed surface (pose/surface_fit.h).
#include <vector>

#include "artisan/match/ring_correspondences.h"
#include "artisan/pose/hypothesize_poses.h"

namespace artisan {

/// One ring hypothesis: the pose, its inliers (indices into the list) and,
/// per inlier, the model point turned along its ring to where the pose puts
/// the scene point (model frame, m; same order).
struct RingPoseHypothesis {
    Eigen::Isometry3d model_to_scene = Eigen::Isometry3d::Identity();
    std::vector<int> inliers;
    Points3 turned;
};

/// The correspondences of `list` that T explains once each model point is
/// turned about the axis to the angle of T^-1 (scene point): within
/// `distance_m` and normals within `normal_deg`. The turned points go to
/// `turned` (one row per inlier) when it is not null.
/// `rings` = ring_points() of the model; only the correspondences `among`
/// (indices into list; null = all) are tried.
std::vector<int> ring_inliers(const Eigen::Isometry3d& T,
                              const std::vector<PointCorrespondence>& list,
                              const OrientedPoints& scene,
                              const std::vector<RingPoint>& rings,
                              const RevolutionAxis& axis, double distance_m,
                              double normal_deg, Points3* turned = nullptr,
                              const std::vector<int>* among = nullptr);

/// Hypotheses for one model's correspondences (all of one model), as
/// hypothesize_poses(). Deterministic for a seed.
std::vector<RingPoseHypothesis> hypothesize_ring_poses(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, const std::vector<RingPoint>& rings,
    const RevolutionAxis& axis, double resolution_m, double model_size_m,
    Seed seed, const HypothesisParams& params = {});

}  // namespace artisan
