#include "artisan/pose/surface_fit.h"

#include <algorithm>

namespace artisan {

double surface_fit(const KdTree& surface, const Points3& scene,
                   const std::vector<int>& which,
                   const Eigen::Isometry3d& model_to_scene,
                   double tolerance_m) {
    const Eigen::Isometry3d to_model = model_to_scene.inverse();
    const double t2 = tolerance_m * tolerance_m;
    double fit = 0;
    for (int i : which) {
        const double d2 =
            surface.nearest(to_model * scene.row(i).transpose()).distance2;
        if (d2 < t2) fit += 1.0 - d2 / t2;
    }
    return fit;
}

SymmetricTurn best_symmetric_turn(const KdTree& surface, const Points3& scene,
                                  const std::vector<int>& which,
                                  const Eigen::Isometry3d& model_to_scene,
                                  const std::vector<NearSymmetry>& symmetries,
                                  double tolerance_m, double min_gain) {
    SymmetricTurn best;
    best.model_to_scene = model_to_scene;
    best.fit = best.fit_of_pose =
        surface_fit(surface, scene, which, model_to_scene, tolerance_m);
    double best_alt = best.fit * (1.0 + min_gain);
    for (std::size_t s = 0; s < symmetries.size(); ++s) {
        const Eigen::Isometry3d T = model_to_scene * symmetries[s].transform;
        const double f = surface_fit(surface, scene, which, T, tolerance_m);
        if (f > best_alt) {
            best_alt = f;
            best.fit = f;
            best.model_to_scene = T;
            best.symmetry = int(s);
        }
    }
    return best;
}

}  // namespace artisan
