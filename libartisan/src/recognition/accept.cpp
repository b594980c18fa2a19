// Acceptance: the tests a verified pose must pass, cheapest first. The fate
// of a hypothesis is the first test it fails: matched fraction, RMS, flat
// support, correspondences, then the physical tests (below a plane, free
// space). A hypothesis refused only for few correspondences
// is kept aside in case a pose of its model at its place is accepted
// (duplicates.cpp).
#include <algorithm>
#include <cmath>

#include "artisan/mesh/thinnest_spread.h"
#include "artisan/pose/flat_continuation.h"
#include "stages.h"

namespace artisan::detail {
namespace {

/// A flat match (a face of the model seen face on, or a plane the face was
/// matched on) is kept when the flat surface ends where the model does and
/// nothing of the model stands in front of the face in seen free space.
bool flat_support_holds(const VerifiedPose& V, const RecognitionModel& M,
                        const ModelData& D, const SceneContext& ctx,
                        const RecognizeParams& P, Detection& d) {
    const AcceptanceParams& A = P.acceptance;
    const FlatSupportParams& F = A.flat;
    const double res = ctx.res(M);
    const FlatContinuation fc = flat_continuation(
        M.points.points, V.model_vertices, *D.vertex_tree, ctx.scene, ctx.tree,
        V.model_to_scene, D.centroid,
        {.radius_m = 0.5 * F.radius * D.diameter,
         .plane_tolerance_m = F.plane_tolerance_resolutions * res,
         .normal_deg = F.normal_deg,
         .surface_distance_m =
             P.verification.icp.final_distance_resolutions * res});
    d.flat_continuation = fc.share();
    d.flat_enclosed = fc.enclosed;
    // The matched face's own scene points lie in its plane: with fewer than
    // 3 of them there the plane is not the face's.
    if (!(fc.on_model >= 3 && d.flat_continuation <= F.max_continuation &&
          fc.enclosed <= F.max_enclosed))
        return false;
    const FreeSpaceParams& S = A.free_space;
    d.flat_free_space_conflict =
        ctx.view.check(M.points, V.model_to_scene,
                       F.free_space_margin_resolutions * res, S.along_plane,
                       free_space_rays(S, M, ctx.resolution_m), S.cast_model >= 1 ? &M.faces : nullptr)
            .conflict_fraction();
    return d.flat_free_space_conflict <= F.max_free_space_conflict;
}

/// Whether a group is too small: fewer than min_correspondences, unless it
/// has small_group_correspondences and the match is large (a model of
/// revolution gathers few: its images repeat around the axis).
bool few_correspondences(int group, double matched_fraction,
                         const AcceptanceParams& A) {
    return group < A.min_correspondences &&
           !(group >= A.small_group_correspondences &&
             matched_fraction >= A.small_group_min_matched_fraction);
}

}  // namespace

int free_space_rays(const FreeSpaceParams& S, const RecognitionModel& m,
                    double scene_resolution_m) {
    if (S.rays > 0) return S.rays;
    const double ratio = m.resolution_m / scene_resolution_m;
    return std::max(1, int(std::lround(0.25 * M_PI * ratio * ratio)));
}

std::optional<Fate> physical_fate(const SceneContext& ctx, const Library& lib,
                                  int model, const Eigen::Isometry3d& T,
                                  const AcceptanceParams& A, Detection& d) {
    const auto& M = lib.models[std::size_t(model)];
    const double res = ctx.res(M);
    if (!ctx.planes.empty()) {
        d.below_plane = 0;
        for (const ScenePlane& plane : ctx.planes)
            d.below_plane = std::max(
                d.below_plane,
                plane_penetration(plane, ctx.scene.points, M.points.points, T,
                                  A.below_plane.margin_resolutions * res)
                    .share());
        if (d.below_plane > A.below_plane.max_share) return Fate::below_plane;
    }
    const FreeSpaceParams& S = A.free_space;
    d.free_space_conflict =
        ctx.view.check(M.points, T, S.margin_resolutions * res, S.along_plane,
                       free_space_rays(S, M, ctx.resolution_m), S.cast_model >= 2 ? &M.faces : nullptr)
            .conflict_fraction();
    if (d.free_space_conflict > S.max_conflict) return Fate::free_space;
    return std::nullopt;
}

void accept_hypotheses(const std::vector<Hypothesis>& hyps, int pass,
                       const SceneContext& ctx, const Library& lib,
                       const RecognizeParams& P, RecognitionResult& result,
                       std::vector<Accepted>& accepted,
                       std::vector<Accepted>& alternates) {
    const AcceptanceParams& A = P.acceptance;
    for (const auto& H : hyps) {
        const auto& V = H.verified;
        const auto& M = lib.models[std::size_t(H.model)];
        const auto& D = lib.data[std::size_t(H.model)];
        auto& st = result.models[std::size_t(H.model)];
        if (V.matched_fraction > st.best_matched_fraction) {
            st.best_matched_fraction = V.matched_fraction;
            st.best_rms_m = V.rms_m;
        }
        const double res = ctx.res(M);
        const double max_rms = A.max_rms_resolutions * res;
        const int group = int(H.group.size());
        Detection d;
        d.model = H.model;
        d.name = M.name;
        d.model_to_scene = V.model_to_scene;
        d.matched_fraction = V.matched_fraction;
        d.rms_m = V.rms_m;
        d.score = V.matched_fraction * std::max(0.0, 1.0 - V.rms_m / max_rms);
        d.correspondences = group;
        d.pass = pass;
        d.support_thickness_m = thinnest_spread(M.points.points, V.model_vertices);
        std::optional<Fate> fate;
        if (V.matched < 3 || V.matched_fraction < A.min_matched_fraction)
            fate = Fate::few_matched;
        else if (V.rms_m > max_rms)
            fate = Fate::rms;
        else if (d.support_thickness_m < A.flat.min_thickness_resolutions * res &&
                 !flat_support_holds(V, M, D, ctx, P, d))
            fate = Fate::flat_support;
        // The second pass looks where the first found nothing, among
        // clutter: its poses need more correspondences.
        if (!fate && pass > 0 && group < P.second_pass.min_correspondences)
            fate = Fate::few_correspondences;
        bool few_only = false;
        if (!fate && few_correspondences(group, V.matched_fraction, A)) {
            if (P.duplicates.better_pose_fraction > 0)
                few_only = true;
            else
                fate = Fate::few_correspondences;
        }
        if (!fate) fate = physical_fate(ctx, lib, H.model, V.model_to_scene, A, d);
        if (!fate && few_only) fate = Fate::few_correspondences;
        const bool kept = !fate || (few_only && *fate == Fate::few_correspondences);
        result.verified.push_back({d, fate.value_or(Fate::accepted)});
        if (!kept) continue;
        std::vector<int> sp = V.scene_points;
        std::sort(sp.begin(), sp.end());
        sp.erase(std::unique(sp.begin(), sp.end()), sp.end());
        (few_only ? alternates : accepted)
            .push_back({d, std::move(sp), result.verified.size() - 1});
    }
}

}  // namespace artisan::detail
