#pragma once
/// \file
/// Verification of a pose hypothesis by the modified ICP of Johnson and Hebert
/// (PAMI 1999, section 4.4): starting from the grouped correspondences,
/// correspondences spread from matched model vertices to their mesh
/// neighbours (a neighbour joins when its closest scene point, through a
/// kd-tree, is near enough and faces the same way), and the pose is
/// re-estimated after each spreading pass. The result says how much of the
/// model the scene explains and how well.
#include <vector>

#include <Eigen/Geometry>

#include "artisan/mesh/oriented_points.h"
#include "artisan/mesh/vertex_adjacency.h"
#include "artisan/search/kd_tree.h"

namespace artisan {

/// Parameters of verify_pose(). Distances are in units of the resolution
/// passed to verify_pose() (the larger of the model's and the scene's).
struct VerifyParams {
    double start_distance_resolutions = 3.0;  ///< match distance, 1st pass
    double final_distance_resolutions = 1.5;  ///< ... shrinking to this
    double max_normal_angle_deg = 45.0;       ///< model and scene normals agree
    int max_iterations = 12;                  ///< spreading + pose passes
    double converged_m = 1e-5;                ///< stop when points move less, m
    /// Give up after the second pass when less than this fraction of the
    /// model is matched (0 = never): wrong hypotheses end early.
    double abandon_below_fraction = 0.0;
    /// ... and after pass `late_abandon_pass` (1-based; 0 = never) when less
    /// than `late_abandon_below_fraction` of the model is. Both tests count
    /// the vertices spreading has reached (the seeds' mesh shells only).
    int late_abandon_pass = 0;
    double late_abandon_below_fraction = 0.0;  ///< fraction of model vertices
    /// After spreading: ICP passes matching every model vertex (not only
    /// those reached from the seeds), then the final count over all vertices.
    int all_vertex_iterations = 2;
};

/// Result of verify_pose().
struct VerifiedPose {
    Eigen::Isometry3d model_to_scene = Eigen::Isometry3d::Identity();
    int matched = 0;              ///< model vertices in correspondence
    double matched_fraction = 0;  ///< matched / model vertices
    double rms_m = 0;             ///< RMS distance of the matched pairs, m
    int iterations = 0;
    std::vector<int> model_vertices;  ///< the matched model vertices
    std::vector<int> scene_points;    ///< their scene points (same order)
};

/// Verifies `initial` (model -> scene). `seeds` are the model vertices of the
/// grouped correspondences; spreading starts from them.
VerifiedPose verify_pose(const OrientedPoints& model,
                         const VertexAdjacency& model_adjacency,
                         const OrientedPoints& scene, const KdTree& scene_tree,
                         const Eigen::Isometry3d& initial,
                         const std::vector<int>& seeds, double resolution_m,
                         const VerifyParams& params = {});

}  // namespace artisan
