#pragma once
/// \file
/// Parameters of Recognizer, one struct per stage of the pipeline
/// (docs/modules/recognition.md describes each stage and why its defaults
/// are what they are). Lengths called `..._resolutions` are in units of mesh
/// resolution: the larger of the model's and the scene's. Stages reuse the
/// parameter structs of the functions they call (VerifyParams,
/// HypothesisParams, SymmetricTurnParams, ...), with the recognizer's own
/// defaults set here.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "artisan/core/types.h"
#include "artisan/match/correspondences.h"
#include "artisan/match/group_correspondences.h"
#include "artisan/match/spin_similarity.h"
#include "artisan/pose/hypothesize_poses.h"
#include "artisan/pose/near_symmetries.h"
#include "artisan/pose/surface_fit.h"
#include "artisan/pose/verify_pose.h"

namespace artisan {

/// The scene's normals at the models' scale (stage "scene normals"): a model
/// vertex's normal is a plane fit to its one-ring, about one model
/// resolution across; on a finer scan the scene's own one-ring is smaller,
/// so its normals see finer detail and more noise than the models'.
struct SceneNormalParams {
    /// Each scene normal refitted to the scene points within this many of the
    /// models' median resolution, on a scene finer than that; 0 = keep the
    /// scene's normals.
    double radius_model_resolutions = 1.0;
};

/// Which scene points get spin images (stage "selection").
struct SelectionParams {
    /// Share of scene points given spin images, (0, 1], counted at the
    /// models' resolution: on a scene finer than the models' median
    /// resolution the count is scene_fraction times the points the scene
    /// would have at that resolution (N (scene res / model res)^2), so a
    /// finer scan gives more accurate images, not more of them.
    double scene_fraction = 0.1;
    bool at_model_resolution = true;  ///< count as above; false = scene_fraction of the scene's own points
    double max_planar_mass = 0.9;  ///< images with more mass than this share near beta = 0 are planar, not matched; 1 = match all
};

/// Spin-image comparison and correspondence selection (stage "matching").
struct MatchingParams {
    SpinSimilarityParams similarity;      ///< similarity measure C
    CorrespondenceParams correspondence;  ///< outlier selection and consistency filter
    /// With a library index and models loaded on demand (Recognizer with a
    /// ModelLoader): a model is loaded, and its correspondences used, only
    /// when at least this many of a pass's scene points match it ...
    int index_min_scene_points = 4;
    /// ... and it is among this many models matched by the most scene
    /// points of the pass (0 = no cap).
    int index_max_models = 0;
};

/// Correspondences to pose hypotheses, per model (stage "hypotheses").
struct HypothesesParams {
    int max_filtered = 1500;          ///< correspondences entering the consistency filter, per model
    int max_grouped = 400;            ///< most similar correspondences given to greedy grouping
    GroupingParams grouping;          ///< greedy grouping (Johnson and Hebert)
    double inlier_resolutions = 2.0;  ///< a group's pose explains a correspondence within this
    HypothesisParams triples;         ///< seeded consistent triples
    /// Seeded triples along rings, for models of revolution.
    HypothesisParams ring_triples{
        .seeds = 600, .spread_seeds = true, .max_hypotheses = 200};
    int max_ring_hypotheses = 16;                ///< ring hypotheses kept after the screen, per model
    int ring_screen_vertices = 256;              ///< model vertices screened per ring hypothesis; 0 = all
    double ring_screen_flat_resolutions = 0.7;   ///< a screen thinner than this is flat (ranked last)
    int max_hypotheses = 24;                     ///< hypotheses verified per model (first pass)
    /// At most this many hypotheses of all models together are verified per
    /// pass: those whose screen (pose/screen_pose.h, ring_screen_vertices
    /// vertices) matches the most vertices; 0 = all. For a large library,
    /// where most models gather a few chance hypotheses and verification
    /// costs a few milliseconds each.
    int max_verified = 0;
};

/// A second pass over what the first pass's detections leave unexplained.
struct SecondPassParams {
    bool regroup_unexplained = true;  ///< regroup the first pass's unexplained points (no new images)
    double fraction = 0.0;            ///< share (0-1) of the other unexplained points given new images
    int max_hypotheses = 12;          ///< hypotheses verified per model in this pass
    bool rings = true;                ///< whether models of revolution are looked for again
    int min_correspondences = 20;     ///< a pose of this pass needs a group this large; 0 = first-pass bars
};

/// Spreading ICP of every hypothesis (stage "verification"). The
/// abandonment fractions must stay at or below the acceptance bar
/// (AcceptanceParams::min_matched_fraction).
struct VerificationParams {
    VerifyParams icp{.abandon_below_fraction = 0.5 * 0.11,
                     .late_abandon_pass = 4,
                     .late_abandon_below_fraction = 0.8 * 0.11};
};

/// The flat-support test: a match on one flat face fixes no pose unless the
/// flat surface ends where the model does (pose/flat_continuation.h).
struct FlatSupportParams {
    double min_thickness_resolutions = 1.4;   ///< matched vertices thinner than this are flat
    double max_continuation = 0.1;            ///< share (0-1) of plane points off the model; < 0 refuses every flat match
    double radius = 1.5;                      ///< plane points counted within this many model radii
    double plane_tolerance_resolutions = 0.5; ///< ... within this of the matched face's plane
    double normal_deg = 30.0;                 ///< ... with normals within this, degrees
    int max_enclosed = 2;                     ///< plane points allowed in a hole of the face
    double max_free_space_conflict = 0.05;    ///< share (0-1) of sensor-facing vertices in seen free space
    double free_space_margin_resolutions = 1.0;  ///< margin of that free-space test
};

/// The free-space test (pose/free_space.h).
struct FreeSpaceParams {
    double max_conflict = 0.08;         ///< share (0-1) of sensor-facing vertices in seen free space; 1 = off
    double margin_resolutions = 3.0;    ///< a vertex conflicts when the scene lies this far behind it
    bool along_plane = true;            ///< compare with the ray's meeting point on the vertex's tangent plane
    /// Scene rays compared per vertex (all must be behind it); 0 = those in
    /// the vertex's cell: pi/4 (model resolution / scene resolution)^2,
    /// at least 1 (a vertex of a coarser model stands for that much surface).
    int rays = 0;
    int cast_model = 1;                 ///< cast scene rays into the posed mesh: 0 never, 1 flat test, 2 both tests
};

/// Nothing sinks through the scene's large planes (pose/scene_planes.h).
struct BelowPlaneParams {
    double max_share = 0.02;               ///< share (0-1) of vertices behind a plane; 1 = off
    double margin_resolutions = 1.5;       ///< a vertex is behind when farther than this
    double tolerance_resolutions = 1.0;    ///< plane inliers lie within this (scene resolutions)
    int max_planes = 2;                    ///< largest planes of the scene considered
    double min_share = 0.2;                ///< a plane needs this share (0-1) of the scene's points
};

/// Which verified hypotheses become detections (stage "acceptance"); the
/// tests run in this order and the first failed is the hypothesis's fate.
struct AcceptanceParams {
    double min_matched_fraction = 0.11;      ///< share (0-1) of model vertices matched
    double max_rms_resolutions = 0.75;       ///< RMS distance of the matched pairs
    int min_correspondences = 10;            ///< correspondences in the hypothesis's group ...
    int small_group_correspondences = 4;     ///< ... or this many, when the match is large:
    double small_group_min_matched_fraction = 0.18;  ///< matched share (0-1) of a large match
    FlatSupportParams flat;
    BelowPlaneParams below_plane;
    FreeSpaceParams free_space;
};

/// Duplicate suppression among accepted detections (stage "duplicates").
struct DuplicateParams {
    double distance_fraction = 0.25;         ///< same model, centroids closer than this share of its diameter
    double max_shared_fraction = 0.3;        ///< share (0-1) of scene points explained by a better detection
    double explained_distance_resolutions = 1.5;  ///< a posed surface explains points within this
    double max_contained_fraction = 0.6;     ///< share (0-1) on another detection that makes a look-alike part; 1 = off
    double better_pose_fraction = 1.2;       ///< a pose refused for few correspondences replaces one matching this many times less; 0 = off
};

/// Near-symmetric turns, place rivals and ambiguity (stage "turns").
struct TurnParams {
    bool resolve_near_symmetries = true;     ///< compare each detection's turns on the detailed surface
    NearSymmetryParams symmetry;             ///< near-symmetries, found when the Recognizer is made
    bool use_rings = true;                   ///< models of revolution are matched along rings
    double ring_min_turn_share = 0.9;        ///< share (0-1) of turns about one axis that makes a ring
    double detail_spacing_resolutions = 0.1; ///< spacing of the detailed surface's samples (model resolutions)
    double fit_tolerance_resolutions = 0.5;  ///< surface_fit tolerance (scene resolutions, at least the spacing)
    /// Turn comparison (best_symmetric_turn); same_pose_deg should equal
    /// symmetry.min_turn_deg.
    SymmetricTurnParams fit{.min_z = 0.0, .fit_points = 6000, .finalists = 6,
                            .same_pose_deg = 10.0, .alternative_z = 2.0};
    double ring_min_z = 0.0;                 ///< fit.min_z for models of revolution, paired z
    double ambiguous_margin_z = 0.25;        ///< a detection whose turn margin is below this is ambiguous, paired z
    double min_matched_share = 0.8;          ///< share (0-1) a turned or rival pose's polish must match
    double free_space_slack = 0.004;         ///< share (0-1): turns in seen free space beyond others' are ruled out; < 0 = off
    double free_space_ratio = 2.0;           ///< ... beyond this many times another's conflict plus the slack
    int place_rivals = 4;                    ///< other verified poses of a detection's object compared with it; 0 = off
};

/// The final ICP of each detection (stage "polish").
struct PolishParams {
    int iterations = 2;  ///< all-vertex ICP passes; 0 = no polish
};

/// Parameters of Recognizer.
struct RecognizeParams {
    Seed seed = 1;    ///< seed of the scene point selection and sampling
    int threads = 0;  ///< 0 = all cores; results do not depend on it
    bool keep_correspondences = false;  ///< keep each model's correspondence lists in the result
    SceneNormalParams scene_normals;
    SelectionParams selection;
    MatchingParams matching;
    HypothesesParams hypotheses;
    SecondPassParams second_pass;
    VerificationParams verification;
    AcceptanceParams acceptance;
    DuplicateParams duplicates;
    TurnParams turns;
    PolishParams polish;
};

/// \throws InputError naming the first field (as `acceptance.min_matched_fraction`)
///         whose value is out of its range
void validate(const RecognizeParams& params);

/// Sets a numeric field by its dotted path ("acceptance.min_matched_fraction";
/// booleans take 0 or 1, integers are rounded), for tuning runs and `--set`.
/// \throws InputError naming the field when there is no such field
void set_field(RecognizeParams& params, std::string_view name, double value);

/// Every field that set_field() knows, with its value, in declaration order.
std::vector<std::pair<std::string, double>> fields(const RecognizeParams& params);

}  // namespace artisan
