#pragma once
/// \file
/// What Recognizer::recognize() returns: detections, every verified
/// hypothesis with its fate, and per-stage timing and counts.
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "artisan/core/types.h"
#include "artisan/match/correspondences.h"

namespace artisan {

/// The stages of Recognizer::recognize(), in order.
enum class Stage {
    selection,     ///< scene points given spin images
    matching,      ///< spin images compared, correspondences
    hypotheses,    ///< filtering, grouping, pose hypotheses
    verification,  ///< spreading ICP
    acceptance,    ///< the tests a verified pose must pass
    duplicates,    ///< duplicate and look-alike suppression
    turns,         ///< near-symmetric turns and rival poses
    polish,        ///< the final ICP
};

/// What became of a verified hypothesis: accepted, or the first test that
/// refused it.
enum class Fate {
    accepted,             ///< a detection
    few_matched,          ///< acceptance: matched fraction below the bar
    rms,                  ///< acceptance: RMS distance above the bar
    flat_support,         ///< acceptance: a flat match the plane goes on past
    few_correspondences,  ///< acceptance: too small a group
    below_plane,          ///< acceptance: sinks through a large scene plane
    free_space,           ///< acceptance: stands where the sensor saw through
    duplicate,            ///< duplicates: a better detection explains it
    ambiguous_turn,       ///< turns: its turn cannot be told (reported apart)
};

/// The names used in reports and JSON: "accepted", "few matched", "rms",
/// "flat support", "few correspondences", "below a plane", "free space",
/// "duplicate", "ambiguous turn".
std::string_view to_string(Fate fate);
/// "selection", "matching", ..., "polish".
std::string_view to_string(Stage stage);
/// The stage whose test gives the fate (acceptance for accepted).
Stage stage_of(Fate fate);

/// One recognized instance.
struct Detection {
    int model = 0;     ///< index into the recognizer's models
    std::string name;  ///< model name
    Eigen::Isometry3d model_to_scene = Eigen::Isometry3d::Identity();
    double score = 0;  ///< matched_fraction * (1 - rms / max rms), in [0, 1]
    double matched_fraction = 0;  ///< share of model vertices matched
    double rms_m = 0;             ///< RMS distance of the matched pairs, m
    double free_space_conflict = 0;  ///< FreeSpaceCount::conflict_fraction; 0 when not computed
    double support_thickness_m = 0;  ///< RMS spread of the matched vertices along their thinnest axis, m
    double flat_continuation = -1;   ///< FlatContinuation::share of a flat match; -1 = not computed
    int flat_enclosed = -1;          ///< FlatContinuation::enclosed; -1 = not computed
    double flat_free_space_conflict = -1;  ///< the flat test's free-space share; -1 = not computed
    double below_plane = -1;  ///< PlanePenetration::share, largest over the planes; -1 = not computed
    int correspondences = 0;  ///< size of the group it grew from
    int pass = 0;             ///< 0 = first pass, 1 = second pass
    double symmetric_turn_deg = 0;  ///< turn of a near-symmetry that replaced the verified pose; 0 = none
    /// How clearly the detailed surface prefers the pose to its nearest rival
    /// turn (paired z; below 0, a rival fits better); +inf when no turns were
    /// compared or every turn is an exact symmetry.
    double turn_margin_z = std::numeric_limits<double>::infinity();
    bool place_rival = false;  ///< the pose is another verified hypothesis's at this place
    /// PoseChoice::margin_z among the detection's and its place rivals; +inf
    /// when there were none.
    double place_margin_z = std::numeric_limits<double>::infinity();
    bool verified_pose_refuted = false;  ///< the pose as verified stood in seen free space while a turn did not
    /// Poses (model -> sensor) of the rival turns the detailed surface does not
    /// tell from this one (TurnParams::fit.alternative_z).
    std::vector<Eigen::Isometry3d> turn_alternatives;
};

/// One verified hypothesis and what became of it.
struct VerifiedHypothesis {
    Detection pose;  ///< the verified pose and its measures
    Fate fate = Fate::accepted;
};

/// Seconds spent per stage group.
struct RecognitionTiming {
    double spin = 0;    ///< selection and scene spin images
    double match = 0;   ///< similarity and correspondence selection
    double group = 0;   ///< filtering and grouping
    double verify = 0;  ///< verification, acceptance, duplicates, turns, polish
    double load = 0;    ///< models loaded on demand (a Recognizer with a ModelLoader)
};

/// What happened to one model.
struct ModelRecognitionStats {
    std::string name;
    int selected = 0;  ///< correspondences from the outlier selection
    int filtered = 0;  ///< left after the similarity and consistency filters
    int groups = 0;    ///< hypotheses verified
    double best_matched_fraction = 0;  ///< best verified hypothesis ...
    double best_rms_m = 0;             ///< ... and its RMS distance, m
    /// With RecognizeParams::keep_correspondences: the correspondences the
    /// outlier selection gave, and those left after filtering.
    std::vector<PointCorrespondence> selected_list, filtered_list;
};

/// Result of Recognizer::recognize().
struct RecognitionResult {
    std::vector<Detection> detections;  ///< best score first
    /// Objects found in place whose turn about a near-symmetry cannot be told
    /// (TurnParams::ambiguous_margin_z): the pose is model_to_scene or one of
    /// turn_alternatives. Best score first.
    std::vector<Detection> ambiguous;
    RecognitionTiming timing;
    int scene_points = 0;     ///< oriented points of the scene
    int sampled_points = 0;   ///< of those given spin images
    int correspondences = 0;  ///< after filtering, all models
    int hypotheses = 0;       ///< poses verified
    std::vector<ModelRecognitionStats> models;  ///< one per model, in order
    std::vector<VerifiedHypothesis> verified;   ///< every hypothesis verified
};

/// The same scene at a finer sampling than the one recognized (the range
/// image at full resolution when the scene was sub-sampled for speed), for
/// the tests that tell a detection's near-symmetric turns apart.
struct SceneDetail {
    Points3 points;           ///< sensor frame, m
    double resolution_m = 0;  ///< its mesh resolution, m
};

}  // namespace artisan
