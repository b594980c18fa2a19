// Stage 0 (when the Recognizer is made): what each model needs at every
// scan, its adjacency, size, vertex tree, and, for the turn tests, dense
// samples of its detailed surface, its near-symmetries and its axis and hull
// of revolution.
#include <tbb/parallel_for.h>

#include <algorithm>

#include <fmt/format.h>

#include "artisan/core/error.h"
#include "artisan/mesh/sample_surface.h"
#include "stages.h"

namespace artisan::detail {
namespace {

void check_model(const RecognitionModel& m, bool stacks) {
    const std::string who = "model '" + m.name + "'";
    if (m.points.size() < 3) throw InputError(who + " has fewer than 3 points");
    if (m.points.normals.rows() != m.points.size())
        throw InputError(who + ": points and normals differ in number");
    if (!m.points.points.allFinite() || !m.points.normals.allFinite())
        throw InputError(who + ": a point or normal is not finite");
    validate(m.params);
    const int w = m.params.image_width_bins;
    if (stacks && (m.stack.rows() != m.points.size() || m.stack.cols() != w * w))
        throw InputError(who + ": its spin stack is " +
                         std::to_string(m.stack.rows()) + " x " +
                         std::to_string(m.stack.cols()) + ", expected " +
                         std::to_string(m.points.size()) + " x " +
                         std::to_string(w * w));
    if (!(m.resolution_m > 0)) throw InputError(who + ": resolution must be > 0");
    if (m.detail_vertices.rows() != 0 || m.detail_faces.rows() != 0) {
        if (m.detail_vertices.rows() < 3 || m.detail_faces.rows() < 1)
            throw InputError(who + ": its detailed surface has " +
                             std::to_string(m.detail_vertices.rows()) +
                             " vertices and " +
                             std::to_string(m.detail_faces.rows()) +
                             " faces; give both or neither");
        if (!m.detail_vertices.allFinite())
            throw InputError(who + ": a detailed surface vertex is not finite");
    }
}

ModelData describe(const RecognitionModel& m) {
    ModelData d;
    try {
        d.adjacency = vertex_adjacency(m.faces, m.points.size());
    } catch (const InputError& e) {
        throw InputError("model '" + m.name + "': " + e.what());
    }
    d.centroid = m.points.points.colwise().mean().transpose();
    d.diameter = (m.points.points.colwise().maxCoeff() -
                  m.points.points.colwise().minCoeff())
                     .norm();
    d.radius = (m.points.points.rowwise() - d.centroid.transpose())
                   .rowwise()
                   .norm()
                   .maxCoeff();
    d.key = params_key(m.params);
    d.vertex_tree = std::make_unique<KdTree>(m.points.points);
    return d;
}

/// The detailed surface's samples, as the turn tests and the near-symmetries
/// see it.
Points3 detail_samples(const RecognitionModel& m, const TurnParams& P, Seed seed) {
    const bool own = m.detail_vertices.rows() == 0;
    Points3 S = sample_surface(own ? m.points.points : m.detail_vertices,
                               own ? m.faces : m.detail_faces,
                               P.detail_spacing_resolutions * m.resolution_m, seed);
    if (S.rows() < 3)
        throw InputError("its surface has no area to sample (" + std::to_string(S.rows()) +
                         " points)");
    return S;
}

/// The samples' tree, centre and radius into `d`.
void set_detail(Points3 S, const RecognitionModel& m, const TurnParams& P, ModelData& d) {
    d.detail_spacing = P.detail_spacing_resolutions * m.resolution_m;
    d.detail_centre = S.colwise().mean().transpose();
    d.detail_radius =
        (S.rowwise() - d.detail_centre.transpose()).rowwise().norm().maxCoeff();
    d.detail = std::make_unique<KdTree>(std::move(S));
    d.detail_pending = false;
}

/// The near-symmetries (given, or found on the detailed surface, whose
/// samples are then kept) and the ring. With given near-symmetries the
/// samples wait until a detection of the model needs them.
void add_detail(const RecognitionModel& m, const TurnParams& P, Seed seed,
                ModelData& d) {
    if (m.near_symmetries) {
        d.symmetries = *m.near_symmetries;
        d.detail_pending = true;
    } else {
        set_detail(detail_samples(m, P, seed), m, P, d);
        d.symmetries = near_symmetries(d.detail->points(), *d.detail, m.resolution_m, P.symmetry);
    }
    if (P.use_rings)
        d.ring = revolution_axis(d.symmetries, P.symmetry, P.ring_min_turn_share);
    if (d.ring) d.rings = ring_points(*d.ring, m.points);
}

/// `f(k)` for each model k of `which`, one model per task; an InputError of
/// any is thrown afterwards, naming its model.
template <class F>
void for_each_model(const std::vector<RecognitionModel>& models, const RecognizeParams& P,
                    const std::vector<std::size_t>& which, F f) {
    tbb::task_arena arena(P.threads > 0 ? P.threads : tbb::task_arena::automatic);
    std::vector<std::string> errors(which.size());
    arena.execute([&] {
        tbb::parallel_for(0, int(which.size()), [&](int i) {
            const std::size_t k = which[std::size_t(i)];
            try {
                f(k);
            } catch (const InputError& e) {
                errors[std::size_t(i)] = "model '" + models[k].name + "': " + e.what();
            }
        });
    });
    for (const auto& e : errors)
        if (!e.empty()) throw InputError(e);
}

}  // namespace

void prepare_models(const std::vector<RecognitionModel>& models, const RecognizeParams& P,
                    const std::vector<std::size_t>& which, bool stacks,
                    std::vector<ModelData>& data) {
    for (std::size_t k : which) {
        check_model(models[k], stacks);
        data[k] = describe(models[k]);
    }
    if (!P.turns.resolve_near_symmetries) return;
    for_each_model(models, P, which,
                   [&](std::size_t k) { add_detail(models[k], P.turns, P.seed, data[k]); });
}

void complete_details(const std::vector<RecognitionModel>& models, const RecognizeParams& P,
                      const std::vector<std::size_t>& which, std::vector<ModelData>& data) {
    for_each_model(models, P, which, [&](std::size_t k) {
        if (data[k].detail_pending)
            set_detail(detail_samples(models[k], P.turns, P.seed), models[k], P.turns, data[k]);
    });
}

void load_matched_models(const std::vector<int>& pick, const MatchState& state,
                         const Library& lib, const MatchingParams& P) {
    if (!lib.load) return;
    const std::size_t K = lib.models.size();
    std::vector<int> points(K, 0), last(K, -1);
    for (int i : pick)
        for (const auto& c : state.of[std::size_t(i)])
            if (last[std::size_t(c.model)] != i) {
                last[std::size_t(c.model)] = i;
                ++points[std::size_t(c.model)];
            }
    std::vector<std::size_t> matched;
    for (std::size_t k = 0; k < K; ++k)
        if (points[k] >= P.index_min_scene_points) matched.push_back(k);
    std::stable_sort(matched.begin(), matched.end(),
                     [&](std::size_t a, std::size_t b) { return points[a] > points[b]; });
    if (P.index_max_models > 0 && int(matched.size()) > P.index_max_models)
        matched.resize(std::size_t(P.index_max_models));
    std::vector<std::size_t> load;
    for (std::size_t k : matched)
        if (!lib.data[k].loaded) load.push_back(k);
    std::sort(load.begin(), load.end());
    if (!load.empty()) lib.load(load);
}

}  // namespace artisan::detail

namespace artisan {

std::vector<NearSymmetry> find_near_symmetries(const RecognitionModel& model,
                                               const RecognizeParams& P) {
    if (!P.turns.resolve_near_symmetries) return {};
    try {
        const KdTree tree(detail::detail_samples(model, P.turns, P.seed));
        return near_symmetries(tree.points(), tree, model.resolution_m, P.turns.symmetry);
    } catch (const InputError& e) {
        throw InputError("model '" + model.name + "': " + e.what());
    }
}

std::string near_symmetry_key(const RecognizeParams& P) {
    const auto& s = P.turns.symmetry;
    return fmt::format(
        "seed={} spacing={:.6g} step={:.6g}deg tol={:.6g} share={:.6g} probes={} min={:.6g}deg "
        "exact={:.6g}",
        P.seed, P.turns.detail_spacing_resolutions, s.step_deg, s.tolerance_resolutions,
        s.min_share, s.probe_points, s.min_turn_deg, s.exact_share);
}

}  // namespace artisan
