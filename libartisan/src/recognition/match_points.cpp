// Matching: the scene points' spin images (with each model's own
// parameters; models that share them share the scene stack), their
// similarity to every model image, and per scene point the outliers of its
// similarities over all models as correspondences (Johnson and Hebert).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>

#include "artisan/match/spin_similarity.h"
#include "artisan/spin/compute_spin_images.h"
#include "stages.h"

namespace artisan::detail {
namespace {

OrientedPoints rows_of(const OrientedPoints& scene, const std::vector<int>& rows) {
    OrientedPoints out;
    out.points.resize(Eigen::Index(rows.size()), 3);
    out.normals.resize(Eigen::Index(rows.size()), 3);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        out.points.row(Eigen::Index(i)) = scene.points.row(rows[i]);
        out.normals.row(Eigen::Index(i)) = scene.normals.row(rows[i]);
    }
    return out;
}

/// Whether an image has more than `max_mass` of its mass in the rows r with
/// |r + 0.5 - w/2| <= 1 (w = 15: rows 6-8, beta from +1.5 to -0.5 bins; one
/// bin more on the normal's side, where smoothed noisy floors put theirs): a
/// point on a plane, whose image fits every flat patch of every model.
bool planar(const SpinStack& S, int i, int w, double max_mass) {
    double all = 0, mid = 0;
    for (int r = 0; r < w; ++r)
        for (int c = 0; c < w; ++c) {
            const double v = S(i, r * w + c);
            all += v;
            if (std::abs(r + 0.5 - 0.5 * w) <= 1.0) mid += v;
        }
    return all > 0 && mid > max_mass * all;
}

/// match_points() through the library index: one scene stack, with the
/// index's parameters.
void match_through_index(const std::vector<int>& fresh, const OrientedPoints& bases,
                         const SceneContext& ctx, const Library& lib,
                         const RecognizeParams& P, MatchState& state,
                         RecognitionTiming& timing) {
    auto t0 = Clock::now();
    const SpinImageParams& spin = lib.source->params();
    const SpinStack S = SpinImageGenerator(ctx.scene, spin).compute_stack(bases, P.threads);
    timing.spin += seconds_since(t0);
    t0 = Clock::now();
    std::vector<int> active;
    for (int i = 0; i < int(fresh.size()); ++i)
        if (!planar(S, i, spin.image_width_bins, P.selection.max_planar_mass))
            active.push_back(i);
    SpinStack A(Eigen::Index(active.size()), S.cols());
    for (std::size_t a = 0; a < active.size(); ++a) A.row(Eigen::Index(a)) = S.row(active[a]);
    const auto found = lib.source->match(A, P.threads);
    const auto K = int(lib.models.size());
    for (std::size_t a = 0; a < active.size(); ++a) {
        const int s = fresh[std::size_t(active[a])];
        for (PointCorrespondence c : found[a]) {
            if (c.model < 0 || c.model >= K) continue;
            c.scene = s;
            state.of[std::size_t(s)].push_back(c);
        }
    }
    for (int i : fresh) state.compared[std::size_t(i)] = 1;
    timing.match += seconds_since(t0);
}

}  // namespace

void match_points(const std::vector<int>& fresh, const SceneContext& ctx,
                  const Library& lib, const RecognizeParams& P,
                  tbb::task_arena& arena, MatchState& state,
                  RecognitionTiming& timing) {
    auto t0 = Clock::now();
    const auto& models = lib.models;
    const int count = int(fresh.size());
    const OrientedPoints bases = rows_of(ctx.scene, fresh);
    if (lib.source) {
        match_through_index(fresh, bases, ctx, lib, P, state, timing);
        return;
    }
    std::map<std::string, SpinStack> scene_stacks;
    for (std::size_t k = 0; k < models.size(); ++k) {
        if (scene_stacks.count(lib.data[k].key)) continue;
        const SpinImageGenerator gen(ctx.scene, models[k].params);
        scene_stacks[lib.data[k].key] = gen.compute_stack(bases, P.threads);
    }
    timing.spin += seconds_since(t0);

    t0 = Clock::now();
    // Only the informative (not planar) images are compared.
    std::vector<char> flat(std::size_t(count), 0);
    for (std::size_t k = 0; k < models.size(); ++k) {
        const SpinStack& S = scene_stacks[lib.data[k].key];
        for (int i = 0; i < count; ++i)
            if (planar(S, i, models[k].params.image_width_bins,
                       P.selection.max_planar_mass))
                flat[std::size_t(i)] = 1;
    }
    std::vector<int> active;
    for (int i = 0; i < count; ++i)
        if (!flat[std::size_t(i)]) active.push_back(i);
    std::vector<SimilarityMatrix> sim(models.size());
    std::vector<int> offset(models.size() + 1, 0);
    std::map<std::string, SpinStack> active_stacks;
    for (std::size_t k = 0; k < models.size(); ++k) {
        auto it = active_stacks.find(lib.data[k].key);
        if (it == active_stacks.end()) {
            const SpinStack& S = scene_stacks[lib.data[k].key];
            SpinStack A(Eigen::Index(active.size()), S.cols());
            for (std::size_t a = 0; a < active.size(); ++a)
                A.row(Eigen::Index(a)) = S.row(active[a]);
            it = active_stacks.emplace(lib.data[k].key, std::move(A)).first;
        }
        sim[k] = similarity_matrix(it->second, models[k].stack,
                                   P.matching.similarity, P.threads);
        offset[k + 1] = offset[k] + int(models[k].stack.rows());
    }
    arena.execute([&] {
        tbb::parallel_for(0, int(active.size()), [&](int a) {
            const int i = active[std::size_t(a)];
            const int s = fresh[std::size_t(i)];
            std::vector<float> values(std::size_t(offset.back()));
            for (std::size_t k = 0; k < models.size(); ++k)
                std::copy(sim[k].row(a).data(),
                          sim[k].row(a).data() + sim[k].cols(),
                          values.begin() + offset[k]);
            for (int j : similarity_outliers(values, P.matching.correspondence)) {
                const int k = int(std::upper_bound(offset.begin(), offset.end(), j) -
                                  offset.begin()) - 1;
                state.of[std::size_t(s)].push_back(
                    {s, k, j - offset[std::size_t(k)], values[std::size_t(j)]});
            }
        });
    });
    for (int i : fresh) state.compared[std::size_t(i)] = 1;
    timing.match += seconds_since(t0);
}

}  // namespace artisan::detail
