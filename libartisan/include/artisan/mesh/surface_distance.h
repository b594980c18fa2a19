#pragma once
/// \file
/// Distances from points to a triangle surface (the nearest point of any of
/// its triangles), for measuring how far a captured or merged mesh lies from
/// a reference. Implemented with CGAL's AABB tree, in the CGAL translation
/// unit (remesh_isotropic_cgal.cpp).
#include <vector>

#include "artisan/core/types.h"

namespace artisan {

/// Distance from each row of `queries` to the surface of triangles `faces`
/// over `vertices`, m (a triangle soup: no manifoldness needed).
/// \throws InputError when the surface has no triangles or an index is out of
///         range
std::vector<double> distances_to_surface(const Points3& queries, const Points3& vertices,
                                         const Faces3& faces);

}  // namespace artisan
