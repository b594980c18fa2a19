#include "artisan/pose/surface_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

std::vector<double> surface_fit_terms(const KdTree& surface,
                                      const Points3& scene,
                                      const std::vector<int>& which,
                                      const Eigen::Isometry3d& model_to_scene,
                                      double tolerance_m) {
    const Eigen::Isometry3d to_model = model_to_scene.inverse();
    const double t2 = tolerance_m * tolerance_m;
    std::vector<double> terms;
    terms.reserve(which.size());
    for (int i : which) {
        const Neighbor nb = surface.nearest_within(
            to_model * scene.row(i).transpose(), tolerance_m);
        const double d2 = nb.distance2;
        terms.push_back(nb.index >= 0 && d2 < t2 ? 1.0 - d2 / t2 : 0.0);
    }
    return terms;
}

double surface_fit(const KdTree& surface, const Points3& scene,
                   const std::vector<int>& which,
                   const Eigen::Isometry3d& model_to_scene,
                   double tolerance_m) {
    double fit = 0;
    for (double t :
         surface_fit_terms(surface, scene, which, model_to_scene, tolerance_m))
        fit += t;
    return fit;
}

namespace {

// At most `cap` of `all`, evenly spread.
std::vector<int> spread_evenly(const std::vector<int>& all, int cap) {
    const std::size_t n = std::size_t(std::max(1, cap));
    if (all.size() <= n) return all;
    std::vector<int> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(all[i * all.size() / n]);
    return out;
}

// sum d_i / sqrt(sum d_i^2) of d = a - b; 0 when a and b are alike.
double paired_z(const std::vector<double>& a, const std::vector<double>& b) {
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double d = a[i] - b[i];
        sum += d;
        sum2 += d * d;
    }
    return sum2 > 0 ? sum / std::sqrt(sum2) : 0.0;
}

}  // namespace

PoseChoice best_fitting_pose(const KdTree& surface, const Points3& scene,
                             const std::vector<int>& which,
                             const std::vector<Eigen::Isometry3d>& poses,
                             double tolerance_m, int fit_points, double min_z) {
    if (poses.empty()) throw InputError("best_fitting_pose: no poses given");
    const std::vector<int> points = spread_evenly(which, fit_points);
    PoseChoice best;
    std::vector<std::vector<double>> terms;
    for (std::size_t k = 0; k < poses.size(); ++k) {
        terms.push_back(
            surface_fit_terms(surface, scene, points, poses[k], tolerance_m));
        const double fit =
            std::accumulate(terms.back().begin(), terms.back().end(), 0.0);
        best.fits.push_back(fit);
        if (k == 0) {
            best.fit = fit;
            continue;
        }
        const double z = paired_z(terms.back(), terms[0]);
        if (z >= min_z && fit > best.fit) {
            best.index = int(k);
            best.fit = fit;
            best.z = z;
        }
    }
    best.margin_z = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < poses.size(); ++k)
        if (int(k) != best.index)
            best.margin_z =
                std::min(best.margin_z,
                         paired_z(terms[std::size_t(best.index)], terms[k]));
    return best;
}

bool same_pose(const Eigen::Matrix3d& relative,
               const std::vector<NearSymmetry>& symmetries,
               double same_pose_deg) {
    const double same = same_pose_deg * M_PI / 180.0;
    if (Eigen::AngleAxisd(relative).angle() < same) return true;
    for (const auto& e : symmetries)
        if (e.exact &&
            Eigen::AngleAxisd(relative * e.transform.linear().transpose())
                    .angle() < same)
            return true;
    return false;
}

std::vector<char> refuted_turns(const std::vector<double>& conflict,
                                const std::vector<NearSymmetry>& symmetries,
                                double same_pose_deg, double ratio,
                                double slack) {
    if (conflict.size() != symmetries.size() + 1)
        throw InputError("refuted_turns: " + std::to_string(conflict.size()) +
                         " conflict shares for " +
                         std::to_string(symmetries.size()) +
                         " symmetries (one more expected: the pose)");
    auto rotation = [&](std::size_t k) {
        return k == 0 ? Eigen::Matrix3d::Identity()
                      : Eigen::Matrix3d(symmetries[k - 1].transform.linear());
    };
    std::vector<char> out(conflict.size(), 0);
    for (std::size_t k = 0; k < conflict.size(); ++k)
        for (std::size_t j = 0; j < conflict.size() && !out[k]; ++j)
            out[k] = j != k && conflict[k] > ratio * conflict[j] + slack &&
                     !same_pose(rotation(k).transpose() * rotation(j),
                                symmetries, same_pose_deg);
    return out;
}

SymmetricTurn best_symmetric_turn(const KdTree& surface, const Points3& scene,
                                  const std::vector<int>& which,
                                  const Eigen::Isometry3d& model_to_scene,
                                  const std::vector<NearSymmetry>& symmetries,
                                  double tolerance_m,
                                  const SymmetricTurnParams& params,
                                  const std::vector<char>& refuted) {
    if (!refuted.empty() && refuted.size() != symmetries.size() + 1)
        throw InputError(
            "best_symmetric_turn: " + std::to_string(refuted.size()) +
            " refuted flags for " + std::to_string(symmetries.size()) +
            " symmetries (one more expected: the pose)");
    const bool pose_refuted = !refuted.empty() && refuted[0];
    const int fit_points = params.fit_points;
    const int finalists = params.finalists;
    // The candidates: all turns not refuted, or the best `finalists` of them
    // on a fifth of the points.
    std::vector<std::size_t> candidates;
    for (std::size_t s = 0; s < symmetries.size(); ++s)
        if (refuted.empty() || !refuted[s + 1]) candidates.push_back(s);
    if (int(candidates.size()) > finalists) {
        const std::vector<int> coarse = spread_evenly(which, fit_points / 5);
        std::vector<std::pair<double, std::size_t>> f;
        for (std::size_t s : candidates)
            f.push_back({-surface_fit(surface, scene, coarse,
                                      model_to_scene * symmetries[s].transform,
                                      tolerance_m),
                         s});
        std::stable_sort(f.begin(), f.end());
        candidates.resize(std::size_t(std::max(0, finalists)));
        for (std::size_t i = 0; i < candidates.size(); ++i)
            candidates[i] = f[i].second;
    }
    const std::vector<int> points = spread_evenly(which, fit_points);
    SymmetricTurn best;
    best.model_to_scene = model_to_scene;
    // Pose 0 is the pose as given, pose 1 + c candidate c; turn[k] is pose
    // k's model -> model transform.
    std::vector<Eigen::Isometry3d> turn{Eigen::Isometry3d::Identity()};
    std::vector<std::vector<double>> terms;
    terms.push_back(
        surface_fit_terms(surface, scene, points, model_to_scene, tolerance_m));
    for (double t : terms[0]) best.fit_of_pose += t;
    best.fit = best.fit_of_pose;
    std::size_t winner = 0;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        turn.push_back(symmetries[candidates[c]].transform);
        terms.push_back(surface_fit_terms(
            surface, scene, points, model_to_scene * turn.back(), tolerance_m));
        const double fit =
            std::accumulate(terms.back().begin(), terms.back().end(), 0.0);
        const double z = paired_z(terms.back(), terms[0]);
        // A refuted pose as given is beaten by any turn that fits better
        // than the turns before (the first turn by its fit alone).
        const bool better = pose_refuted
                                ? (winner == 0 || fit > best.fit)
                                : (z >= params.min_z && fit > best.fit);
        if (better) {
            best.fit = fit;
            best.z = z;
            best.model_to_scene = model_to_scene * turn.back();
            best.symmetry = int(candidates[c]);
            winner = c + 1;
        }
    }
    // The winner's rivals: the poses that are not it, nor it turned by an
    // exact symmetry (the same shape), to within same_pose_deg.
    auto same = [&](const Eigen::Isometry3d& relative) {
        return same_pose(relative.linear(), symmetries, params.same_pose_deg);
    };
    // Pose w's margin over its rivals and the rivals it does not beat by
    // alternative_z (model -> model, after pose w).
    auto rivals_of = [&](std::size_t w, double& margin,
                         std::vector<Eigen::Isometry3d>& alternatives) {
        margin = std::numeric_limits<double>::infinity();
        alternatives.clear();
        const Eigen::Isometry3d to_w = turn[w].inverse();
        for (std::size_t k = 0; k < terms.size(); ++k) {
            if (k == w || (k == 0 && pose_refuted)) continue;
            const Eigen::Isometry3d relative = to_w * turn[k];
            if (same(relative)) continue;
            const double z = paired_z(terms[w], terms[k]);
            margin = std::min(margin, z);
            if (z < params.alternative_z) alternatives.push_back(relative);
        }
    };
    rivals_of(winner, best.margin_z, best.alternatives);
    rivals_of(0, best.margin_z_of_pose, best.alternatives_of_pose);
    return best;
}

}  // namespace artisan
