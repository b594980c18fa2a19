#pragma once
/// \file
/// Why a verified hypothesis was accepted or refused: each acceptance test
/// with the measure it read and the bar it compared it with, in the order
/// the recognizer applies them (accept.cpp).
#include <optional>
#include <string>
#include <vector>

#include "artisan/recognition/recognition_result.h"
#include "artisan/recognition/recognize_params.h"

namespace artisan {

/// One acceptance test of one hypothesis.
struct TestReading {
    std::string test;      ///< "matched fraction", "rms", "support thickness", ...
    std::string unit;      ///< "share", "m", "points", "correspondences"
    double value = 0;      ///< the measure read; NaN when not computed
    double bar = 0;        ///< the bar it is compared with, in `unit`
    std::string relation;  ///< how value must compare with bar: ">=", "<=", "<"
    /// Whether the test passed; unset when it was not computed (an earlier
    /// test refused the hypothesis, or the test does not apply).
    std::optional<bool> passed;
};

/// The acceptance tests of `h` (a verified hypothesis of model `model`, of
/// resolution `model_resolution_m`, in a scene of `scene_resolution_m`),
/// with the bars `params` set.
std::vector<TestReading> acceptance_readings(const VerifiedHypothesis& h,
                                             double model_resolution_m,
                                             double scene_resolution_m,
                                             const RecognizeParams& params);

/// The reading that gave an acceptance fate: the first test failed, or, for
/// a refusal by a physical test (below a plane, free space,
/// which a first-pass hypothesis with few correspondences still meets),
/// that test. Null for a fate of another stage (accepted, duplicate,
/// ambiguous turn).
const TestReading* refusing_reading(const std::vector<TestReading>& readings,
                                    Fate fate);

}  // namespace artisan
