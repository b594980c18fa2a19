#include "artisan/registration/line_of_sight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

LineOfSight::LineOfSight(const SceneSurface& surface,
                         std::vector<float> vertex_weight,
                         const LineOfSightParams& params)
    : origin_(surface.sensor_origin),
      points_(surface.points),
      faces_(surface.faces),
      weight_(std::move(vertex_weight)) {
    if (surface.face_count() == 0)
        throw InputError("LineOfSight: the view's surface has no triangles");
    if (weight_.size() != std::size_t(surface.vertex_count()))
        throw InputError("LineOfSight: " + std::to_string(weight_.size()) +
                         " weights for " +
                         std::to_string(surface.vertex_count()) + " vertices");
    if (!(params.pixel_m >= 0) || params.max_pixels < 2)
        throw InputError("LineOfSight: pixel_m must be >= 0 and max_pixels >= 2");
    const std::vector<char> usable = set_up_camera(params);
    rasterize(usable);
}

std::vector<char> LineOfSight::set_up_camera(const LineOfSightParams& params) {
    // Camera: z from the sensor towards the surface's centroid.
    const Eigen::Vector3d centroid = points_.colwise().mean().transpose();
    Eigen::Vector3d z = centroid - origin_;
    if (z.norm() <= 0) z = Eigen::Vector3d::UnitZ();
    z.normalize();
    const Eigen::Vector3d x = z.unitOrthogonal();
    const Eigen::Vector3d y = z.cross(x);
    to_camera_.row(0) = x.transpose();
    to_camera_.row(1) = y.transpose();
    to_camera_.row(2) = z.transpose();

    // Vertices within 75 degrees of the axis can be projected.
    const Eigen::Index nv = points_.rows();
    const double min_cos = std::cos(75.0 * M_PI / 180.0);
    camera_.resize(nv, 3);
    std::vector<char> usable(std::size_t(nv), 0);
    std::vector<double> depth;
    depth.reserve(std::size_t(nv));
    for (Eigen::Index v = 0; v < nv; ++v) {
        const Eigen::Vector3d c = to_camera_ * (points_.row(v).transpose() - origin_);
        camera_.row(v) = c.transpose();
        if (c.z() > min_cos * c.norm()) {
            usable[std::size_t(v)] = 1;
            depth.push_back(c.z());
        }
    }
    if (depth.empty())
        throw InputError("LineOfSight: no vertex lies in front of the sensor");
    std::nth_element(depth.begin(), depth.begin() + long(depth.size() / 2), depth.end());
    const double z_median = depth[depth.size() / 2];

    // The pitch: as asked, or half the median edge, at the median depth.
    double pixel = params.pixel_m;
    if (pixel == 0) {
        std::vector<double> edges;
        edges.reserve(std::size_t(faces_.rows()));
        for (Eigen::Index f = 0; f < faces_.rows(); ++f)
            edges.push_back((points_.row(faces_(f, 0)) - points_.row(faces_(f, 1))).norm());
        std::nth_element(edges.begin(), edges.begin() + long(edges.size() / 2), edges.end());
        pixel = 0.5 * edges[edges.size() / 2];
        if (!(pixel > 0)) pixel = 1e-3 * z_median;
    }
    focal_ = z_median / pixel;

    // Image bounds of the usable vertices; the pitch grows if they exceed max_pixels.
    double umin = std::numeric_limits<double>::infinity(), vmin = umin;
    double umax = -umin, vmax = -umin;
    for (Eigen::Index v = 0; v < nv; ++v) {
        if (!usable[std::size_t(v)]) continue;
        const double u = camera_(v, 0) / camera_(v, 2), w = camera_(v, 1) / camera_(v, 2);
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, w);
        vmax = std::max(vmax, w);
    }
    const double span = std::max(umax - umin, vmax - vmin);
    focal_ = std::min(focal_, (params.max_pixels - 3) / std::max(span, 1e-12));
    u0_ = 1 - focal_ * umin;
    v0_ = 1 - focal_ * vmin;
    width_ = int(std::ceil(focal_ * (umax - umin))) + 3;
    height_ = int(std::ceil(focal_ * (vmax - vmin))) + 3;
    return usable;
}

void LineOfSight::rasterize(const std::vector<char>& usable) {
    triangle_.assign(std::size_t(width_) * std::size_t(height_), -1);
    std::vector<double> zbuf(triangle_.size(), std::numeric_limits<double>::infinity());
    const auto& cam = camera_;
    plane_.resize(std::size_t(faces_.rows()));
    for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
        const Eigen::Vector3d a = points_.row(faces_(f, 0)).transpose(),
                              b = points_.row(faces_(f, 1)).transpose(),
                              c = points_.row(faces_(f, 2)).transpose();
        Eigen::Vector3d n = (b - a).cross(c - a);
        const double len = n.norm();
        plane_[std::size_t(f)] = Eigen::Vector4d::Zero();
        if (len <= 0) continue;
        n /= len;
        plane_[std::size_t(f)] << n, n.dot(a);
        const int i0 = faces_(f, 0), i1 = faces_(f, 1), i2 = faces_(f, 2);
        if (!usable[std::size_t(i0)] || !usable[std::size_t(i1)] || !usable[std::size_t(i2)])
            continue;
        // Screen positions and 1/z (linear in screen space).
        const Eigen::Vector2d p0(focal_ * cam(i0, 0) / cam(i0, 2) + u0_, focal_ * cam(i0, 1) / cam(i0, 2) + v0_),
            p1(focal_ * cam(i1, 0) / cam(i1, 2) + u0_, focal_ * cam(i1, 1) / cam(i1, 2) + v0_),
            p2(focal_ * cam(i2, 0) / cam(i2, 2) + u0_, focal_ * cam(i2, 1) / cam(i2, 2) + v0_);
        const double area = (p1 - p0).x() * (p2 - p0).y() - (p1 - p0).y() * (p2 - p0).x();
        if (std::abs(area) < 1e-12) continue;
        const double iz0 = 1 / cam(i0, 2), iz1 = 1 / cam(i1, 2), iz2 = 1 / cam(i2, 2);
        const int xa = std::max(0, int(std::ceil(std::min({p0.x(), p1.x(), p2.x()})))),
                  xb = std::min(width_ - 1, int(std::floor(std::max({p0.x(), p1.x(), p2.x()})))),
                  ya = std::max(0, int(std::ceil(std::min({p0.y(), p1.y(), p2.y()})))),
                  yb = std::min(height_ - 1, int(std::floor(std::max({p0.y(), p1.y(), p2.y()}))));
        for (int py = ya; py <= yb; ++py)
            for (int px = xa; px <= xb; ++px) {
                const Eigen::Vector2d q(px, py);
                const double w0 = ((p1 - q).x() * (p2 - q).y() - (p1 - q).y() * (p2 - q).x()) / area;
                const double w1 = ((p2 - q).x() * (p0 - q).y() - (p2 - q).y() * (p0 - q).x()) / area;
                const double w2 = 1 - w0 - w1;
                if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
                const double zq = 1 / (w0 * iz0 + w1 * iz1 + w2 * iz2);
                const std::size_t k = std::size_t(py) * std::size_t(width_) + std::size_t(px);
                if (zq < zbuf[k]) {
                    zbuf[k] = zq;
                    triangle_[k] = int(f);
                }
            }
    }
    camera_.resize(0, 3);  // only needed while drawing
}

std::optional<SightSample> LineOfSight::sample(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d rel = p - origin_;
    const Eigen::Vector3d c = to_camera_ * rel;
    if (!(c.z() > 0)) return std::nullopt;
    const long px = std::lround(focal_ * c.x() / c.z() + u0_),
               py = std::lround(focal_ * c.y() / c.z() + v0_);
    if (px < 0 || py < 0 || px >= width_ || py >= height_) return std::nullopt;
    const int f = triangle_[std::size_t(py) * std::size_t(width_) + std::size_t(px)];
    if (f < 0) return std::nullopt;
    const double range = rel.norm();
    const Eigen::Vector3d d = rel / range;
    const Eigen::Vector4d& pl = plane_[std::size_t(f)];
    const Eigen::Vector3d n = pl.head<3>();
    const double nd = n.dot(d);
    if (std::abs(nd) < 1e-6) return std::nullopt;
    const double t = (pl[3] - n.dot(origin_)) / nd;
    // Barycentric coordinates of the hit, clamped onto the triangle.
    const Eigen::Vector3d hit = origin_ + t * d;
    const Eigen::Vector3d a = points_.row(faces_(f, 0)).transpose(),
                          b = points_.row(faces_(f, 1)).transpose(),
                          cc = points_.row(faces_(f, 2)).transpose();
    const Eigen::Vector3d nn = (b - a).cross(cc - a);
    const double den = nn.squaredNorm();
    double wa = nn.dot((b - hit).cross(cc - hit)) / den;
    double wb = nn.dot((cc - hit).cross(a - hit)) / den;
    double wc = 1 - wa - wb;
    wa = std::max(0.0, wa);
    wb = std::max(0.0, wb);
    wc = std::max(0.0, wc);
    const double s = wa + wb + wc;
    const double w = (wa * weight_[std::size_t(faces_(f, 0))] +
                      wb * weight_[std::size_t(faces_(f, 1))] +
                      wc * weight_[std::size_t(faces_(f, 2))]) / s;
    return SightSample{.signed_distance_m = t - range,
                       .normal_distance_m = (t - range) * std::abs(nd),
                       .weight = w};
}

long LineOfSight::covered_pixels() const {
    return long(std::count_if(triangle_.begin(), triangle_.end(), [](int t) { return t >= 0; }));
}

}  // namespace artisan

namespace artisan {

std::vector<float> sight_confidence(const SceneSurface& surface,
                                    const Normals3& normals,
                                    int edge_ramp_edges) {
    const Eigen::Index nv = surface.vertex_count();
    if (normals.rows() != nv)
        throw InputError("sight_confidence: " + std::to_string(normals.rows()) +
                         " normals for " + std::to_string(nv) + " vertices");
    // Boundary vertices: on an edge that only one triangle has.
    std::vector<std::pair<long long, int>> edges;
    edges.reserve(std::size_t(surface.face_count()) * 3);
    for (Eigen::Index f = 0; f < surface.face_count(); ++f)
        for (int k = 0; k < 3; ++k) {
            const long long a = surface.faces(f, k), b = surface.faces(f, (k + 1) % 3);
            edges.push_back({std::min(a, b) * (long long)(nv) + std::max(a, b), 1});
        }
    std::sort(edges.begin(), edges.end());
    std::vector<int> hops(std::size_t(nv), -1);
    std::vector<int> queue;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j].first == edges[i].first) ++j;
        if (j - i == 1) {
            const int a = int(edges[i].first / nv), b = int(edges[i].first % nv);
            for (int v : {a, b})
                if (hops[std::size_t(v)] < 0) {
                    hops[std::size_t(v)] = 0;
                    queue.push_back(v);
                }
        }
        i = j;
    }
    // Breadth-first hops from the boundary, up to the ramp's length.
    const VertexAdjacency adj = vertex_adjacency(surface);
    for (std::size_t q = 0; q < queue.size(); ++q) {
        const int v = queue[q];
        if (hops[std::size_t(v)] >= edge_ramp_edges) continue;
        for (std::int32_t i = adj.offset[std::size_t(v)]; i < adj.offset[std::size_t(v) + 1]; ++i) {
            const int w = adj.index[std::size_t(i)];
            if (hops[std::size_t(w)] < 0) {
                hops[std::size_t(w)] = hops[std::size_t(v)] + 1;
                queue.push_back(w);
            }
        }
    }
    std::vector<float> weight(static_cast<std::size_t>(nv));
    for (Eigen::Index v = 0; v < nv; ++v) {
        const Eigen::Vector3d to_sensor =
            (surface.sensor_origin - surface.points.row(v).transpose()).normalized();
        const double c = std::max(0.0, normals.row(v).dot(to_sensor));
        const int h = hops[std::size_t(v)];
        const double ramp = (h < 0 || edge_ramp_edges <= 0)
                                ? 1.0
                                : std::min(1.0, double(h) / edge_ramp_edges);
        weight[std::size_t(v)] = float(c * ramp);
    }
    return weight;
}

}  // namespace artisan
