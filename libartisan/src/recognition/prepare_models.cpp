// Stage 0 (when the Recognizer is made): what each model needs at every
// scan, its adjacency, size, vertex tree, and, for the turn tests, dense
// samples of its detailed surface, its near-symmetries and its axis and hull
// of revolution.
#include <tbb/parallel_for.h>

#include "artisan/core/error.h"
#include "artisan/mesh/sample_surface.h"
#include "stages.h"

namespace artisan::detail {
namespace {

void check_model(const RecognitionModel& m) {
    const std::string who = "model '" + m.name + "'";
    if (m.points.size() < 3) throw InputError(who + " has fewer than 3 points");
    if (m.points.normals.rows() != m.points.size())
        throw InputError(who + ": points and normals differ in number");
    if (!m.points.points.allFinite() || !m.points.normals.allFinite())
        throw InputError(who + ": a point or normal is not finite");
    validate(m.params);
    const int w = m.params.image_width_bins;
    if (m.stack.rows() != m.points.size() || m.stack.cols() != w * w)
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

/// The detailed surface's samples, the near-symmetries and the ring.
void add_detail(const RecognitionModel& m, const TurnParams& P, Seed seed,
                ModelData& d) {
    const bool own = m.detail_vertices.rows() == 0;
    d.detail_spacing = P.detail_spacing_resolutions * m.resolution_m;
    Points3 S = sample_surface(own ? m.points.points : m.detail_vertices,
                               own ? m.faces : m.detail_faces, d.detail_spacing,
                               seed);
    if (S.rows() < 3)
        throw InputError("its surface has no area to sample (" +
                         std::to_string(S.rows()) + " points)");
    d.detail = std::make_unique<KdTree>(S);
    d.detail_centre = S.colwise().mean().transpose();
    d.detail_radius = (S.rowwise() - d.detail_centre.transpose())
                          .rowwise()
                          .norm()
                          .maxCoeff();
    d.symmetries = m.near_symmetries
                       ? *m.near_symmetries
                       : near_symmetries(S, *d.detail, m.resolution_m,
                                         P.symmetry);
    if (P.use_rings)
        d.ring = revolution_axis(d.symmetries, P.symmetry, P.ring_min_turn_share);
    if (d.ring) d.rings = ring_points(*d.ring, m.points);
}

}  // namespace

std::vector<ModelData> prepare_models(const std::vector<RecognitionModel>& models,
                                      const RecognizeParams& P) {
    if (models.empty()) throw InputError("Recognizer: no models given");
    std::vector<ModelData> data;
    for (const auto& m : models) {
        check_model(m);
        data.push_back(describe(m));
    }
    if (!P.turns.resolve_near_symmetries) return data;
    // One model per task.
    tbb::task_arena arena(P.threads > 0 ? P.threads : tbb::task_arena::automatic);
    std::vector<std::string> errors(models.size());
    arena.execute([&] {
        tbb::parallel_for(0, int(models.size()), [&](int k) {
            try {
                add_detail(models[std::size_t(k)], P.turns, P.seed,
                           data[std::size_t(k)]);
            } catch (const InputError& e) {
                errors[std::size_t(k)] =
                    "model '" + models[std::size_t(k)].name + "': " + e.what();
            }
        });
    });
    for (const auto& e : errors)
        if (!e.empty()) throw InputError(e);
    return data;
}

}  // namespace artisan::detail
