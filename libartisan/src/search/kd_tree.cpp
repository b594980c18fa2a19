// FLANN stays in this translation unit (STYLE.md, vendor headers).
#include "artisan/search/kd_tree.h"

#include <flann/flann.hpp>

#include <cmath>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

struct KdTree::Impl {
    Points3 points;
    std::unique_ptr<flann::Index<flann::L2_Simple<double>>> index;
};

KdTree::KdTree(const Points3& points) : impl_(std::make_unique<Impl>()) {
    for (Eigen::Index i = 0; i < points.rows(); ++i)
        if (!points.row(i).allFinite())
            throw InputError("KdTree: point " + std::to_string(i) +
                             " is not finite");
    impl_->points = points;
    if (points.rows() == 0) return;
    flann::Matrix<double> data(impl_->points.data(),
                               std::size_t(impl_->points.rows()), 3);
    // One exact tree; leaves of 10 points (FLANN's default for 3-D data).
    impl_->index = std::make_unique<flann::Index<flann::L2_Simple<double>>>(
        data, flann::KDTreeSingleIndexParams(10));
    impl_->index->buildIndex();
}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

Eigen::Index KdTree::size() const { return impl_->points.rows(); }
const Points3& KdTree::points() const { return impl_->points; }

namespace {
flann::SearchParams exact_params() {
    flann::SearchParams p(flann::FLANN_CHECKS_UNLIMITED, 0.0f, true);
    p.cores = 1;  // callers parallelise over queries
    return p;
}
}  // namespace

Neighbor KdTree::nearest(const Eigen::Vector3d& query) const {
    if (!impl_->index) return {};
    double q[3] = {query.x(), query.y(), query.z()};
    std::size_t idx = 0;
    double d2 = 0;
    flann::Matrix<double> qm(q, 1, 3), dm(&d2, 1, 1);
    flann::Matrix<std::size_t> im(&idx, 1, 1);
    impl_->index->knnSearch(qm, im, dm, 1, exact_params());
    return {Eigen::Index(idx), d2};
}

std::vector<Neighbor> KdTree::knn(const Eigen::Vector3d& query, int k) const {
    std::vector<Neighbor> out;
    if (!impl_->index || k <= 0) return out;
    k = int(std::min<Eigen::Index>(k, size()));
    double q[3] = {query.x(), query.y(), query.z()};
    std::vector<std::size_t> idx(static_cast<std::size_t>(k));
    std::vector<double> d2(static_cast<std::size_t>(k));
    flann::Matrix<double> qm(q, 1, 3), dm(d2.data(), 1, std::size_t(k));
    flann::Matrix<std::size_t> im(idx.data(), 1, std::size_t(k));
    impl_->index->knnSearch(qm, im, dm, std::size_t(k), exact_params());
    out.reserve(std::size_t(k));
    for (int i = 0; i < k; ++i)
        out.push_back({Eigen::Index(idx[std::size_t(i)]), d2[std::size_t(i)]});
    return out;
}

std::vector<Neighbor> KdTree::radius(const Eigen::Vector3d& query,
                                     double radius_m) const {
    std::vector<Neighbor> out;
    if (!impl_->index || !(radius_m >= 0)) return out;
    double q[3] = {query.x(), query.y(), query.z()};
    flann::Matrix<double> qm(q, 1, 3);
    std::vector<std::vector<std::size_t>> idx;
    std::vector<std::vector<double>> d2;
    // FLANN's L2 radius is squared, a float, and exclusive: search a hair
    // wider, then keep d2 <= r^2 exactly.
    const double r2 = radius_m * radius_m;
    impl_->index->radiusSearch(
        qm, idx, d2, std::nextafter(float(r2), INFINITY) * (1.0f + 1e-6f),
        exact_params());
    out.reserve(idx[0].size());
    for (std::size_t i = 0; i < idx[0].size(); ++i)
        if (d2[0][i] <= r2) out.push_back({Eigen::Index(idx[0][i]), d2[0][i]});
    return out;
}

}  // namespace artisan
