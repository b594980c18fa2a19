#pragma once
/// \file
/// Points spread uniformly over a triangle mesh's surface (by area), for
/// distance queries against the surface itself rather than its vertices.
#include "artisan/core/types.h"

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

}  // namespace artisan
