#include "artisan/scene/grid_mesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fmt/format.h>

#include "artisan/core/error.h"

namespace artisan {

PixelRect resolve_roi(const PixelRect& roi, int W, int H) {
    PixelRect r = roi;
    if (r.x1 == 0) r.x1 = W;
    if (r.y1 == 0) r.y1 = H;
    if (r.x0 < 0 || r.y0 < 0 || r.x1 > W || r.y1 > H || r.x0 >= r.x1 ||
        r.y0 >= r.y1)
        throw InputError(fmt::format(
            "region of interest {},{},{},{} is empty or outside the {}x{} "
            "image (x0,y0,x1,y1 "
            "with x0 < x1 <= width, y0 < y1 <= height)",
            roi.x0, roi.y0, roi.x1, roi.y1, W, H));
    return r;
}

SceneSurface grid_mesh(const OrganizedCloud& cloud,
                       const GridMeshParams& params) {
    const int W = cloud.width, H = cloud.height;
    const PixelRect r = resolve_roi(params.roi, W, H);
    if (params.subsample < 1)
        throw InputError(
            fmt::format("subsample must be >= 1, got {}", params.subsample));
    if (!(params.max_edge_ratio > 0))
        throw InputError(
            fmt::format("GridMeshParams.max_edge_ratio must be > 0, got {}",
                        params.max_edge_ratio));
    const int k = params.subsample;
    const int gw = (r.x1 - r.x0 + k - 1) / k, gh = (r.y1 - r.y0 + k - 1) / k;
    // Vertex id of each sub-grid cell (-1 = no return).
    std::vector<int> id(std::size_t(gw) * gh, -1);
    SceneSurface s;
    s.width = W;
    s.height = H;
    s.sensor_origin = cloud.sensor_origin;
    const Eigen::Vector3d o = cloud.sensor_origin;
    s.points.resize(Eigen::Index(gw) * gh, 3);
    s.pixel.reserve(std::size_t(gw) * gh);
    Eigen::Index n = 0;
    for (int j = 0; j < gh; ++j)
        for (int i = 0; i < gw; ++i) {
            const int u = r.x0 + i * k, v = r.y0 + j * k;
            const Eigen::Index src = Eigen::Index(v) * W + u;
            if (!cloud.points.row(src).allFinite()) continue;
            id[std::size_t(j) * gw + i] = int(n);
            s.points.row(n++) = cloud.points.row(src);
            s.pixel.push_back(int(src));
        }
    s.points.conservativeResize(n, 3);
    const double ratio = params.max_edge_ratio;
    auto edge_ok = [&](int a, int b) {
        // Both points seen from the sensor.
        const Eigen::Vector3d pa = s.points.row(a).transpose() - o,
                              pb = s.points.row(b).transpose() - o;
        const double ra = pa.norm(), rb = pb.norm();
        const double dtheta =
            (pa / ra - pb / rb).norm();  // chord ~ angle for small angles
        return (pa - pb).norm() <= ratio * std::min(ra, rb) * dtheta;
    };
    std::vector<Eigen::Vector3i> faces;
    faces.reserve(std::size_t(n) * 2);
    auto add = [&](int a, int b, int c) {
        if (!edge_ok(a, b) || !edge_ok(b, c) || !edge_ok(c, a)) return;
        const Eigen::Vector3d pa = s.points.row(a).transpose();
        const Eigen::Vector3d nrm =
            (s.points.row(b).transpose() - pa)
                .cross(s.points.row(c).transpose() - pa);
        if (nrm.dot(pa - o) > 0) std::swap(b, c);  // face the sensor
        faces.emplace_back(a, b, c);
    };
    for (int j = 0; j + 1 < gh; ++j)
        for (int i = 0; i + 1 < gw; ++i) {
            const int p00 = id[std::size_t(j) * gw + i],
                      p10 = id[std::size_t(j) * gw + i + 1],
                      p01 = id[std::size_t(j + 1) * gw + i],
                      p11 = id[std::size_t(j + 1) * gw + i + 1];
            const int valid = (p00 >= 0) + (p10 >= 0) + (p01 >= 0) + (p11 >= 0);
            if (valid < 3) continue;
            if (valid == 3) {
                if (p00 < 0)
                    add(p10, p11, p01);
                else if (p10 < 0)
                    add(p00, p11, p01);
                else if (p01 < 0)
                    add(p00, p10, p11);
                else
                    add(p00, p10, p01);
                continue;
            }
            const double d1 =
                (s.points.row(p00) - s.points.row(p11)).squaredNorm();
            const double d2 =
                (s.points.row(p10) - s.points.row(p01)).squaredNorm();
            if (d1 <= d2) {
                add(p00, p10, p11);
                add(p00, p11, p01);
            } else {
                add(p00, p10, p01);
                add(p10, p11, p01);
            }
        }
    s.faces.resize(Eigen::Index(faces.size()), 3);
    for (std::size_t f = 0; f < faces.size(); ++f)
        s.faces.row(Eigen::Index(f)) = faces[f];
    // Drop vertices that ended up in no face.
    std::vector<char> used(std::size_t(n), 0);
    for (const auto& f : faces)
        for (int c = 0; c < 3; ++c) used[std::size_t(f[c])] = 1;
    keep_vertices(s, used);
    return s;
}

}  // namespace artisan
