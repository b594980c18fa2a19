#pragma once
/// \file
/// Least-squares rigid transform between matched point sets (Horn 1987 /
/// Umeyama 1991, without scale), and the point-to-plane refinement step used by
/// verification.
#include <optional>

#include <Eigen/Geometry>

#include "artisan/core/types.h"

namespace artisan {

/// The rotation and translation T minimising sum |T(from_i) - to_i|^2 (rows of
/// `from` and `to` correspond), or nullopt when the points are fewer than 3 or
/// (nearly) collinear: the smallest singular value of the centred `from`
/// below 1e-6 of the largest, where the rotation about their line is free.
/// \throws InputError if the row counts differ
std::optional<Eigen::Isometry3d> rigid_transform(const Points3& from,
                                                 const Points3& to);

/// One Gauss-Newton step of point-to-plane alignment: the small motion D
/// (linearised rotation, re-orthonormalised) minimising
/// sum ((D(from_i) - to_i) . normal_i)^2, or nullopt when the system is
/// degenerate (a plane or a cylinder leaves motions free).
std::optional<Eigen::Isometry3d> point_to_plane_step(const Points3& from,
                                                     const Points3& to,
                                                     const Normals3& normal);

}  // namespace artisan
