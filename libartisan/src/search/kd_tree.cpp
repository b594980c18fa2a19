// FLANN stays in this translation unit (STYLE.md, vendor headers).
#include "artisan/search/kd_tree.h"

#include <flann/flann.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

using FlannTree = flann::KDTreeSingleIndex<flann::L2_Simple<double>>;

struct KdTree::Impl {
    Points3 points;
    // The tree itself rather than flann::Index: single queries go straight
    // to findNeighbors with the result sets below, without Index's virtual
    // dispatch, its Matrix wrapping or knnSearch's per-query result copy.
    std::unique_ptr<FlannTree> index;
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
    impl_->index =
        std::make_unique<FlannTree>(data, flann::KDTreeSingleIndexParams(10));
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

/// The one nearest point closer than `bound2` (squared). FLANN's tree
/// prunes every cell farther than worstDist(), so a bound well under the
/// distance to the nearest point ends the search near the query's leaf.
/// Ties keep the first point found, as FLANN's own 1-NN result set does.
class NearestResult final : public flann::ResultSet<double> {
public:
    explicit NearestResult(double bound2) : worst_(bound2) {}
    bool full() const override { return true; }
    void addPoint(double d2, std::size_t index) override {
        if (d2 < worst_) {
            worst_ = d2;
            index_ = index;
            found_ = true;
        }
    }
    double worstDist() const override { return worst_; }
    Neighbor get() const {
        return found_ ? Neighbor{Eigen::Index(index_), worst_} : Neighbor{};
    }

private:
    double worst_;
    std::size_t index_ = 0;
    bool found_ = false;
};

Neighbor search_nearest(const FlannTree& tree, const Eigen::Vector3d& query,
                        double bound2) {
    const double q[3] = {query.x(), query.y(), query.z()};
    NearestResult result(bound2);
    tree.findNeighbors(result, q, exact_params());
    return result.get();
}
}  // namespace

Neighbor KdTree::nearest(const Eigen::Vector3d& query) const {
    if (!impl_->index) return {};
    return search_nearest(*impl_->index, query,
                          std::numeric_limits<double>::infinity());
}

Neighbor KdTree::nearest_within(const Eigen::Vector3d& query,
                                double radius_m) const {
    if (!impl_->index || !(radius_m >= 0)) return {};
    // The tree prunes a cell by a running bound summed in another order than
    // the point distances, which can round a few ulps above a point's own
    // distance: search a hair wider, then keep d2 <= r^2 exactly (inclusive,
    // as radius() is; the result set keeps points strictly under its bound).
    const double r2 = radius_m * radius_m;
    const Neighbor n =
        search_nearest(*impl_->index, query,
                       std::nextafter(r2 * (1 + 1e-9),
                                      std::numeric_limits<double>::infinity()));
    return n.index >= 0 && n.distance2 <= r2 ? n : Neighbor{};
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
