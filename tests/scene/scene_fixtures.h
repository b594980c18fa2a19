#pragma once
// Organized clouds built in code: a pinhole camera (fx = fy = f, centre in the
// middle) looking along +z at surfaces given as a depth function z(x/z, y/z).
#include <functional>

#include "artisan/sensor/range_image.h"

namespace artisan::scene_fixtures {

/// Ray through pixel (u, v) for a W x H pinhole with focal length f (pixels).
inline Eigen::Vector3d pinhole_ray(int u, int v, int W, int H, double f) {
    return Eigen::Vector3d((u - (W - 1) / 2.0) / f, (v - (H - 1) / 2.0) / f,
                           1.0)
        .normalized();
}

/// Each pixel's point = ray * range(ray); range NaN = no return.
inline OrganizedCloud cloud_from(
    int W, int H, double f,
    const std::function<double(const Eigen::Vector3d&, int, int)>& range) {
    OrganizedCloud c;
    c.width = W;
    c.height = H;
    c.points.resize(Eigen::Index(W) * H, 3);
    for (int v = 0; v < H; ++v)
        for (int u = 0; u < W; ++u) {
            const Eigen::Vector3d d = pinhole_ray(u, v, W, H, f);
            c.points.row(Eigen::Index(v) * W + u) =
                (d * range(d, u, v)).transpose();
        }
    return c;
}

/// Range along ray d to the plane n . x = offset (NaN if parallel or behind).
inline double plane_range(const Eigen::Vector3d& d, const Eigen::Vector3d& n,
                          double offset) {
    const double t = offset / n.dot(d);
    return t > 0 ? t : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace artisan::scene_fixtures
