#pragma once
/// \file
/// Global poses of several views from measured pairwise alignments: a
/// spanning tree gives starting poses, then Gauss-Newton (Levenberg-Marquardt
/// damped) on the pose graph spreads every pair's disagreement over the loop
/// it closes. Each view's pose maps its points into the first view's frame.
#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace artisan {

/// One measured alignment: p_a = b_to_a p_b.
struct PoseGraphEdge {
    int a = 0, b = 0;  ///< the two views (indices)
    Eigen::Isometry3d b_to_a = Eigen::Isometry3d::Identity();
    double sigma_m = 1e-3;    ///< its translation uncertainty, m (> 0)
    double sigma_rad = 1e-3;  ///< its rotation uncertainty, rad (> 0)
    /// When set, the full information matrix of the measurement (inverse
    /// covariance, symmetric positive semi-definite) over a small motion of
    /// view b in its own frame, (rotation vector, translation), replacing the
    /// sigmas: an ICP's J^T J / sigma^2, which knows the motions that the
    /// shared surface leaves weak (along a common floor).
    std::optional<Eigen::Matrix<double, 6, 6>> information;
};

/// Parameters of optimize_pose_graph().
struct PoseGraphParams {
    int max_iterations = 50;      ///< Gauss-Newton steps
    double converged = 1e-12;     ///< stop when the cost falls by less than this share
};

/// Result of optimize_pose_graph().
struct PoseGraphResult {
    std::vector<Eigen::Isometry3d> to_first;  ///< view k -> view 0 (the identity for 0)
    /// Per edge, after optimisation: how far the poses disagree with the
    /// measurement, rotation (deg) and translation at the views' origin (m).
    std::vector<double> edge_rotation_deg, edge_translation_m;
    double cost_before = 0, cost_after = 0;  ///< sum of squared weighted residuals
    int iterations = 0;
};

/// Starting poses (view k -> view 0) by breadth-first search from view 0
/// over the edges, each view's edges taken the most certain (smallest
/// sigma_m) first; nullopt for a view no edge path reaches. \throws InputError on an edge naming a view
/// outside [0, views)
std::vector<std::optional<Eigen::Isometry3d>> spanning_tree_poses(
    int views, const std::vector<PoseGraphEdge>& edges);

/// Optimises the poses of views 1..views-1 (view 0 fixed) against every edge.
/// \throws InputError when `initial` has not `views` poses, an edge names a
/// view outside the range or has a sigma <= 0
PoseGraphResult optimize_pose_graph(int views,
                                    const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<Eigen::Isometry3d>& initial,
                                    const PoseGraphParams& params = {});

}  // namespace artisan
