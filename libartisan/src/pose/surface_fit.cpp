#include "artisan/pose/surface_fit.h"

#include <algorithm>
#include <cmath>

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
        const double d2 =
            surface.nearest(to_model * scene.row(i).transpose()).distance2;
        terms.push_back(d2 < t2 ? 1.0 - d2 / t2 : 0.0);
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

}  // namespace

SymmetricTurn best_symmetric_turn(const KdTree& surface, const Points3& scene,
                                  const std::vector<int>& which,
                                  const Eigen::Isometry3d& model_to_scene,
                                  const std::vector<NearSymmetry>& symmetries,
                                  double tolerance_m, double min_z,
                                  int fit_points, int finalists) {
    // The candidates: all turns, or the best `finalists` on a fifth of the
    // points.
    std::vector<std::size_t> candidates(symmetries.size());
    for (std::size_t s = 0; s < candidates.size(); ++s) candidates[s] = s;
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
    const std::vector<double> base =
        surface_fit_terms(surface, scene, points, model_to_scene, tolerance_m);
    for (double t : base) best.fit_of_pose += t;
    best.fit = best.fit_of_pose;
    for (std::size_t s : candidates) {
        const Eigen::Isometry3d T = model_to_scene * symmetries[s].transform;
        const std::vector<double> terms =
            surface_fit_terms(surface, scene, points, T, tolerance_m);
        double fit = 0, sum = 0, sum2 = 0;
        for (std::size_t i = 0; i < terms.size(); ++i) {
            const double d = terms[i] - base[i];
            fit += terms[i];
            sum += d;
            sum2 += d * d;
        }
        const double z = sum2 > 0 ? sum / std::sqrt(sum2) : 0.0;
        if (z >= min_z && fit > best.fit) {
            best.fit = fit;
            best.z = z;
            best.model_to_scene = T;
            best.symmetry = int(s);
        }
    }
    return best;
}

}  // namespace artisan
