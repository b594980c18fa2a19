#pragma once
/// \file
/// A model's spin stack: one image per vertex (the model's oriented points),
/// filled from a dense sample of the model's surface rather than from its
/// vertices alone. A spin image estimates how the surface's area spreads over
/// (alpha, beta); from the remeshed vertices alone (one point per mesh
/// resolution, about one per bin) the estimate is as grainy as the vertex
/// count, while a scene scanned finer than the model fills its images from
/// many more points. The dense sample makes the model's images the smooth
/// area density the scene's approach.
#include "artisan/core/types.h"
#include "artisan/mesh/oriented_points.h"
#include "artisan/spin/spin_image_params.h"

namespace artisan {

/// Parameters of compute_model_stack().
struct ModelStackParams {
    /// Surface points per bin edge: the images are filled from points spaced
    /// bin_size / density over the model's triangles (about density^2 points
    /// per vertex); 0 = from the vertices only (Johnson and Hebert).
    double surface_density = 3.0;
    Seed seed = 1;  ///< of the surface sample
};

/// Spin images of every vertex of (vertices, faces) with `spin` (resolved,
/// bin_size_m > 0), #V by w*w. \throws InputError on bad parameters, a
/// negative density, or faces out of range
SpinStack compute_model_stack(const OrientedPoints& vertices, const Faces3& faces,
                              const SpinImageParams& spin,
                              const ModelStackParams& params = {}, int threads = 0);

}  // namespace artisan
