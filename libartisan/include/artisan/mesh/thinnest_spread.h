#pragma once
/// \file
/// How far a set of points is from flat: the principal axes of the points
/// and their RMS spread along each, the thinnest first (a flange's face
/// alone: 0 along its axis; its face, rim and hub: a few millimetres).
#include <vector>

#include <Eigen/Core>

#include "artisan/core/types.h"

namespace artisan {

/// Principal axes of some rows of a point set.
struct PrincipalFrame {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    /// Unit axes as columns, thinnest spread first (column 0 is the normal
    /// of the least-squares plane; its sign is arbitrary).
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
    /// RMS spread along each axis, same order, in the units of the points.
    Eigen::Vector3d spread = Eigen::Vector3d::Zero();
};

/// The principal frame of the rows `rows` of `X`; fewer than 3 rows give
/// zero spreads and the identity axes about their mean (the origin for
/// none).
PrincipalFrame principal_frame(const Points3& X, const std::vector<int>& rows);

/// RMS spread of the rows `rows` of `X` along their thinnest direction
/// (principal_frame().spread(0)), in the units of X (0 = coplanar; fewer
/// than 3 rows count as coplanar).
double thinnest_spread(const Points3& X, const std::vector<int>& rows);

}  // namespace artisan
