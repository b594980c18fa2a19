// Mirrors artisan/recognition/recognize_params.h, recognition_result.h and
// explain.h.
#include "artisan/recognition/recognize_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "artisan/core/error.h"
#include "artisan/recognition/explain.h"
#include "artisan/recognition/recognition_result.h"

namespace artisan {
namespace {

std::string error_of(const RecognizeParams& p) {
    try {
        validate(p);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(RecognizeParams, DefaultsAreValid) { EXPECT_EQ(error_of({}), ""); }

TEST(RecognizeParams, ValidateNamesTheFieldAndItsValue) {
    RecognizeParams p;
    p.selection.scene_fraction = 0;
    EXPECT_NE(error_of(p).find("selection.scene_fraction"), std::string::npos)
        << error_of(p);
    p = {};
    p.turns.min_matched_share = 1.5;
    const std::string e = error_of(p);
    EXPECT_NE(e.find("turns.min_matched_share"), std::string::npos) << e;
    EXPECT_NE(e.find("1.5"), std::string::npos) << e;
    p = {};
    p.acceptance.free_space.cast_model = 3;
    EXPECT_NE(error_of(p).find("acceptance.free_space.cast_model"), std::string::npos);
    // Abandoning a hypothesis above the acceptance bar would refuse poses
    // that could have been accepted.
    p = {};
    p.acceptance.min_matched_fraction = 0.05;
    EXPECT_NE(error_of(p).find("verification.icp.abandon_below_fraction"),
              std::string::npos)
        << error_of(p);
    p.verification.icp.abandon_below_fraction = 0.05;
    EXPECT_NE(error_of(p).find("verification.icp.late_abandon_below_fraction"),
              std::string::npos);
    p.verification.icp.late_abandon_below_fraction = 0.04;
    EXPECT_EQ(error_of(p), "");
}

TEST(RecognizeParams, SetFieldReachesNestedFieldsByTheirPath) {
    RecognizeParams p;
    set_field(p, "acceptance.free_space.max_conflict", 0.12);
    EXPECT_DOUBLE_EQ(p.acceptance.free_space.max_conflict, 0.12);
    set_field(p, "second_pass.rings", 0);
    EXPECT_FALSE(p.second_pass.rings);
    set_field(p, "hypotheses.ring_triples.seeds", 299.6);
    EXPECT_EQ(p.hypotheses.ring_triples.seeds, 300);
    set_field(p, "turns.fit.min_z", -1.5);
    EXPECT_DOUBLE_EQ(p.turns.fit.min_z, -1.5);
    try {
        set_field(p, "min_matched_fraction", 0.2);
        FAIL() << "an old flat name was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("min_matched_fraction"), std::string::npos);
    }
    // fields() lists each name once, with the value set_field() gave it.
    std::set<std::string> names;
    for (const auto& [name, value] : fields(p)) {
        EXPECT_TRUE(names.insert(name).second) << name << " twice";
        if (name == "acceptance.free_space.max_conflict") {
            EXPECT_DOUBLE_EQ(value, 0.12);
        }
        RecognizeParams q = p;
        EXPECT_NO_THROW(set_field(q, name, value)) << name;
    }
    EXPECT_GT(names.size(), 60u);
}

TEST(Fate, NamesAndStagesAreThoseOfTheReports) {
    EXPECT_EQ(to_string(Fate::below_plane), "below a plane");
    EXPECT_EQ(to_string(Fate::few_correspondences), "few correspondences");
    EXPECT_EQ(to_string(Fate::ambiguous_turn), "ambiguous turn");
    EXPECT_EQ(stage_of(Fate::free_space), Stage::acceptance);
    EXPECT_EQ(stage_of(Fate::duplicate), Stage::duplicates);
    EXPECT_EQ(stage_of(Fate::ambiguous_turn), Stage::turns);
    EXPECT_EQ(to_string(stage_of(Fate::ambiguous_turn)), "turns");
}

const TestReading* reading(const std::vector<TestReading>& r, const std::string& test) {
    for (const auto& x : r)
        if (x.test == test) return &x;
    return nullptr;
}

TEST(Explain, ReadsEachTestWithItsBarInTheRecognizersOrder) {
    const RecognizeParams P;
    VerifiedHypothesis h;
    h.pose.matched_fraction = 0.3;
    h.pose.rms_m = 0.004;               // bar 0.75 * 10 mm
    h.pose.support_thickness_m = 0.03;  // not flat
    h.pose.correspondences = 40;
    h.pose.below_plane = 0.0;
    h.pose.free_space_conflict = 0.11;  // over 0.08
    h.fate = Fate::free_space;
    const auto r = acceptance_readings(h, 0.01, 0.005, P);
    const TestReading* rms = reading(r, "rms");
    ASSERT_NE(rms, nullptr);
    EXPECT_DOUBLE_EQ(rms->bar, 0.0075);
    EXPECT_EQ(rms->passed, true);
    EXPECT_EQ(reading(r, "flat continuation"), nullptr);  // not a flat match
    const TestReading* fs = reading(r, "free space");
    ASSERT_NE(fs, nullptr);
    EXPECT_DOUBLE_EQ(fs->bar, 0.08);
    EXPECT_EQ(fs->passed, false);

    // Refused for its RMS: nothing after it is read.
    h.pose.rms_m = 0.009;
    h.fate = Fate::rms;
    const auto q = acceptance_readings(h, 0.01, 0.005, P);
    EXPECT_EQ(reading(q, "rms")->passed, false);
    EXPECT_FALSE(reading(q, "support thickness")->passed.has_value());
    EXPECT_TRUE(std::isnan(reading(q, "free space")->value));
}

}  // namespace
}  // namespace artisan
