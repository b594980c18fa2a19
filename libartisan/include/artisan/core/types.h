#pragma once
/// \file
/// Matrix aliases used at every API boundary. All lengths are metres.
#include <Eigen/Core>
#include <cstdint>

namespace artisan {

/// #P by 3 positions in metres, one row per point, row-major (contiguous rows).
using Points3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #P by 3 unit normals, one row per point, row-major.
using Normals3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #F by 3 vertex indices of triangles, counter-clockwise seen from outside.
using Faces3 = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// A spin stack: #P by (w*w) float32, row-major, one spin image per row. Row i
/// is the image of oriented point i; within a row, bin (r, c) (r = beta row, c
/// = alpha column) is at r*w + c.
using SpinStack =
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Seed of every random choice; the same seed gives the same result on any
/// thread count.
using Seed = std::uint64_t;

/// Axis-aligned bounding box in metres.
struct Box3 {
    Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< lower corner, m
    Eigen::Vector3d max = Eigen::Vector3d::Zero();  ///< upper corner, m
    /// Length of the diagonal, m.
    double diagonal() const { return (max - min).norm(); }
};

}  // namespace artisan
