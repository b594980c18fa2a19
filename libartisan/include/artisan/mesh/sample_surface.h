#pragma once
/// \file
/// Points spread uniformly over a triangle mesh's surface (by area), for
/// distance queries against the surface itself rather than its vertices.
#include "artisan/core/types.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// About area / spacing^2 points, uniform over the surface: each triangle gets
/// floor(area / spacing^2 + u) points (u uniform in [0, 1)) at uniform random
/// barycentric positions (a triangle smaller than spacing^2 gets one with
/// probability area / spacing^2). The mean distance between neighbours is
/// about `spacing_m`. Deterministic for a seed.
/// \throws InputError if spacing is not positive or a face index is out of
///         range
Points3 sample_surface(const Points3& vertices, const Faces3& faces,
                       double spacing_m, Seed seed = 1);

/// The same samples as sample_surface() for the same seed, each with the
/// normal interpolated (barycentrically, normalized) from its triangle's
/// vertex normals: a dense oriented sample of a model's surface, for spin
/// images whose histograms are not limited by the vertex count.
/// \throws InputError as sample_surface(), or when points and normals differ
///         in number
OrientedPoints sample_oriented_surface(const OrientedPoints& vertices, const Faces3& faces,
                                       double spacing_m, Seed seed = 1);

}  // namespace artisan
