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

/// How far the solved poses may leave one edge before the loops it closes
/// count as contradicting it: rotation, and the distance moved by `probe`, a
/// point of view b in its own frame (where the two views overlap).
struct EdgeCheck {
    double max_rotation_deg = 2.0;
    double max_translation_m = 3e-3;
    Eigen::Vector3d probe = Eigen::Vector3d::Zero();
};

/// Result of solve_consistent_pose_graph().
struct ConsistentPoseGraph {
    std::vector<Eigen::Isometry3d> to_first;  ///< view k -> view 0; empty when a view is unlinked
    std::vector<int> unlinked;                ///< views that no kept edge path links to view 0
    std::vector<int> dropped;                 ///< edges left out, in the order they were dropped
    /// Per edge, at the last solve it took part in: how far the poses leave
    /// it, rotation (deg) and the probe's displacement (m).
    std::vector<double> rotation_deg, translation_m;
};

/// The pose graph solved from a spanning tree (spanning_tree_poses(), then
/// optimize_pose_graph()); while some edge ends beyond its check, the one
/// beyond by the largest ratio (a wrong measurement the loops contradict) is
/// dropped and the graph solved again. Least squares spreads a wrong edge's
/// error over its loops, so a right edge can be the worst first: once the
/// graph is consistent, each dropped edge that agrees with its poses is
/// restored (at most once per edge) and the graph solved again. `unlinked`
/// names the views that the edges do not link to view 0 (dropping never
/// cuts one off: only an edge on a loop can disagree with the poses). \throws InputError as optimize_pose_graph(),
/// or when `checks` has not one entry per edge
ConsistentPoseGraph solve_consistent_pose_graph(int views,
                                                const std::vector<PoseGraphEdge>& edges,
                                                const std::vector<EdgeCheck>& checks,
                                                const PoseGraphParams& params = {});

}  // namespace artisan
