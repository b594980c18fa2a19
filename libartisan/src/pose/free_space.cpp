#include "artisan/pose/free_space.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "artisan/search/kd_tree.h"

namespace artisan {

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
                                 bool along_tangent_plane, int rays) const {
    FreeSpaceCount c;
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
            const Neighbor nb = impl_->directions->nearest(q / r);
            if (nb.index >= 0) near.push_back(nb);
        } else {
            near = impl_->directions->knn(q / r, rays);
        }
        bool any = false, agree = false, in_front = false;
        for (const Neighbor& nb : near) {
            if (nb.distance2 > tol * tol) break;  // closest first
            any = true;
            const double rs = impl_->range[std::size_t(nb.index)];
            // The model's range along the scene point's ray: the vertex's,
            // or where that ray meets the vertex's tangent plane (the vertex
            // faces the sensor at under 75.5 degrees, and the ray is within
            // 1.5 resolutions of the vertex's, so n . ray stays clear of 0).
            double expected = r;
            if (along_tangent_plane) {
                const double nr = n.dot(dirs.row(nb.index).transpose());
                if (nr < -0.2) expected = n.dot(q) / nr;
            }
            if (rs < expected - margin_m)
                in_front = true;
            else if (rs <= expected + margin_m)
                agree = true;
        }
        if (!any) continue;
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
