#include "artisan/pose/verify_pose.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "artisan/pose/rigid_transform.h"

namespace artisan {
namespace {

struct Spread {
    std::vector<int> model, scene;
    double sum2 = 0;
};

/// Breadth-first spreading over the model mesh from the seeds under pose T:
/// a vertex joins when its closest scene point is within `dist` and the
/// normals agree; only joined vertices pass the spreading on.
Spread spread(const OrientedPoints& model, const VertexAdjacency& adj,
              const OrientedPoints& scene, const KdTree& tree,
              const Eigen::Isometry3d& T, const std::vector<int>& seeds,
              double dist, double min_cos, std::vector<char>& visited) {
    Spread s;
    std::fill(visited.begin(), visited.end(), 0);
    std::deque<int> queue;
    for (int v : seeds)
        if (v >= 0 && v < int(visited.size()) && !visited[std::size_t(v)]) {
            visited[std::size_t(v)] = 1;
            queue.push_back(v);
        }
    const Eigen::Matrix3d R = T.linear();
    while (!queue.empty()) {
        const int v = queue.front();
        queue.pop_front();
        const Eigen::Vector3d q = T * model.points.row(v).transpose();
        const Neighbor nb = tree.nearest_within(q, dist);
        if (nb.index < 0) continue;
        const Eigen::Vector3d nm = R * model.normals.row(v).transpose();
        if (nm.dot(scene.normals.row(nb.index).transpose()) < min_cos) continue;
        s.model.push_back(v);
        s.scene.push_back(int(nb.index));
        s.sum2 += nb.distance2;
        for (auto i = adj.offset[std::size_t(v)];
             i < adj.offset[std::size_t(v) + 1]; ++i) {
            const int w = adj.index[std::size_t(i)];
            if (!visited[std::size_t(w)]) {
                visited[std::size_t(w)] = 1;
                queue.push_back(w);
            }
        }
    }
    return s;
}

/// The matched pairs of a spread: posed model points, scene points, scene
/// normals.
struct Pairs {
    Points3 from, to;
    Normals3 normal;
};
Pairs pairs(const OrientedPoints& model, const OrientedPoints& scene,
            const Eigen::Isometry3d& T, const Spread& s) {
    const Eigen::Index n = Eigen::Index(s.model.size());
    Pairs p{Points3(n, 3), Points3(n, 3), Normals3(n, 3)};
    for (Eigen::Index i = 0; i < n; ++i) {
        p.from.row(i) =
            (T * model.points.row(s.model[std::size_t(i)]).transpose())
                .transpose();
        p.to.row(i) = scene.points.row(s.scene[std::size_t(i)]);
        p.normal.row(i) = scene.normals.row(s.scene[std::size_t(i)]);
    }
    return p;
}

/// Every model vertex with a close, like-facing scene point under T.
Spread match_all(const OrientedPoints& model, const OrientedPoints& scene,
                 const KdTree& tree, const Eigen::Isometry3d& T, double dist,
                 double min_cos) {
    Spread s;
    const Eigen::Matrix3d R = T.linear();
    for (Eigen::Index v = 0; v < model.size(); ++v) {
        const Eigen::Vector3d q = T * model.points.row(v).transpose();
        const Neighbor nb = tree.nearest_within(q, dist);
        if (nb.index < 0) continue;
        const Eigen::Vector3d nm = R * model.normals.row(v).transpose();
        if (nm.dot(scene.normals.row(nb.index).transpose()) < min_cos) continue;
        s.model.push_back(int(v));
        s.scene.push_back(int(nb.index));
        s.sum2 += nb.distance2;
    }
    return s;
}

}  // namespace

VerifiedPose verify_pose(const OrientedPoints& model,
                         const VertexAdjacency& model_adjacency,
                         const OrientedPoints& scene, const KdTree& scene_tree,
                         const Eigen::Isometry3d& initial,
                         const std::vector<int>& seeds, double resolution_m,
                         const VerifyParams& params) {
    VerifiedPose out;
    out.model_to_scene = initial;
    std::vector<char> visited(std::size_t(model.size()), 0);
    const double min_cos = std::cos(params.max_normal_angle_deg * M_PI / 180.0);
    const double d0 = params.start_distance_resolutions * resolution_m,
                 d1 = params.final_distance_resolutions * resolution_m;
    Eigen::Isometry3d T = initial;
    const int iterations = std::max(1, params.max_iterations);
    Spread s;
    bool abandoned = false;
    for (int it = 0; it < iterations; ++it) {
        // The match distance shrinks linearly over the first half.
        const double f =
            std::min(1.0, double(it) / std::max(1.0, 0.5 * iterations));
        const double dist = d0 + (d1 - d0) * f;
        s = spread(model, model_adjacency, scene, scene_tree, T, seeds, dist,
                   min_cos, visited);
        out.iterations = it + 1;
        if (s.model.size() < 3) break;
        // Hopeless hypotheses end early: after pass 2, and after pass
        // late_abandon_pass, each against its own fraction.
        const auto below = [&](double fraction) {
            return double(s.model.size()) < fraction * double(model.size());
        };
        if ((it == 1 && below(params.abandon_below_fraction)) ||
            (it + 1 == params.late_abandon_pass &&
             below(params.late_abandon_below_fraction))) {
            abandoned = true;
            break;
        }
        const Pairs pr = pairs(model, scene, T, s);
        const Points3 &from = pr.from, &to = pr.to;
        const Normals3& nrm = pr.normal;
        const Eigen::Index n = from.rows();
        // Point-to-plane once the match is close (more accurate: the scene
        // is sampled, not its surface), point-to-point while it is coarse.
        std::optional<Eigen::Isometry3d> D;
        if (it > 0) D = point_to_plane_step(from, to, nrm);
        if (!D) D = rigid_transform(from, to);
        if (!D) break;
        T = *D * T;
        // Converged when the farthest matched point moved less than the limit.
        double moved = 0;
        for (Eigen::Index i = 0; i < n; ++i)
            moved = std::max(moved, ((*D) * from.row(i).transpose() -
                                     from.row(i).transpose())
                                        .norm());
        if (moved < params.converged_m && f >= 1.0) break;
    }
    // Spreading reaches only the mesh components the seeds lie on; a model
    // of several shells (a handwheel on a stem) is then refined and counted
    // with every vertex that has a close, like-facing scene point.
    for (int it = 0; !abandoned && it <= params.all_vertex_iterations; ++it) {
        s = match_all(model, scene, scene_tree, T, d1, min_cos);
        if (it == params.all_vertex_iterations || s.model.size() < 6) break;
        const Pairs pr = pairs(model, scene, T, s);
        const Points3 &from = pr.from, &to = pr.to;
        const Normals3& nrm = pr.normal;
        auto D = point_to_plane_step(from, to, nrm);
        if (!D) D = rigid_transform(from, to);
        if (!D) break;
        T = *D * T;
    }
    out.model_to_scene = T;
    out.matched = int(s.model.size());
    out.matched_fraction =
        model.size() > 0 ? double(out.matched) / double(model.size()) : 0.0;
    out.rms_m = out.matched > 0 ? std::sqrt(s.sum2 / out.matched) : 0.0;
    out.model_vertices = std::move(s.model);
    out.scene_points = std::move(s.scene);
    return out;
}

}  // namespace artisan
