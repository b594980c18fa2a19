#include "artisan/scene/taubin_smooth.h"

#include <fmt/format.h>

#include "artisan/core/error.h"

namespace artisan {
namespace {

/// One step x += factor * (mean of neighbours - x), all vertices at once.
void umbrella_step(SceneSurface& s, const VertexAdjacency& a, double factor,
                   Points3& scratch) {
    scratch = s.points;
    for (Eigen::Index v = 0; v < s.vertex_count(); ++v) {
        const auto b = a.offset[std::size_t(v)],
                   e = a.offset[std::size_t(v) + 1];
        if (b == e) continue;
        Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
        for (auto i = b; i < e; ++i)
            mean += scratch.row(a.index[std::size_t(i)]);
        mean /= double(e - b);
        s.points.row(v) += factor * (mean - scratch.row(v));
    }
}

}  // namespace

void taubin_smooth(SceneSurface& s, const TaubinParams& p) {
    taubin_smooth(s, vertex_adjacency(s), p);
}

void taubin_smooth(SceneSurface& s, const VertexAdjacency& a,
                   const TaubinParams& p) {
    if (!(p.lambda > 0 && p.lambda < 1))
        throw InputError(fmt::format(
            "TaubinParams.lambda must be in (0, 1), got {}", p.lambda));
    if (!(p.mu < -p.lambda))
        throw InputError(fmt::format(
            "TaubinParams.mu must be < -lambda ({}), got {}", -p.lambda, p.mu));
    if (p.iterations < 0)
        throw InputError(fmt::format(
            "TaubinParams.iterations must be >= 0, got {}", p.iterations));
    Points3 scratch;
    for (int it = 0; it < p.iterations; ++it) {
        umbrella_step(s, a, p.lambda, scratch);
        umbrella_step(s, a, p.mu, scratch);
    }
}

void laplacian_smooth(SceneSurface& s, int iterations, double lambda) {
    const VertexAdjacency a = vertex_adjacency(s);
    Points3 scratch;
    for (int it = 0; it < iterations; ++it)
        umbrella_step(s, a, lambda, scratch);
}

}  // namespace artisan
