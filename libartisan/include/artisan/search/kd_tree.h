#pragma once
/// \file
/// Exact nearest-neighbour search over 3-D points (FLANN's single kd-tree;
/// FLANN stays inside src/search/).
#include <memory>
#include <vector>

#include "artisan/core/types.h"

namespace artisan {

/// One neighbour: row of the indexed points and squared distance (m^2).
struct Neighbor {
    Eigen::Index index = -1;  ///< row in the indexed points; -1 = none
    double distance2 = 0;     ///< squared Euclidean distance, m^2
};

/// A kd-tree over a copy of `points`. Queries are exact and thread-safe.
class KdTree {
public:
    /// \param points #P by 3, metres (copied). \throws InputError if a point
    /// is not finite
    explicit KdTree(const Points3& points);
    ~KdTree();
    KdTree(KdTree&&) noexcept;
    KdTree& operator=(KdTree&&) noexcept;

    Eigen::Index size() const;
    const Points3& points() const;

    /// The nearest point; index -1 if the tree is empty or the query is not
    /// finite.
    Neighbor nearest(const Eigen::Vector3d& query) const;
    /// The nearest point if it lies within `radius_m` (inclusive), else index
    /// -1 (also for a negative or NaN radius): the same point nearest() gives
    /// whenever that one is within `radius_m`, found much faster when
    /// nothing is near (a posed model's hidden vertices in ICP), since the
    /// search stops at the radius.
    Neighbor nearest_within(const Eigen::Vector3d& query,
                            double radius_m) const;
    /// The k nearest, closest first (fewer if the tree has fewer points).
    std::vector<Neighbor> knn(const Eigen::Vector3d& query, int k) const;
    /// All points within `radius_m` (inclusive), closest first.
    std::vector<Neighbor> radius(const Eigen::Vector3d& query,
                                 double radius_m) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan
