#pragma once
/// \file
/// Oriented points: positions with unit normals. Spin images, matching and
/// registration take these rather than a Mesh.
#include "artisan/core/types.h"

namespace artisan {

/// #P positions (m) and #P unit normals, row i of each belonging to point i.
struct OrientedPoints {
    Points3 points;    ///< #P by 3, metres
    Normals3 normals;  ///< #P by 3, unit length
    /// Number of points.
    Eigen::Index size() const { return points.rows(); }
};

}  // namespace artisan
