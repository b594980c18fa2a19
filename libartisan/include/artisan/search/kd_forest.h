#pragma once
/// \file
/// Nearest neighbours among many points of many dimensions (a library
/// index's projected spin images): FLANN's forest of randomized kd-trees
/// (Silpa-Anan and Hartley; Muja and Lowe), approximate, and an exact
/// single tree for radius queries. Both keep a pointer to the caller's
/// row-major float data, which must outlive them.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "artisan/core/types.h"

namespace artisan {

/// Approximate k nearest neighbours by a forest of randomized kd-trees.
class KdForest {
public:
    /// A new forest of `trees` over `rows` x `cols` values at `data`, its
    /// random split choices from `seed` (FLANN draws them from std::rand(),
    /// which this seeds; other users of std::rand() in the process see it
    /// reseeded). Not reproducible from the seed alone: Debian's FLANN
    /// shuffles the points before each tree with std::random_device; store
    /// the forest (serialize()) to search the same trees again.
    KdForest(const float* data, Eigen::Index rows, Eigen::Index cols, int trees, Seed seed);
    /// The forest serialize() wrote for the same data. \throws FormatError
    /// when `blob` is not a forest over rows x cols values
    KdForest(const float* data, Eigen::Index rows, Eigen::Index cols,
             const std::vector<std::uint8_t>& blob);
    ~KdForest();
    KdForest(KdForest&&) noexcept;
    KdForest& operator=(KdForest&&) noexcept;

    /// The forest as bytes (FLANN's own format, in the host's byte order).
    std::vector<std::uint8_t> serialize() const;

    /// The k nearest rows to `query` (cols values), nearest first, and their
    /// squared distances; `checks` leaves are visited (more = nearer exact).
    /// Thread-safe for concurrent calls.
    void nearest(const float* query, int k, int checks, std::vector<std::size_t>& rows,
                 std::vector<float>& squared_distances) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Exact radius queries over rows x cols floats (one kd-tree).
class FloatKdTree {
public:
    FloatKdTree(const float* data, Eigen::Index rows, Eigen::Index cols);
    ~FloatKdTree();
    FloatKdTree(FloatKdTree&&) noexcept;
    FloatKdTree& operator=(FloatKdTree&&) noexcept;
    /// Every row within `radius` of `query`, in increasing row order.
    std::vector<std::size_t> within(const float* query, double radius) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan
