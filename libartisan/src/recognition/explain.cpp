// The acceptance tests of a verified hypothesis as read by accept.cpp, in
// its order: a test is computed only when the ones before it passed (the
// correspondence count alone does not stop the physical tests in the first
// pass when a better pose may replace an accepted one).
#include "artisan/recognition/explain.h"

#include <cmath>
#include <limits>

namespace artisan {

std::vector<TestReading> acceptance_readings(const VerifiedHypothesis& h,
                                             double model_resolution_m,
                                             double scene_resolution_m,
                                             const RecognizeParams& P) {
    const AcceptanceParams& A = P.acceptance;
    const Detection& d = h.pose;
    const double res = std::max(model_resolution_m, scene_resolution_m);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<TestReading> out;
    bool open = true;  // every test so far passed
    auto read = [&](std::string test, std::string unit, double value, double bar,
                    std::string rel, bool computed) -> std::optional<bool> {
        TestReading r{std::move(test), std::move(unit), computed ? value : nan, bar,
                      rel, std::nullopt};
        if (computed)
            r.passed = rel == ">=" ? value >= bar : rel == "<=" ? value <= bar : value < bar;
        out.push_back(r);
        return r.passed;
    };
    auto step = [&](std::optional<bool> passed) { open = open && passed.value_or(false); };

    step(read("matched fraction", "share", d.matched_fraction, A.min_matched_fraction,
              ">=", true));
    step(read("rms", "m", d.rms_m, A.max_rms_resolutions * res, "<=", open));
    const auto thick = read("support thickness", "m", d.support_thickness_m,
                            A.flat.min_thickness_resolutions * res, ">=", open);
    if (thick == false) {
        // A flat match: the flat surface must end where the model does.
        const auto& F = A.flat;
        step(read("flat continuation", "share", d.flat_continuation, F.max_continuation,
                  "<=", d.flat_continuation >= 0));
        step(read("flat enclosed", "points", d.flat_enclosed, F.max_enclosed, "<=",
                  d.flat_enclosed >= 0));
        step(read("flat free space", "share", d.flat_free_space_conflict,
                  F.max_free_space_conflict, "<=", d.flat_free_space_conflict >= 0));
    }
    bool physical = open;
    if (d.pass > 0) {
        const auto ok = read("second-pass correspondences", "correspondences",
                             d.correspondences, P.second_pass.min_correspondences,
                             ">=", open);
        step(ok);
        physical = open;
    }
    {
        const bool few = d.correspondences < A.min_correspondences &&
                         !(d.correspondences >= A.small_group_correspondences &&
                           d.matched_fraction >= A.small_group_min_matched_fraction);
        TestReading r{"correspondences", "correspondences",
                      open ? double(d.correspondences) : nan,
                      double(A.min_correspondences),
                      ">= (or >= " + std::to_string(A.small_group_correspondences) +
                          " when matched fraction >= " +
                          std::to_string(A.small_group_min_matched_fraction) + ")",
                      std::nullopt};
        if (open) r.passed = !few;
        out.push_back(r);
        // Refused for few correspondences alone, a hypothesis still meets
        // the physical tests when a better pose may replace an accepted one.
        if (open && few && !(P.duplicates.better_pose_fraction > 0)) physical = false;
        open = open && !few;
    }
    const auto below = read("below a plane", "share", d.below_plane,
                            A.below_plane.max_share, "<=",
                            physical && d.below_plane >= 0);
    physical = physical && below.value_or(true);
    const auto free = read("free space", "share", d.free_space_conflict,
                           A.free_space.max_conflict, "<=", physical);
    physical = physical && free.value_or(false);
    return out;
}

const TestReading* refusing_reading(const std::vector<TestReading>& readings,
                                    Fate fate) {
    if (fate == Fate::accepted || stage_of(fate) != Stage::acceptance) return nullptr;
    const bool physical = fate == Fate::below_plane || fate == Fate::free_space;
    for (const TestReading& r : readings)
        if (r.passed == false && (!physical || r.test == to_string(fate))) return &r;
    return nullptr;
}

}  // namespace artisan
