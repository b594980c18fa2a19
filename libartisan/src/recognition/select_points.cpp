// Point selection: the scene points each pass gives spin images (or, in the
// regroup, whose correspondences it groups again).
#include <algorithm>
#include <numeric>

#include "stages.h"

namespace artisan::detail {
namespace {

/// The first `count` of `v` after a partial Fisher-Yates shuffle.
void shuffle_head(std::vector<int>& v, int count, std::mt19937_64& rng) {
    for (int i = 0; i < count; ++i) {
        std::uniform_int_distribution<int> u(i, int(v.size()) - 1);
        std::swap(v[std::size_t(i)], v[std::size_t(u(rng))]);
    }
}

/// Per scene point: whether an accepted pose explains it (it lies within
/// the explained distance of the posed model's vertices).
std::vector<char> explained_points(const std::vector<Accepted>& accepted,
                                   const SceneContext& ctx, const Library& lib,
                                   const DuplicateParams& P) {
    std::vector<char> explained(std::size_t(ctx.scene.size()), 0);
    for (const auto& a : accepted) {
        const auto& M = lib.models[std::size_t(a.det.model)];
        const auto& D = lib.data[std::size_t(a.det.model)];
        const double tol = explained_tolerance(ctx, M, P);
        const KdTree surface(posed_points(M.points.points, a.det.model_to_scene));
        for (const Neighbor& n :
             ctx.tree.radius(a.det.model_to_scene * D.centroid, D.radius + tol))
            if (!explained[std::size_t(n.index)] &&
                explains(surface, ctx.scene.points.row(n.index).transpose(), tol))
                explained[std::size_t(n.index)] = 1;
    }
    return explained;
}

}  // namespace

double explained_tolerance(const SceneContext& ctx, const RecognitionModel& m,
                           const DuplicateParams& P) {
    return P.explained_distance_resolutions * ctx.res(m);
}

double first_pass_share(const SelectionParams& P, double scene_resolution_m,
                        const Library& lib) {
    if (!P.at_model_resolution || lib.models.empty()) return P.scene_fraction;
    const double model_res = median_model_resolution(lib);
    const double ratio = std::min(1.0, scene_resolution_m / model_res);
    return P.scene_fraction * ratio * ratio;
}

std::vector<int> select_first_pass(int scene_points, double share,
                                   std::mt19937_64& rng) {
    const int N = scene_points;
    std::vector<int> pick(static_cast<std::size_t>(N));
    std::iota(pick.begin(), pick.end(), 0);
    const int count = std::clamp(int(std::lround(share * N)), 1, N);
    shuffle_head(pick, count, rng);
    pick.resize(std::size_t(count));
    std::sort(pick.begin(), pick.end());
    return pick;
}

std::vector<int> select_second_pass(const std::vector<int>& first,
                                    const std::vector<Accepted>& accepted,
                                    const MatchState& state,
                                    const SceneContext& ctx, const Library& lib,
                                    const RecognizeParams& P,
                                    std::mt19937_64& rng, int& fresh_drawn) {
    const std::vector<char> explained =
        explained_points(accepted, ctx, lib, P.duplicates);
    std::vector<int> second, pool;
    for (int i : first)
        if (!explained[std::size_t(i)]) second.push_back(i);
    for (int i = 0; i < int(ctx.scene.size()); ++i)
        if (!explained[std::size_t(i)] && !state.compared[std::size_t(i)])
            pool.push_back(i);
    fresh_drawn = std::min(
        int(pool.size()),
        int(std::lround(P.second_pass.fraction * double(pool.size()))));
    shuffle_head(pool, fresh_drawn, rng);
    second.insert(second.end(), pool.begin(), pool.begin() + fresh_drawn);
    std::sort(second.begin(), second.end());
    return second;
}

}  // namespace artisan::detail
