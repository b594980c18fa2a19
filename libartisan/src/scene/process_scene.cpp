#include "artisan/scene/process_scene.h"

#include <chrono>
#include <string>

#include "artisan/core/error.h"
#include "artisan/scene/remove_by_incidence.h"
#include "artisan/scene/remove_small_components.h"

namespace artisan {

namespace {

using Clock = std::chrono::steady_clock;

/// The steps after the grid mesh; `t0` is when the previous step ended.
void finish(ProcessedScene& out, const ProcessSceneParams& params,
            Clock::time_point t0);

}  // namespace

ProcessedScene process_scene(const OrganizedCloud& cloud,
                             const ProcessSceneParams& params) {
    ProcessedScene out;
    out.input_valid = cloud.valid_count();
    auto t0 = Clock::now();
    out.surface = grid_mesh(cloud, params.grid);
    const auto t1 = Clock::now();
    out.steps.push_back({"grid mesh", 0, out.surface.vertex_count(),
                         out.surface.face_count(),
                         std::chrono::duration<double>(t1 - t0).count()});
    finish(out, params, t1);
    return out;
}

ProcessedScene process_surface(SceneSurface surface,
                               const ProcessSceneParams& params) {
    ProcessedScene out;
    if (surface.pixel.size() != std::size_t(surface.vertex_count()))
        throw InputError(
            "process_surface: SceneSurface.pixel must have one entry per "
            "vertex");
    for (Eigen::Index f = 0; f < surface.face_count(); ++f)
        for (int k = 0; k < 3; ++k)
            if (surface.faces(f, k) < 0 ||
                surface.faces(f, k) >= surface.vertex_count())
                throw InputError("process_surface: face " + std::to_string(f) +
                                 " refers to vertex " +
                                 std::to_string(surface.faces(f, k)) + " of " +
                                 std::to_string(surface.vertex_count()));
    out.input_valid = surface.vertex_count();
    out.surface = std::move(surface);
    out.steps.push_back(
        {"mesh", 0, out.surface.vertex_count(), out.surface.face_count(), 0.0});
    finish(out, params, Clock::now());
    return out;
}

namespace {

void finish(ProcessedScene& out, const ProcessSceneParams& params,
            Clock::time_point t0) {
    auto record = [&](const char* name, Eigen::Index removed) {
        const auto t1 = Clock::now();
        out.steps.push_back({name, removed, out.surface.vertex_count(),
                             out.surface.face_count(),
                             std::chrono::duration<double>(t1 - t0).count()});
        t0 = t1;
    };
    record("incidence",
           remove_by_incidence(out.surface, params.max_incidence_deg));
    record("small patches",
           remove_small_components(out.surface, params.min_component_vertices));
    if (out.surface.vertex_count() == 0)
        throw InputError(
            "scene processing left no vertices (no valid points in the region "
            "of "
            "interest, or every patch was removed)");
    // The topology is final from here on: one adjacency for smoothing, normals
    // and resolution.
    const VertexAdjacency adjacency = vertex_adjacency(out.surface);
    taubin_smooth(out.surface, adjacency, params.taubin);
    record("smooth", 0);
    out.points.points = out.surface.points;
    out.points.normals = normals_toward_sensor(out.surface, adjacency);
    out.resolution_m = median_edge_length(out.surface, adjacency);
    record("normals", 0);
}

}  // namespace
}  // namespace artisan
