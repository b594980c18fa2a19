#include "artisan/pose/hypothesize_poses.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <unordered_map>

#include "artisan/pose/rigid_transform.h"

namespace artisan {
namespace {

bool consistent(const std::vector<PointCorrespondence>& list, int a, int b,
                const OrientedPoints& scene, const OrientedPoints& model,
                double T, double min_spread) {
    const auto &x = list[std::size_t(a)], &y = list[std::size_t(b)];
    if (x.scene == y.scene || x.model_point == y.model_point) return false;
    if ((model.points.row(x.model_point) - model.points.row(y.model_point))
            .norm() < min_spread)
        return false;
    return consistency_distance(scene, x.scene, y.scene, model, x.model_point,
                                y.model_point) < T &&
           consistency_distance(scene, y.scene, x.scene, model, y.model_point,
                                x.model_point) < T;
}

}  // namespace

std::vector<int> correspondence_inliers(
    const Eigen::Isometry3d& T, const std::vector<PointCorrespondence>& list,
    const OrientedPoints& scene, const OrientedPoints& model, double distance_m,
    double normal_deg) {
    std::vector<int> in;
    const double tol2 = distance_m * distance_m,
                 min_cos = std::cos(normal_deg * M_PI / 180.0);
    const Eigen::Matrix3d R = T.linear();
    for (int c = 0; c < int(list.size()); ++c) {
        const auto& x = list[std::size_t(c)];
        const Eigen::Vector3d q =
            T * model.points.row(x.model_point).transpose();
        if ((q - scene.points.row(x.scene).transpose()).squaredNorm() > tol2)
            continue;
        if ((R * model.normals.row(x.model_point).transpose())
                .dot(scene.normals.row(x.scene).transpose()) < min_cos)
            continue;
        in.push_back(c);
    }
    return in;
}

std::vector<int> seed_order(const std::vector<PointCorrespondence>& list,
                            bool spread) {
    std::vector<int> order(list.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return list[std::size_t(a)].similarity >
               list[std::size_t(b)].similarity;
    });
    if (!spread) return order;
    // Rank of each correspondence among its scene point's, by similarity.
    std::unordered_map<int, int> seen;
    std::vector<int> rank(list.size());
    for (int c : order)
        rank[std::size_t(c)] = seen[list[std::size_t(c)].scene]++;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return rank[std::size_t(a)] < rank[std::size_t(b)];
    });
    return order;
}

std::optional<Eigen::Isometry3d> pose_from_correspondences(
    const std::vector<int>& members,
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model) {
    const Eigen::Index n = Eigen::Index(members.size());
    Points3 from(n, 3), to(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
        const auto& c = list[std::size_t(members[std::size_t(i)])];
        from.row(i) = model.points.row(c.model_point);
        to.row(i) = scene.points.row(c.scene);
    }
    return rigid_transform(from, to);
}

std::vector<PoseHypothesis> hypothesize_poses(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, double resolution_m, double model_size_m,
    Seed seed, const HypothesisParams& p) {
    std::vector<PoseHypothesis> found;
    const int n = int(list.size());
    if (n < 3) return found;
    const std::vector<int> order = seed_order(list, p.spread_seeds);
    const double tol = p.inlier_resolutions * resolution_m,
                 spread = p.min_spread_resolutions * resolution_m;
    std::mt19937_64 rng(seed);
    const int seeds = std::min(n, p.seeds);
    for (int si = 0; si < seeds; ++si) {
        const int s = order[std::size_t(si)];
        std::vector<int> partners;
        for (int c = 0; c < n; ++c)
            if (c != s && consistent(list, s, c, scene, model,
                                     p.consistency_threshold, spread))
                partners.push_back(c);
        if (partners.size() < 2) continue;
        std::vector<int> best_in;
        Eigen::Isometry3d best_T = Eigen::Isometry3d::Identity();
        std::uniform_int_distribution<std::size_t> pick(0, partners.size() - 1);
        for (int t = 0; t < p.trials_per_seed; ++t) {
            const int a = partners[pick(rng)], b = partners[pick(rng)];
            if (a == b || !consistent(list, a, b, scene, model,
                                      p.consistency_threshold, spread))
                continue;
            const auto T =
                pose_from_correspondences({s, a, b}, list, scene, model);
            if (!T) continue;
            auto in = correspondence_inliers(*T, list, scene, model, tol,
                                             p.inlier_normal_deg);
            if (in.size() > best_in.size()) {
                best_in = std::move(in);
                best_T = *T;
            }
        }
        if (int(best_in.size()) < p.min_inliers) continue;
        // Re-estimate from the inliers, then collect them again.
        if (auto T = pose_from_correspondences(best_in, list, scene, model)) {
            auto in = correspondence_inliers(*T, list, scene, model, tol,
                                             p.inlier_normal_deg);
            if (in.size() >= best_in.size()) {
                best_in = std::move(in);
                best_T = *T;
            }
        }
        found.push_back({best_T, std::move(best_in)});
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const PoseHypothesis& a, const PoseHypothesis& b) {
                         return a.inliers.size() > b.inliers.size();
                     });
    // One per pose: drop hypotheses near a better one.
    const Eigen::Vector3d c = model.points.colwise().mean().transpose();
    std::vector<PoseHypothesis> out;
    for (auto& h : found) {
        if (int(out.size()) >= p.max_hypotheses) break;
        bool same = false;
        for (const auto& o : out) {
            const double d =
                (h.model_to_scene * c - o.model_to_scene * c).norm();
            const Eigen::AngleAxisd r(o.model_to_scene.linear().transpose() *
                                      h.model_to_scene.linear());
            if (d < p.same_pose_fraction * model_size_m &&
                std::abs(r.angle()) < 10.0 * M_PI / 180.0) {
                same = true;
                break;
            }
        }
        if (!same) out.push_back(std::move(h));
    }
    return out;
}

}  // namespace artisan
