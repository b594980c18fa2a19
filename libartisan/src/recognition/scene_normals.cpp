// Scene normals at the models' scale: a model's oriented point has the
// normal of a plane fitted to its one-ring, about one model resolution
// across. On a scan finer than the models, each scene normal is refitted to
// the scene points within that distance (spin/refit_normals.h).
#include "artisan/core/median.h"
#include "artisan/spin/refit_normals.h"
#include "stages.h"

namespace artisan::detail {

double median_model_resolution(const Library& lib) {
    std::vector<double> res;
    for (const auto& m : lib.models) res.push_back(m.resolution_m);
    return median(std::move(res));
}

OrientedPoints scene_at_model_scale(const OrientedPoints& scene,
                                    double scene_resolution_m, const Library& lib,
                                    const SceneNormalParams& P, int threads) {
    const double radius = P.radius_model_resolutions * median_model_resolution(lib);
    if (!(radius > scene_resolution_m)) return scene;
    return refit_normals(scene, {.radius_m = radius, .threads = threads});
}

}  // namespace artisan::detail
