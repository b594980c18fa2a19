#pragma once
/// \file
/// Pose hypotheses from point correspondences by seeded sampling of
/// geometrically consistent triples: each of the most similar correspondences
/// seeds; two partners are drawn from the correspondences consistent with it
/// (d_gc, match/correspondences.h) and with each other; the triple's Horn pose
/// collects every correspondence it explains (its inliers, a group of
/// consistent correspondences) and is re-estimated from them. With many wrong
/// correspondences (clutter, repeated parts) this finds the right groups far
/// more often than greedy growth from the most similar ones alone.
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/match/correspondences.h"

namespace artisan {

/// Parameters of hypothesize_poses(). Distances in resolutions.
struct HypothesisParams {
    int seeds = 300;  ///< correspondences used as seeds (seed_order())
    /// Seeds from as many scene points as possible (seed_order()). Most
    /// similar first alone picks one kind of surface: a flange's face
    /// matches the floor near objects better than its own image in the
    /// scene, and all 300 seeds came from such points.
    bool spread_seeds = false;
    int trials_per_seed = 16;             ///< partner pairs drawn per seed
    double consistency_threshold = 0.25;  ///< d_gc for partners
    double min_spread_resolutions = 4.0;  ///< partners at least this far apart
    double inlier_resolutions = 2.0;      ///< inlier: |T m - s| below this ...
    double inlier_normal_deg = 45.0;      ///< ... and normals within this
    int min_inliers = 4;                  ///< fewer: no hypothesis
    int max_hypotheses = 16;              ///< returned, most inliers first
    /// Hypotheses whose poses move the model centroid less than this fraction
    /// of the model size and rotate less than 10 degrees apart are one.
    double same_pose_fraction = 0.1;
};

/// One pose hypothesis.
struct PoseHypothesis {
    Eigen::Isometry3d model_to_scene = Eigen::Isometry3d::Identity();
    std::vector<int> inliers;  ///< indices into the correspondence list
};

/// The order in which correspondences of `list` are tried as seeds: most
/// similar first (ties in list order) or, with `spread`, every scene
/// point's most similar correspondence first, then every one's second, and
/// so on, each round most similar first.
std::vector<int> seed_order(const std::vector<PointCorrespondence>& list,
                            bool spread);

/// Horn pose of the correspondences `members` (indices into `list`), or
/// nullopt when they are fewer than 3 or collinear.
std::optional<Eigen::Isometry3d> pose_from_correspondences(
    const std::vector<int>& members,
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model);

/// The correspondences of `list` that T explains: model point mapped within
/// `distance_m` of the scene point, normals within `normal_deg`.
std::vector<int> correspondence_inliers(
    const Eigen::Isometry3d& T, const std::vector<PointCorrespondence>& list,
    const OrientedPoints& scene, const OrientedPoints& model, double distance_m,
    double normal_deg);

/// Hypotheses for one model's correspondences `list` (all of one model).
/// `model_size_m` is the model's bounding-box diagonal. Deterministic for a
/// seed.
std::vector<PoseHypothesis> hypothesize_poses(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, double resolution_m, double model_size_m,
    Seed seed, const HypothesisParams& params = {});

}  // namespace artisan
