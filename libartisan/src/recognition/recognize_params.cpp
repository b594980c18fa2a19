#include "artisan/recognition/recognize_params.h"

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {
namespace {

/// Checks of one field each; the message names the field and its value.
struct Checker {
    static std::string value(double v) {
        std::string s = std::to_string(v);
        while (s.size() > 1 && s.back() == '0') s.pop_back();
        if (!s.empty() && s.back() == '.') s.pop_back();
        return s;
    }
    static void fail(const char* field, const std::string& want, double v) {
        throw InputError("RecognizeParams: " + std::string(field) + " must be " +
                         want + ", got " + value(v));
    }
    static void share(const char* f, double v) {  // [0, 1]
        if (!(v >= 0 && v <= 1)) fail(f, "in [0, 1]", v);
    }
    static void positive(const char* f, double v) {
        if (!(v > 0) || !std::isfinite(v)) fail(f, "> 0", v);
    }
    static void non_negative(const char* f, double v) {
        if (!(v >= 0) || !std::isfinite(v)) fail(f, ">= 0", v);
    }
    static void at_least(const char* f, double v, double lo) {
        if (!(v >= lo)) fail(f, ">= " + value(lo), v);
    }
    static void finite(const char* f, double v) {
        if (!std::isfinite(v) && !std::isinf(v)) fail(f, "a number", v);
    }
};

}  // namespace

void validate(const RecognizeParams& p) {
    using C = Checker;
    C::non_negative("threads", p.threads);
    C::non_negative("scene_normals.radius_model_resolutions",
                    p.scene_normals.radius_model_resolutions);
    const auto& s = p.selection;
    if (!(s.scene_fraction > 0 && s.scene_fraction <= 1))
        C::fail("selection.scene_fraction", "in (0, 1]", s.scene_fraction);
    C::share("selection.max_planar_mass", s.max_planar_mass);
    C::at_least("matching.index_min_scene_points", p.matching.index_min_scene_points, 1);
    C::non_negative("matching.index_max_models", p.matching.index_max_models);

    const auto& h = p.hypotheses;
    C::at_least("hypotheses.max_filtered", h.max_filtered, 1);
    C::at_least("hypotheses.max_grouped", h.max_grouped, 1);
    C::positive("hypotheses.inlier_resolutions", h.inlier_resolutions);
    C::at_least("hypotheses.max_ring_hypotheses", h.max_ring_hypotheses, 1);
    C::non_negative("hypotheses.max_verified", h.max_verified);
    C::non_negative("hypotheses.ring_screen_vertices", h.ring_screen_vertices);
    C::non_negative("hypotheses.ring_screen_flat_resolutions",
                    h.ring_screen_flat_resolutions);
    C::at_least("hypotheses.max_hypotheses", h.max_hypotheses, 1);
    C::at_least("hypotheses.triples.seeds", h.triples.seeds, 0);
    C::at_least("hypotheses.ring_triples.seeds", h.ring_triples.seeds, 0);

    const auto& sp = p.second_pass;
    C::share("second_pass.fraction", sp.fraction);
    C::at_least("second_pass.max_hypotheses", sp.max_hypotheses, 1);
    C::non_negative("second_pass.min_correspondences", sp.min_correspondences);

    const auto& a = p.acceptance;
    C::share("acceptance.min_matched_fraction", a.min_matched_fraction);
    C::positive("acceptance.max_rms_resolutions", a.max_rms_resolutions);
    C::non_negative("acceptance.min_correspondences", a.min_correspondences);
    C::non_negative("acceptance.small_group_correspondences",
                    a.small_group_correspondences);
    C::share("acceptance.small_group_min_matched_fraction",
             a.small_group_min_matched_fraction);
    C::non_negative("acceptance.flat.min_thickness_resolutions",
                    a.flat.min_thickness_resolutions);
    if (!(a.flat.max_continuation <= 1))
        C::fail("acceptance.flat.max_continuation", "<= 1", a.flat.max_continuation);
    C::positive("acceptance.flat.radius", a.flat.radius);
    C::positive("acceptance.flat.plane_tolerance_resolutions",
                a.flat.plane_tolerance_resolutions);
    if (!(a.flat.normal_deg > 0 && a.flat.normal_deg <= 90))
        C::fail("acceptance.flat.normal_deg", "in (0, 90]", a.flat.normal_deg);
    C::non_negative("acceptance.flat.max_enclosed", a.flat.max_enclosed);
    C::share("acceptance.flat.max_free_space_conflict", a.flat.max_free_space_conflict);
    C::non_negative("acceptance.flat.free_space_margin_resolutions",
                    a.flat.free_space_margin_resolutions);
    C::share("acceptance.below_plane.max_share", a.below_plane.max_share);
    C::non_negative("acceptance.below_plane.margin_resolutions",
                    a.below_plane.margin_resolutions);
    C::positive("acceptance.below_plane.tolerance_resolutions",
                a.below_plane.tolerance_resolutions);
    C::at_least("acceptance.below_plane.max_planes", a.below_plane.max_planes, 0);
    C::share("acceptance.below_plane.min_share", a.below_plane.min_share);
    C::share("acceptance.free_space.max_conflict", a.free_space.max_conflict);
    C::non_negative("acceptance.free_space.margin_resolutions",
                    a.free_space.margin_resolutions);
    C::at_least("acceptance.free_space.rays", a.free_space.rays, 0);
    if (!(a.free_space.cast_model >= 0 && a.free_space.cast_model <= 2))
        C::fail("acceptance.free_space.cast_model", "0, 1 or 2", a.free_space.cast_model);

    const auto& v = p.verification.icp;
    C::positive("verification.icp.start_distance_resolutions",
                v.start_distance_resolutions);
    C::positive("verification.icp.final_distance_resolutions",
                v.final_distance_resolutions);
    C::at_least("verification.icp.max_iterations", v.max_iterations, 1);
    C::non_negative("verification.icp.late_abandon_pass", v.late_abandon_pass);
    // Giving up below the acceptance bar only: a hypothesis abandoned at a
    // higher share could have been accepted.
    if (!(v.abandon_below_fraction >= 0 &&
          v.abandon_below_fraction <= a.min_matched_fraction))
        C::fail("verification.icp.abandon_below_fraction",
                "in [0, acceptance.min_matched_fraction]", v.abandon_below_fraction);
    if (!(v.late_abandon_below_fraction >= 0 &&
          v.late_abandon_below_fraction <= a.min_matched_fraction))
        C::fail("verification.icp.late_abandon_below_fraction",
                "in [0, acceptance.min_matched_fraction]",
                v.late_abandon_below_fraction);

    const auto& d = p.duplicates;
    C::positive("duplicates.distance_fraction", d.distance_fraction);
    C::share("duplicates.max_shared_fraction", d.max_shared_fraction);
    C::positive("duplicates.explained_distance_resolutions",
                d.explained_distance_resolutions);
    C::share("duplicates.max_contained_fraction", d.max_contained_fraction);
    C::non_negative("duplicates.better_pose_fraction", d.better_pose_fraction);

    const auto& t = p.turns;
    C::share("turns.ring_min_turn_share", t.ring_min_turn_share);
    C::positive("turns.detail_spacing_resolutions", t.detail_spacing_resolutions);
    C::positive("turns.fit_tolerance_resolutions", t.fit_tolerance_resolutions);
    C::at_least("turns.fit.fit_points", t.fit.fit_points, 10);
    C::at_least("turns.fit.finalists", t.fit.finalists, 1);
    C::non_negative("turns.fit.same_pose_deg", t.fit.same_pose_deg);
    C::finite("turns.fit.min_z", t.fit.min_z);
    C::finite("turns.ambiguous_margin_z", t.ambiguous_margin_z);
    C::share("turns.min_matched_share", t.min_matched_share);
    C::positive("turns.free_space_ratio", t.free_space_ratio);
    C::non_negative("turns.place_rivals", t.place_rivals);

    C::non_negative("polish.iterations", p.polish.iterations);
}

}  // namespace artisan

namespace artisan {
namespace {

template <class T>
void assign(T& field, double v) {
    if constexpr (std::is_same_v<T, bool>)
        field = v != 0;
    else if constexpr (std::is_integral_v<T>)
        field = T(std::llround(v));
    else
        field = v;
}

struct Field {
    const char* name;
    void (*set)(RecognizeParams&, double);
    double (*get)(const RecognizeParams&);
};

#define ARTISAN_FIELD(path)                                              \
    Field {                                                              \
        #path, [](RecognizeParams& p, double v) { assign(p.path, v); },  \
            [](const RecognizeParams& p) { return double(p.path); }      \
    }

const std::vector<Field>& field_table() {
    static const std::vector<Field> table = {
        ARTISAN_FIELD(seed),
        ARTISAN_FIELD(scene_normals.radius_model_resolutions),
        ARTISAN_FIELD(selection.scene_fraction),
        ARTISAN_FIELD(selection.at_model_resolution),
        ARTISAN_FIELD(selection.max_planar_mass),
        ARTISAN_FIELD(matching.similarity.lambda),
        ARTISAN_FIELD(matching.correspondence.outlier_fourth_spreads),
        ARTISAN_FIELD(matching.correspondence.max_per_scene_point),
        ARTISAN_FIELD(matching.correspondence.min_relative_similarity),
        ARTISAN_FIELD(matching.correspondence.consistency_threshold),
        ARTISAN_FIELD(matching.correspondence.min_consistent),
        ARTISAN_FIELD(matching.index_min_scene_points),
        ARTISAN_FIELD(matching.index_max_models),
        ARTISAN_FIELD(hypotheses.max_filtered),
        ARTISAN_FIELD(hypotheses.max_grouped),
        ARTISAN_FIELD(hypotheses.grouping.threshold),
        ARTISAN_FIELD(hypotheses.grouping.max_groups),
        ARTISAN_FIELD(hypotheses.grouping.gamma_resolutions),
        ARTISAN_FIELD(hypotheses.grouping.min_group_size),
        ARTISAN_FIELD(hypotheses.inlier_resolutions),
        ARTISAN_FIELD(hypotheses.triples.seeds),
        ARTISAN_FIELD(hypotheses.triples.max_hypotheses),
        ARTISAN_FIELD(hypotheses.triples.trials_per_seed),
        ARTISAN_FIELD(hypotheses.triples.spread_seeds),
        ARTISAN_FIELD(hypotheses.ring_triples.seeds),
        ARTISAN_FIELD(hypotheses.ring_triples.max_hypotheses),
        ARTISAN_FIELD(hypotheses.ring_triples.spread_seeds),
        ARTISAN_FIELD(hypotheses.max_ring_hypotheses),
        ARTISAN_FIELD(hypotheses.ring_screen_vertices),
        ARTISAN_FIELD(hypotheses.ring_screen_flat_resolutions),
        ARTISAN_FIELD(hypotheses.max_hypotheses),
        ARTISAN_FIELD(hypotheses.max_verified),
        ARTISAN_FIELD(second_pass.regroup_unexplained),
        ARTISAN_FIELD(second_pass.fraction),
        ARTISAN_FIELD(second_pass.max_hypotheses),
        ARTISAN_FIELD(second_pass.rings),
        ARTISAN_FIELD(second_pass.min_correspondences),
        ARTISAN_FIELD(verification.icp.start_distance_resolutions),
        ARTISAN_FIELD(verification.icp.final_distance_resolutions),
        ARTISAN_FIELD(verification.icp.max_normal_angle_deg),
        ARTISAN_FIELD(verification.icp.max_iterations),
        ARTISAN_FIELD(verification.icp.abandon_below_fraction),
        ARTISAN_FIELD(verification.icp.late_abandon_pass),
        ARTISAN_FIELD(verification.icp.late_abandon_below_fraction),
        ARTISAN_FIELD(acceptance.min_matched_fraction),
        ARTISAN_FIELD(acceptance.max_rms_resolutions),
        ARTISAN_FIELD(acceptance.min_correspondences),
        ARTISAN_FIELD(acceptance.small_group_correspondences),
        ARTISAN_FIELD(acceptance.small_group_min_matched_fraction),
        ARTISAN_FIELD(acceptance.flat.min_thickness_resolutions),
        ARTISAN_FIELD(acceptance.flat.max_continuation),
        ARTISAN_FIELD(acceptance.flat.radius),
        ARTISAN_FIELD(acceptance.flat.plane_tolerance_resolutions),
        ARTISAN_FIELD(acceptance.flat.normal_deg),
        ARTISAN_FIELD(acceptance.flat.max_enclosed),
        ARTISAN_FIELD(acceptance.flat.max_free_space_conflict),
        ARTISAN_FIELD(acceptance.flat.free_space_margin_resolutions),
        ARTISAN_FIELD(acceptance.below_plane.max_share),
        ARTISAN_FIELD(acceptance.below_plane.margin_resolutions),
        ARTISAN_FIELD(acceptance.below_plane.tolerance_resolutions),
        ARTISAN_FIELD(acceptance.below_plane.max_planes),
        ARTISAN_FIELD(acceptance.below_plane.min_share),
        ARTISAN_FIELD(acceptance.free_space.max_conflict),
        ARTISAN_FIELD(acceptance.free_space.margin_resolutions),
        ARTISAN_FIELD(acceptance.free_space.along_plane),
        ARTISAN_FIELD(acceptance.free_space.rays),
        ARTISAN_FIELD(acceptance.free_space.cast_model),
        ARTISAN_FIELD(duplicates.distance_fraction),
        ARTISAN_FIELD(duplicates.max_shared_fraction),
        ARTISAN_FIELD(duplicates.explained_distance_resolutions),
        ARTISAN_FIELD(duplicates.max_contained_fraction),
        ARTISAN_FIELD(duplicates.better_pose_fraction),
        ARTISAN_FIELD(turns.resolve_near_symmetries),
        ARTISAN_FIELD(turns.symmetry.step_deg),
        ARTISAN_FIELD(turns.symmetry.tolerance_resolutions),
        ARTISAN_FIELD(turns.symmetry.min_share),
        ARTISAN_FIELD(turns.symmetry.probe_points),
        ARTISAN_FIELD(turns.symmetry.min_turn_deg),
        ARTISAN_FIELD(turns.symmetry.exact_share),
        ARTISAN_FIELD(turns.use_rings),
        ARTISAN_FIELD(turns.ring_min_turn_share),
        ARTISAN_FIELD(turns.detail_spacing_resolutions),
        ARTISAN_FIELD(turns.fit_tolerance_resolutions),
        ARTISAN_FIELD(turns.fit.min_z),
        ARTISAN_FIELD(turns.fit.fit_points),
        ARTISAN_FIELD(turns.fit.finalists),
        ARTISAN_FIELD(turns.fit.same_pose_deg),
        ARTISAN_FIELD(turns.fit.alternative_z),
        ARTISAN_FIELD(turns.ring_min_z),
        ARTISAN_FIELD(turns.ambiguous_margin_z),
        ARTISAN_FIELD(turns.min_matched_share),
        ARTISAN_FIELD(turns.free_space_slack),
        ARTISAN_FIELD(turns.free_space_ratio),
        ARTISAN_FIELD(turns.place_rivals),
        ARTISAN_FIELD(polish.iterations),
    };
    return table;
}
#undef ARTISAN_FIELD

}  // namespace

void set_field(RecognizeParams& params, std::string_view name, double value) {
    for (const Field& f : field_table())
        if (name == f.name) {
            f.set(params, value);
            return;
        }
    throw InputError("RecognizeParams has no field '" + std::string(name) +
                     "' (see recognize_params.h; names are dotted paths such as "
                     "acceptance.min_matched_fraction)");
}

std::vector<std::pair<std::string, double>> fields(const RecognizeParams& params) {
    std::vector<std::pair<std::string, double>> out;
    for (const Field& f : field_table()) out.emplace_back(f.name, f.get(params));
    return out;
}

}  // namespace artisan
