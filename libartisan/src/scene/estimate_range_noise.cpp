#include "artisan/scene/estimate_range_noise.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/core/median.h"

namespace artisan {
namespace {

/// Kept share of the triples: the 10 percent with the largest second
/// differences (depth edges, mixed pixels, corners) are left out.
constexpr double kKept = 0.9;
/// E[Z^2 | |Z| < z] for a standard normal Z and z its two-sided 90 percent
/// point (1.6449): 1 - 2 z phi(z) / 0.9.
constexpr double kTrimmedSecondMoment = 0.6231;

/// sqrt of the mean of the squares of the smallest kKept of `v` (absolute
/// values), scaled to the standard deviation of a Gaussian. A mean of
/// squares and not a median: a quantised range (a laser's range step) makes
/// the second differences take a few discrete values, where a median jumps
/// from one step to the next; the trimmed mean moves smoothly with the noise.
double trimmed_sigma(std::vector<double>& v) {
    const std::size_t keep = std::max<std::size_t>(1, std::size_t(kKept * double(v.size())));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(keep - 1), v.end());
    double sum = 0;
    for (std::size_t i = 0; i < keep; ++i) sum += v[i] * v[i];
    return std::sqrt(sum / double(keep) / kTrimmedSecondMoment);
}

}  // namespace

RangeNoise estimate_range_noise(const OrganizedCloud& cloud,
                                const RangeNoiseParams& params) {
    const int W = cloud.width, H = cloud.height;
    const PixelRect r = resolve_roi(params.roi, W, H);
    if (!(params.max_edge_ratio > 0))
        throw InputError(fmt::format(
            "RangeNoiseParams.max_edge_ratio must be > 0, got {}", params.max_edge_ratio));
    const Eigen::Vector3d o = cloud.sensor_origin;
    auto point = [&](int u, int v) -> Eigen::Vector3d {
        return cloud.points.row(Eigen::Index(v) * W + u).transpose();
    };
    std::vector<double> ratios, spacings, deviations;
    // One triple: a - 2b + c along b's line of sight, against the spacing
    // across it.
    auto measure = [&](int ua, int va, int ub, int vb, int uc, int vc) {
        if (!cloud.valid(ua, va) || !cloud.valid(ub, vb) || !cloud.valid(uc, vc)) return;
        const Eigen::Vector3d a = point(ua, va), b = point(ub, vb), c = point(uc, vc);
        const Eigen::Vector3d ray = (b - o).normalized();
        const Eigen::Vector3d span = c - a;
        const double lateral = 0.5 * (span - ray * ray.dot(span)).norm();
        if (!(lateral > 0)) return;
        const double limit = params.max_edge_ratio * lateral;
        if ((a - b).norm() > limit || (c - b).norm() > limit) return;
        const double d = std::abs(ray.dot(a - 2.0 * b + c));
        ratios.push_back(d / lateral);
        spacings.push_back(lateral);
        deviations.push_back(d);
    };
    for (int v = r.y0; v < r.y1; ++v)
        for (int u = r.x0; u < r.x1; ++u) {
            if (u > r.x0 && u + 1 < r.x1) measure(u - 1, v, u, v, u + 1, v);
            if (v > r.y0 && v + 1 < r.y1) measure(u, v - 1, u, v, u, v + 1);
        }
    RangeNoise out;
    out.triples = Eigen::Index(ratios.size());
    if (ratios.empty()) return out;
    // d ~ N(0, 6 sigma^2).
    const double to_sigma = 1.0 / std::sqrt(6.0);
    out.ratio = trimmed_sigma(ratios) * to_sigma;
    out.sigma_m = trimmed_sigma(deviations) * to_sigma;
    out.spacing_m = median(std::move(spacings));
    return out;
}

}  // namespace artisan
