#pragma once
/// \file
/// Oriented points at a coarser scale: each normal refitted as the
/// least-squares plane (mesh/plane_fit.h) of the points within a radius.
/// A spin image compares
/// oriented points of two surfaces; a scan much finer than the model it is
/// compared with has normals (fitted to its smaller one-ring) that follow
/// finer detail and more noise than the model's, and this puts the two at
/// the same scale.
#include <Eigen/Core>

#include "artisan/mesh/oriented_points.h"

namespace artisan {

struct RefitNormalsParams {
    double radius_m = 0.01;       ///< the plane of each point fits the points within this, m
    int threads = 0;              ///< 0 = all cores; the result does not depend on it
};

/// `points` with each normal refitted (turned to the side of its given
/// normal); a point with fewer than 2 neighbours within the radius, or
/// collinear ones, keeps its normal. The points do not move.
/// \throws InputError if the radius is not positive or the normals and
///         points differ in number
OrientedPoints refit_normals(const OrientedPoints& points,
                             const RefitNormalsParams& params);

}  // namespace artisan
