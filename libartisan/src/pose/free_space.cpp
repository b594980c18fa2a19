#include "artisan/pose/free_space.h"

#include <cmath>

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
                                 const Eigen::Isometry3d& T,
                                 double margin_m) const {
    FreeSpaceCount c;
    const Eigen::Matrix3d R = T.linear();
    for (Eigen::Index v = 0; v < model.size(); ++v) {
        const Eigen::Vector3d q = T * model.points.row(v).transpose();
        const double r = q.norm();
        if (!(r > 0)) continue;
        const Eigen::Vector3d n = R * model.normals.row(v).transpose();
        // Facing the sensor clearly (grazing vertices are unreliable).
        if (n.dot(q) > -0.25 * r) continue;
        const Neighbor nb = impl_->directions->nearest(q / r);
        if (nb.index < 0) continue;
        const double tol = 1.5 * impl_->resolution / r;  // radians ~ chord
        if (nb.distance2 > tol * tol) continue;
        const double rs = impl_->range[std::size_t(nb.index)];
        if (rs > r + margin_m)
            ++c.behind;
        else if (rs < r - margin_m)
            ++c.in_front;
        else
            ++c.agree;
    }
    return c;
}

}  // namespace artisan
