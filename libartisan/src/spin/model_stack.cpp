#include "artisan/spin/model_stack.h"

#include <cmath>
#include <fmt/format.h>

#include "artisan/core/error.h"
#include "artisan/mesh/sample_surface.h"
#include "artisan/spin/compute_spin_images.h"

namespace artisan {

SpinStack compute_model_stack(const OrientedPoints& vertices, const Faces3& faces,
                              const SpinImageParams& spin,
                              const ModelStackParams& params, int threads) {
    validate(spin);
    if (!(params.surface_density >= 0) || !std::isfinite(params.surface_density))
        throw InputError(fmt::format("ModelStackParams.surface_density must be >= 0, got {}",
                                     params.surface_density));
    if (params.surface_density == 0 || faces.rows() == 0)
        return compute_spin_images(vertices, vertices, spin, threads);
    const OrientedPoints surface = sample_oriented_surface(
        vertices, faces, spin.bin_size_m / params.surface_density, params.seed);
    return compute_spin_images(vertices, surface, spin, threads);
}

}  // namespace artisan
