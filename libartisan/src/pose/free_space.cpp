#include "artisan/pose/free_space.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/search/kd_tree.h"

namespace artisan {
namespace {

/// First hits of rays from the sensor (the origin) on a posed triangle mesh.
/// The triangles are binned in a grid over their central projection about
/// the direction to the mesh's centre (all rays come from one point), so a
/// ray is tested against the few triangles of its cell.
class PosedMeshRays {
public:
    PosedMeshRays(const Points3& model, const Faces3& faces,
                  const Eigen::Isometry3d& T, double cell_rad)
        : faces_(faces) {
        q_.resize(model.rows(), 3);
        for (Eigen::Index v = 0; v < model.rows(); ++v)
            q_.row(v) = (T * model.row(v).transpose()).transpose();
        const Eigen::Vector3d c = q_.colwise().mean().transpose();
        if (!(c.norm() > 0)) {
            brute_ = true;
            return;
        }
        a_ = c.normalized();
        e1_ = a_.unitOrthogonal();
        e2_ = a_.cross(e1_);
        uv_.resize(q_.rows(), 2);
        for (Eigen::Index v = 0; v < q_.rows(); ++v) {
            const Eigen::Vector3d p = q_.row(v).transpose();
            const double z = p.dot(a_);
            // A mesh reaching round to the sensor's side (or within 6
            // degrees of it) cannot be binned by this projection: every ray
            // is then tested against every triangle.
            if (!(z > 0.1 * p.norm())) {
                brute_ = true;
                return;
            }
            uv_.row(v) << p.dot(e1_) / z, p.dot(e2_) / z;
        }
        lo_ = uv_.colwise().minCoeff().transpose();
        const Eigen::Vector2d hi = uv_.colwise().maxCoeff().transpose();
        cell_ = std::max(cell_rad, 1e-6);
        nu_ = int(std::min(511.0, (hi.x() - lo_.x()) / cell_)) + 1;
        nv_ = int(std::min(511.0, (hi.y() - lo_.y()) / cell_)) + 1;
        cell_ = std::max(cell_, std::max((hi.x() - lo_.x()) / nu_,
                                         (hi.y() - lo_.y()) / nv_) *
                                    (1 + 1e-9));
        start_.assign(std::size_t(nu_ * nv_) + 1, 0);
        // Two passes over the triangles' cell ranges: count, then fill.
        for (int pass = 0; pass < 2; ++pass) {
            std::vector<int> fill;
            if (pass == 1) {
                for (std::size_t k = 1; k < start_.size(); ++k)
                    start_[k] += start_[k - 1];
                tri_.resize(std::size_t(start_.back()));
                fill.assign(start_.begin(), start_.end() - 1);
            }
            for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
                Eigen::Vector2d mn = uv_.row(faces_(f, 0)).transpose(), mx = mn;
                for (int k = 1; k < 3; ++k) {
                    mn = mn.cwiseMin(uv_.row(faces_(f, k)).transpose());
                    mx = mx.cwiseMax(uv_.row(faces_(f, k)).transpose());
                }
                // Padded, so that a ray through a vertex on a cell's border
                // finds the triangle from either side.
                const Eigen::Vector2d pad = Eigen::Vector2d::Constant(
                    1e-9 * (1 + mx.cwiseAbs().maxCoeff()));
                const auto [u0, v0] = cell(mn - pad);
                const auto [u1, v1] = cell(mx + pad);
                for (int u = u0; u <= u1; ++u)
                    for (int v = v0; v <= v1; ++v) {
                        const std::size_t k = std::size_t(v * nu_ + u);
                        if (pass == 0)
                            ++start_[k + 1];
                        else
                            tri_[std::size_t(fill[k]++)] = int(f);
                    }
            }
        }
    }

    /// Distance along the unit ray `d` to the first triangle it meets, or
    /// a negative value when it meets none.
    double first_hit(const Eigen::Vector3d& d) const {
        double best = -1;
        auto test = [&](int f) {
            const double t = intersect(f, d);
            if (t > 0 && (best < 0 || t < best)) best = t;
        };
        if (brute_) {
            for (Eigen::Index f = 0; f < faces_.rows(); ++f) test(int(f));
            return best;
        }
        if (start_.empty()) return best;
        const double z = d.dot(a_);
        if (!(z > 1e-6)) return best;
        const Eigen::Vector2d uv(d.dot(e1_) / z, d.dot(e2_) / z);
        const double fu = (uv.x() - lo_.x()) / cell_,
                     fv = (uv.y() - lo_.y()) / cell_;
        if (fu < 0 || fv < 0 || fu >= nu_ || fv >= nv_) return best;
        const std::size_t k = std::size_t(int(fv) * nu_ + int(fu));
        for (int i = start_[k]; i < start_[k + 1]; ++i)
            test(tri_[std::size_t(i)]);
        return best;
    }

private:
    std::pair<int, int> cell(const Eigen::Vector2d& uv) const {
        return {std::clamp(int((uv.x() - lo_.x()) / cell_), 0, nu_ - 1),
                std::clamp(int((uv.y() - lo_.y()) / cell_), 0, nv_ - 1)};
    }
    // Moller-Trumbore, ray from the origin; t, or -1 when it misses.
    double intersect(int f, const Eigen::Vector3d& d) const {
        const Eigen::Vector3d p0 = q_.row(faces_(f, 0)).transpose();
        const Eigen::Vector3d e1 = q_.row(faces_(f, 1)).transpose() - p0;
        const Eigen::Vector3d e2 = q_.row(faces_(f, 2)).transpose() - p0;
        const Eigen::Vector3d h = d.cross(e2);
        const double det = e1.dot(h);
        if (std::abs(det) < 1e-15) return -1;
        const Eigen::Vector3d s = -p0;
        const double u = s.dot(h) / det;
        if (u < 0 || u > 1) return -1;
        const Eigen::Vector3d qv = s.cross(e1);
        const double v = d.dot(qv) / det;
        if (v < 0 || u + v > 1) return -1;
        return e2.dot(qv) / det;
    }

    const Faces3& faces_;
    Points3 q_;  // posed vertices
    Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> uv_;
    Eigen::Vector3d a_ = Eigen::Vector3d::UnitZ(), e1_, e2_;
    Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
    double cell_ = 1;
    int nu_ = 0, nv_ = 0;
    bool brute_ = false;
    std::vector<int> start_, tri_;
};

}  // namespace

struct SensorView::Impl {
    std::vector<double> range;
    std::unique_ptr<KdTree> directions;  ///< unit vectors of the points
    double resolution = 0;
};

SensorView::SensorView(const Points3& scene_points, double resolution_m)
    : impl_(std::make_unique<Impl>()) {
    Points3 dir(scene_points.rows(), 3);
    impl_->range.resize(std::size_t(scene_points.rows()));
    for (Eigen::Index i = 0; i < scene_points.rows(); ++i) {
        const double r = scene_points.row(i).norm();
        impl_->range[std::size_t(i)] = r;
        dir.row(i) = r > 0 ? Eigen::RowVector3d(scene_points.row(i) / r)
                           : Eigen::RowVector3d(0, 0, 0);
    }
    impl_->directions = std::make_unique<KdTree>(dir);
    impl_->resolution = resolution_m;
}

SensorView::~SensorView() = default;
SensorView::SensorView(SensorView&&) noexcept = default;
SensorView& SensorView::operator=(SensorView&&) noexcept = default;

FreeSpaceCount SensorView::check(const OrientedPoints& model,
                                 const Eigen::Isometry3d& T, double margin_m,
                                 bool along_tangent_plane, int rays,
                                 const Faces3* faces) const {
    FreeSpaceCount c;
    std::optional<PosedMeshRays> cast;
    if (faces) {
        for (Eigen::Index f = 0; f < faces->rows(); ++f)
            for (int k = 0; k < 3; ++k)
                if ((*faces)(f, k) < 0 || (*faces)(f, k) >= model.size())
                    throw InputError(
                        "free-space check: face " + std::to_string(f) +
                        " names vertex " + std::to_string((*faces)(f, k)) +
                        " of a model of " + std::to_string(model.size()));
        // Cells of about one scene resolution at the model's range.
        const double range =
            (T * model.points.colwise().mean().transpose()).norm();
        cast.emplace(model.points, *faces, T,
                     impl_->resolution / std::max(range, 1e-3));
    }
    const Eigen::Matrix3d R = T.linear();
    const Points3& dirs = impl_->directions->points();
    std::vector<Neighbor> near;
    near.reserve(std::size_t(std::max(1, rays)));
    for (Eigen::Index v = 0; v < model.size(); ++v) {
        const Eigen::Vector3d q = T * model.points.row(v).transpose();
        const double r = q.norm();
        if (!(r > 0)) continue;
        const Eigen::Vector3d n = R * model.normals.row(v).transpose();
        // Facing the sensor clearly (grazing vertices are unreliable).
        if (n.dot(q) > -0.25 * r) continue;
        const double tol = 1.5 * impl_->resolution / r;  // radians ~ chord
        near.clear();
        if (rays <= 1) {
            const Neighbor nb = impl_->directions->nearest_within(q / r, tol);
            if (nb.index >= 0) near.push_back(nb);
        } else {
            near = impl_->directions->knn(q / r, rays);
        }
        bool any = false, agree = false, in_front = false, missed = false;
        for (const Neighbor& nb : near) {
            if (nb.distance2 > tol * tol) break;  // closest first
            const double rs = impl_->range[std::size_t(nb.index)];
            const Eigen::Vector3d ray = dirs.row(nb.index).transpose();
            // The model's range along the scene point's ray: where the ray
            // first meets the posed triangles; or the vertex's own range, or
            // where the ray meets the vertex's tangent plane (the vertex
            // faces the sensor at under 75.5 degrees, and the ray is within
            // 1.5 resolutions of the vertex's, so n . ray stays clear of 0).
            double expected = r;
            if (cast) {
                expected = cast->first_hit(ray);
                if (expected < 0) {
                    missed = true;
                    continue;
                }
            } else if (along_tangent_plane) {
                const double nr = n.dot(ray);
                if (nr < -0.2) expected = n.dot(q) / nr;
            }
            any = true;
            if (rs < expected - margin_m)
                in_front = true;
            else if (rs <= expected + margin_m)
                agree = true;
        }
        if (!any) {
            c.missed += missed;
            continue;
        }
        if (agree)
            ++c.agree;
        else if (in_front)
            ++c.in_front;
        else
            ++c.behind;
    }
    return c;
}

}  // namespace artisan
