#include "artisan/scene/choose_subsample.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "artisan/core/error.h"
#include "artisan/core/median.h"

namespace artisan {

SubsampleChoice choose_subsample(double full_resolution_m,
                                 std::vector<double> model_resolutions_m,
                                 double noise_ratio, const SubsampleParams& params) {
    if (!(full_resolution_m > 0) || !std::isfinite(full_resolution_m))
        throw InputError(fmt::format(
            "choose_subsample: the scene resolution must be > 0, got {}", full_resolution_m));
    if (model_resolutions_m.empty())
        throw InputError("choose_subsample: no model resolution given");
    for (double r : model_resolutions_m)
        if (!(r > 0) || !std::isfinite(r))
            throw InputError(fmt::format(
                "choose_subsample: a model resolution must be > 0, got {}", r));
    if (!(noise_ratio >= 0) || !std::isfinite(noise_ratio))
        throw InputError(fmt::format(
            "choose_subsample: the noise ratio must be >= 0, got {}", noise_ratio));
    if (!(params.max_noise_ratio >= 0) || !std::isfinite(params.max_noise_ratio))
        throw InputError(fmt::format(
            "SubsampleParams.max_noise_ratio must be >= 0, got {}", params.max_noise_ratio));
    SubsampleChoice c;
    c.median_model_resolution_m = median(std::move(model_resolutions_m));
    // An exact multiple counts (the small tolerances).
    c.for_models = std::max(
        1, int(std::floor(c.median_model_resolution_m / full_resolution_m + 1e-9)));
    c.for_noise = params.max_noise_ratio > 0
                      ? std::max(1, int(std::ceil(noise_ratio / params.max_noise_ratio - 1e-9)))
                      : c.for_models;
    c.subsample = std::min(c.for_models, c.for_noise);
    return c;
}

}  // namespace artisan
