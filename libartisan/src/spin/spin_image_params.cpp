#include "artisan/spin/spin_image_params.h"

#include <cmath>
#include <fmt/format.h>

#include "artisan/core/error.h"

namespace artisan {

void validate(const SpinImageParams& p) {
    if (!(p.bin_size_m > 0) || !std::isfinite(p.bin_size_m))
        throw InputError(fmt::format(
            "SpinImageParams.bin_size_m must be > 0 m (resolved), got {}",
            p.bin_size_m));
    if (p.image_width_bins < 2 || p.image_width_bins > 256)
        throw InputError(fmt::format(
            "SpinImageParams.image_width_bins must be in [2, 256], got {}",
            p.image_width_bins));
    if (!(p.support_angle_deg > 0) || p.support_angle_deg > 180)
        throw InputError(fmt::format(
            "SpinImageParams.support_angle_deg must be in (0, 180], got {}",
            p.support_angle_deg));
}

std::string params_key(const SpinImageParams& p) {
    return fmt::format("bin={:.9f}m w={} angle={:g}deg", p.bin_size_m,
                       p.image_width_bins, p.support_angle_deg);
}

}  // namespace artisan
