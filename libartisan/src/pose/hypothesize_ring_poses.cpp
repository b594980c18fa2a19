#include "artisan/pose/hypothesize_ring_poses.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "artisan/pose/rigid_transform.h"

namespace artisan {

std::vector<int> ring_inliers(const Eigen::Isometry3d& T,
                              const std::vector<PointCorrespondence>& list,
                              const OrientedPoints& scene,
                              const std::vector<RingPoint>& rings,
                              const RevolutionAxis& axis, double distance_m,
                              double normal_deg, Points3* turned,
                              const std::vector<int>* among) {
    std::vector<int> in;
    std::vector<Eigen::Vector3d> pts;
    const double tol2 = distance_m * distance_m,
                 min_cos = std::cos(normal_deg * M_PI / 180.0);
    const Eigen::Isometry3d Ti = T.inverse();
    const int n = among ? int(among->size()) : int(list.size());
    for (int k = 0; k < n; ++k) {
        const int c = among ? (*among)[std::size_t(k)] : k;
        const auto& x = list[std::size_t(c)];
        const RingPoint& m = rings[std::size_t(x.model_point)];
        const Eigen::Vector3d q = Ti * scene.points.row(x.scene).transpose();
        // Distance from q to m's ring: in the (radius, height) half-plane.
        const Eigen::Vector3d v = q - axis.centre;
        const double z = v.dot(axis.axis);
        const double rho = (v - z * axis.axis).norm();
        if ((rho - m.r) * (rho - m.r) + (z - m.z) * (z - m.z) > tol2) continue;
        Eigen::Vector3d mt, nt;
        ring_point_towards(axis, m, q, mt, nt);
        if ((Ti.linear() * scene.normals.row(x.scene).transpose()).dot(nt) <
            min_cos)
            continue;
        in.push_back(c);
        if (turned) pts.push_back(mt);
    }
    if (turned) {
        turned->resize(Eigen::Index(pts.size()), 3);
        for (std::size_t i = 0; i < pts.size(); ++i)
            turned->row(Eigen::Index(i)) = pts[i].transpose();
    }
    return in;
}

namespace {

std::optional<Eigen::Isometry3d> pose_of(
    const std::vector<int>& members, const Points3& turned,
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene) {
    const Eigen::Index n = Eigen::Index(members.size());
    Points3 to(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
        to.row(i) =
            scene.points.row(list[std::size_t(members[std::size_t(i)])].scene);
    return rigid_transform(turned, to);
}

}  // namespace

std::vector<RingPoseHypothesis> hypothesize_ring_poses(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, const std::vector<RingPoint>& rings,
    const RevolutionAxis& axis, double resolution_m, double model_size_m,
    Seed seed, const HypothesisParams& p) {
    std::vector<RingPoseHypothesis> found;
    const int n = int(list.size());
    if (n < 3) return found;
    const std::vector<int> order = seed_order(list, p.spread_seeds);
    const double tol = p.inlier_resolutions * resolution_m,
                 spread2 = std::pow(p.min_spread_resolutions * resolution_m, 2);
    std::mt19937_64 rng(seed);
    const int seeds = std::min(n, p.seeds);
    for (int si = 0; si < seeds; ++si) {
        const int s = order[std::size_t(si)];
        const auto& S = list[std::size_t(s)];
        // Partners turned along their rings to agree with the seed.
        std::vector<int> partners;
        std::vector<Eigen::Vector3d> pp, pn;  // turned model points, normals
        for (int c = 0; c < n; ++c) {
            const auto& C = list[std::size_t(c)];
            if (c == s || C.scene == S.scene) continue;
            if ((scene.points.row(C.scene) - scene.points.row(S.scene))
                    .squaredNorm() < spread2)
                continue;
            const RingConsistency rc = ring_consistency(
                scene.points.row(S.scene).transpose(),
                scene.normals.row(S.scene).transpose(),
                scene.points.row(C.scene).transpose(),
                scene.normals.row(C.scene).transpose(),
                rings[std::size_t(S.model_point)],
                rings[std::size_t(C.model_point)], p.consistency_threshold);
            if (!(rc.distance < p.consistency_threshold)) continue;
            const Eigen::Isometry3d R = turn_about(axis, rc.turn_rad);
            partners.push_back(c);
            pp.push_back(R * model.points.row(C.model_point).transpose());
            pn.push_back(R.linear() *
                         model.normals.row(C.model_point).transpose());
        }
        if (partners.size() < 2) continue;
        std::vector<int> among = partners;
        among.push_back(s);
        std::vector<int> best_in;
        Eigen::Isometry3d best_T = Eigen::Isometry3d::Identity();
        std::uniform_int_distribution<std::size_t> pick(0, partners.size() - 1);
        const Eigen::Vector3d sq = model.points.row(S.model_point).transpose();
        for (int t = 0; t < p.trials_per_seed; ++t) {
            const std::size_t a = pick(rng), b = pick(rng);
            if (a == b) continue;
            const auto &A = list[std::size_t(partners[a])],
                       &B = list[std::size_t(partners[b])];
            if (A.scene == B.scene) continue;
            if (!(consistency_distance(scene.points.row(A.scene).transpose(),
                                       scene.normals.row(A.scene).transpose(),
                                       scene.points.row(B.scene).transpose(),
                                       scene.normals.row(B.scene).transpose(),
                                       pp[a], pn[a], pp[b],
                                       pn[b]) < p.consistency_threshold))
                continue;
            Points3 from(3, 3), to(3, 3);
            from.row(0) = sq.transpose();
            from.row(1) = pp[a].transpose();
            from.row(2) = pp[b].transpose();
            to.row(0) = scene.points.row(S.scene);
            to.row(1) = scene.points.row(A.scene);
            to.row(2) = scene.points.row(B.scene);
            const auto T = rigid_transform(from, to);
            if (!T) continue;
            auto in = ring_inliers(*T, list, scene, rings, axis, tol,
                                   p.inlier_normal_deg, nullptr, &among);
            if (in.size() > best_in.size()) {
                best_in = std::move(in);
                best_T = *T;
            }
        }
        if (int(best_in.size()) < p.min_inliers) continue;
        // Re-estimate from the turned inliers, then collect them again.
        Points3 turned;
        best_in = ring_inliers(best_T, list, scene, rings, axis, tol,
                               p.inlier_normal_deg, &turned);
        if (auto T = pose_of(best_in, turned, list, scene)) {
            Points3 t2;
            auto in = ring_inliers(*T, list, scene, rings, axis, tol,
                                   p.inlier_normal_deg, &t2);
            if (in.size() >= best_in.size()) {
                best_in = std::move(in);
                best_T = *T;
                turned = std::move(t2);
            }
        }
        if (int(best_in.size()) < p.min_inliers) continue;
        found.push_back({best_T, std::move(best_in), std::move(turned)});
    }
    std::stable_sort(
        found.begin(), found.end(),
        [](const RingPoseHypothesis& a, const RingPoseHypothesis& b) {
            return a.inliers.size() > b.inliers.size();
        });
    // One per pose: the pose about the axis is not yet known, so poses whose
    // axes (and centres) agree are one.
    std::vector<RingPoseHypothesis> out;
    for (auto& h : found) {
        if (int(out.size()) >= p.max_hypotheses) break;
        bool same = false;
        for (const auto& o : out) {
            const double d = (h.model_to_scene * axis.centre -
                              o.model_to_scene * axis.centre)
                                 .norm();
            const double cosang =
                (h.model_to_scene.linear() * axis.axis)
                    .dot(o.model_to_scene.linear() * axis.axis);
            if (d < p.same_pose_fraction * model_size_m &&
                cosang > std::cos(10.0 * M_PI / 180.0)) {
                same = true;
                break;
            }
        }
        if (!same) out.push_back(std::move(h));
    }
    return out;
}

}  // namespace artisan
