// A scan's range and intensity pictures (scan_pictures.h).
#include "artisan/scan_pictures.h"

#include <cmath>
#include <vector>

namespace artisan::tools {

ScanPictures scan_pictures(const OrganizedCloud& c) {
    const int W = std::max(1, c.width), H = std::max(1, c.height);
    ScanPictures out{PngCanvas(W, H, 0), PngCanvas(W, H, 0)};
    std::vector<double> r(std::size_t(c.points.rows()), NAN);
    double lo = INFINITY, hi = -INFINITY;
    for (Eigen::Index i = 0; i < c.points.rows(); ++i)
        if (c.points.row(i).allFinite()) {
            r[std::size_t(i)] = (c.points.row(i).transpose() - c.sensor_origin).norm();
            lo = std::min(lo, r[std::size_t(i)]);
            hi = std::max(hi, r[std::size_t(i)]);
        }
    std::vector<float> intensity = c.intensity;
    if (intensity.empty())  // no intensity: shade by range, so the picture still helps
        for (double ri : r) intensity.push_back(std::isfinite(ri) ? float(1.0 / (ri * ri)) : 0.0f);
    float imax = 0;
    for (float v : intensity) imax = std::max(imax, v);
    for (int v = 0; v < c.height; ++v)
        for (int u = 0; u < c.width; ++u) {
            const std::size_t i = std::size_t(v) * std::size_t(c.width) + std::size_t(u);
            if (!std::isfinite(r[i])) {
                out.range.set(u, v, 10, 10, 60);
                out.intensity.set(u, v, 10, 10, 60);
                continue;
            }
            const auto g = std::uint8_t(40 + 215 * (hi > lo ? (hi - r[i]) / (hi - lo) : 1.0));
            const auto q = std::uint8_t(imax > 0 ? 255.0 * std::sqrt(intensity[i] / imax) : 0);
            out.range.set(u, v, g, g, g);
            out.intensity.set(u, v, q, q, q);
        }
    return out;
}

}  // namespace artisan::tools
