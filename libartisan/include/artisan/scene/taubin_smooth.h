#pragma once
/// \file
/// Taubin's lambda/mu smoothing (Taubin, "A signal processing approach to fair
/// surface design", SIGGRAPH 1995): a low-pass filter that removes noise
/// without the shrinkage of Laplacian smoothing.
#include "artisan/scene/scene_surface.h"

namespace artisan {

/// Parameters of taubin_smooth().
struct TaubinParams {
    int iterations = 10;  ///< lambda/mu pairs
    double lambda = 0.5;  ///< shrinking step, 0 < lambda < 1
    double mu = -0.53;    ///< inflating step, mu < -lambda (pass-band k =
                          ///< 1/lambda + 1/mu = 0.11)
};

/// Each iteration moves every vertex by lambda times its umbrella vector (mean
/// of neighbours minus itself), then by mu times the new umbrella vector.
/// Boundary vertices are smoothed like the rest. \throws InputError unless 0 <
/// lambda < 1, mu < -lambda and iterations >= 0
void taubin_smooth(SceneSurface& surface, const TaubinParams& params = {});
/// The same with the surface's adjacency already computed.
void taubin_smooth(SceneSurface& surface, const VertexAdjacency& adjacency,
                   const TaubinParams& params);

/// Plain Laplacian smoothing (lambda steps only), for comparison: shrinks the
/// surface.
void laplacian_smooth(SceneSurface& surface, int iterations, double lambda);

}  // namespace artisan
