#pragma once
/// \file
/// Object recognition with spin images (Johnson and Hebert, PAMI 1999; the
/// Artisan paper, section 4): random scene points get spin images made with
/// each model's own parameters, are compared with the model stacks, strong
/// matches become correspondences, which are filtered and grouped by geometric
/// consistency; each group gives a pose, verified by a spreading ICP; accepted
/// detections are freed of duplicates. libartisan knows no database: the
/// caller hands over the models (tools/ loads them from modeldb).
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/match/correspondences.h"
#include "artisan/match/group_correspondences.h"
#include "artisan/match/ring_correspondences.h"
#include "artisan/match/spin_similarity.h"
#include "artisan/mesh/oriented_points.h"
#include "artisan/pose/hypothesize_poses.h"
#include "artisan/pose/near_symmetries.h"
#include "artisan/pose/verify_pose.h"
#include "artisan/spin/spin_image_params.h"

namespace artisan {

/// One model as the recognizer needs it.
struct RecognitionModel {
    std::string name;
    OrientedPoints points;    ///< mesh vertices with normals, model frame, m
    Faces3 faces;             ///< the remeshed triangles (for spreading)
    SpinImageParams params;   ///< resolved parameters of `stack`
    SpinStack stack;          ///< spin image of each point, #P by w*w
    double resolution_m = 0;  ///< mesh resolution (median edge), m
    /// The detailed surface the model was remeshed from (the imported CAD
    /// mesh; model frame, m). Poses that spin images cannot tell apart (a
    /// model's near-symmetric turns) are compared against it. Empty = the
    /// remeshed mesh (`points`, `faces`).
    Points3 detail_vertices;
    Faces3 detail_faces;
    /// The model's near-symmetries when already known (Recognizer::
    /// near_symmetries() of an earlier Recognizer with the same model and
    /// parameters); unset = found by the Recognizer (about 0.1-0.5 s a model).
    std::optional<std::vector<NearSymmetry>> near_symmetries;
};

/// Parameters of Recognizer. Distances are in units of mesh resolution: the
/// larger of the model's and the scene's.
struct RecognizeParams {
    double scene_fraction = 0.1;  ///< share of scene points given spin images
    /// A second pass over the part of the scene that the first pass's
    /// accepted poses do not explain: the first pass's scene points there,
    /// and this share (0-1) of the other scene points there, are matched
    /// again (0 = no new points: the pass then runs only as the regroup,
    /// regroup_unexplained). At 0.1, as scene_fraction, an object the first
    /// pass missed gets about twice the points. Off by default for its time:
    /// over the evaluation's ten sets it found 10 objects more of 932 with
    /// the same false positives, 25 percent slower
    /// (docs/modules/recognition.md). Measured with models of revolution
    /// left out (second_pass_rings off, the default then); with them, which
    /// second_pass_rings now also lets into this pass, it is not measured.
    double second_pass_fraction = 0.0;
    /// Whether the second pass runs with second_pass_fraction 0 too, on the
    /// first pass's scene points that no accepted pose explains alone: their
    /// correspondences are grouped and verified again, with no new spin
    /// images. A model whose hypotheses all fell on an object found (a
    /// pump's on a flange's face, which its nozzle flange resembles) gets a
    /// try at what is left. About 0.1 s per scene with rings (0.03-0.04 s
    /// without); over the evaluation's ten sets, docs/modules/recognition.md
    /// ("Regrouping what is left").
    bool regroup_unexplained = true;
    /// At most this many hypotheses per model are verified in the second
    /// pass (max_hypotheses in the first).
    int second_pass_max_hypotheses = 12;
    /// Whether the second pass looks for models of revolution too. With
    /// the true flange explained, the regroup puts a flange's points on
    /// look-alikes (its hub along a standing cylinder, its disc flush with
    /// the floor), which the tighter below_plane_margin_resolutions refuses
    /// since session 14; over the evaluation's ten sets it then finds 3
    /// objects more with 3 false positives fewer
    /// (docs/modules/recognition.md, "Rings in the regroup, and the floor
    /// margin").
    bool second_pass_rings = true;
    /// A pose found in the second pass is accepted only when its group has
    /// at least this many correspondences (the first pass asks for 10, or 4
    /// with a large matched fraction). 0 = the first pass's bars alone.
    int second_pass_min_correspondences = 20;
    Seed seed = 1;    ///< seed of the scene point selection
    int threads = 0;  ///< 0 = all cores; results do not depend on it
    /// Scene points whose spin image has more than this share of its mass in
    /// the rows within one bin of beta = 0 lie on a plane and are not matched
    /// (their images fit every flat patch of every model); 1 = match all.
    double max_planar_mass = 0.9;
    SpinSimilarityParams similarity;
    CorrespondenceParams correspondence;
    GroupingParams grouping;
    HypothesisParams hypotheses;  ///< seeded consistent triples
    /// The same for a model of revolution (use_rings); independent of
    /// `hypotheses` (set both to change both). Its faces are flat annuli,
    /// which match the floor near objects better than the model's own image
    /// in the scene matches them: with the most similar 300 seeds, all of
    /// them were such floor points and every hypothesis lay on the floor
    /// (scene 69 of the evaluation: 219 of 219). So its seeds are spread over
    /// scene points (spread_seeds). For the other models spread seeds found
    /// no more objects on scenes 50-99 and 2 more look-alike false positives,
    /// so they keep the plain order. Spread seeds come in rounds (every
    /// scene point's best, then every one's second, ...), each most similar
    /// first, and a small flange's scene points come last in the first
    /// round: 300 seeds stopped short of them (scenes 207, 228 and 243: true
    /// correspondences first at 358-400 of about 490 in that round), so 600
    /// are tried (there, the whole first round and part of the second; a
    /// scene with more points than 600 in its first round still stops short).
    /// The hypothesizer returns up to max_hypotheses = 200 (most inliers
    /// first), and all of them are screened (below).
    HypothesisParams ring_hypotheses{
        .seeds = 600, .spread_seeds = true, .max_hypotheses = 200};
    /// Each ring hypothesis is screened (pose/screen_pose.h: posed model
    /// vertices against their nearest scene points at the verification's
    /// final distance and normal angle) and they are ranked: screens at least
    /// ring_screen_flat_resolutions thick first, then the flat ones, each
    /// most matched first. The first max_ring_hypotheses go on (and, like
    /// every model's, through the same-pose merge and max_hypotheses).
    int max_ring_hypotheses = 16;  ///< ring hypotheses verified per model
    /// At most this many model vertices screened: every k-th, k = ceil(#V /
    /// this) (the flange: 216 of 864); 0 = all.
    int ring_screen_vertices = 256;
    /// RMS spread of the screened matched vertices along their thinnest
    /// direction below which a screen is flat (resolutions; a flange's face
    /// on the floor: about 0.1).
    double ring_screen_flat_resolutions = 0.7;
    /// Verification gives up on a hypothesis after pass 2 when it matches
    /// less than half of abandon_reference_fraction, and after pass
    /// `late_abandon_pass` (1-based; 0 = never) when it matches less than
    /// `late_abandon_share` times abandon_reference_fraction. Both count the
    /// vertices reached by spreading from the seeds at that pass's distance,
    /// not the final all-vertex count, so a model of several shells can be
    /// given up early. Pass 4 at 0.8 gave the same detections on scenes 50-99
    /// with verification about 20 percent faster (relative to the
    /// simulation's time); pass 3 at 1.0 lost a vessel there.
    int late_abandon_pass = 4;
    double late_abandon_share = 0.8;  ///< of abandon_reference_fraction
    /// The matched fraction both abandonment thresholds are shares of (or
    /// min_matched_fraction when lower). It is the acceptance bar they were
    /// measured with, kept apart so that a higher min_matched_fraction does
    /// not also give up hypotheses earlier
    /// (at 0.13 with the bars tied, scene 53 lost its vessel, found again
    /// with them apart).
    double abandon_reference_fraction = 0.11;
    VerifyParams verify;
    /// Acceptance. The thresholds come from the measures of every verified
    /// hypothesis, true and false, on the evaluation's scenes 50-149
    /// (benchmarks/recognition_eval --first 50), and the rules were compared
    /// on scenes 50-99; the README's table is measured on scenes 0-49, which
    /// took no part in the choice.
    ///
    /// Accept when at least this fraction of the model's vertices is matched
    /// (one view hides 64-75 percent of a sample model, so 0.11 is about 60
    /// percent of what one view can show; true detections: 5th percentile
    /// 0.13) ...
    double min_matched_fraction = 0.11;
    /// ... and the matched pairs' RMS distance is below this (resolutions).
    double max_rms_resolutions = 0.75;
    /// ... and its hypothesis gathered at least this many correspondences
    /// (a true instance gathers many more than a part that only looks alike)
    /// ...
    int min_correspondences = 10;
    /// ... or, fewer but at least `small_group_correspondences`, when the
    /// match is large: a matched fraction of at least
    /// `small_group_min_matched_fraction`. A model with a symmetry of
    /// revolution (a flange, a pipe) gathers few correspondences: its spin
    /// images repeat around the axis, so one scene point's correspondences
    /// spread over the ring and few agree with each other.
    int small_group_correspondences = 4;
    double small_group_min_matched_fraction = 0.18;
    /// A hypothesis refused only for its few correspondences replaces an
    /// accepted detection of the same model at the same place (centroids
    /// within duplicate_distance_fraction) when it matches at least this
    /// many times as much of the model; 0 = off.
    double better_pose_fraction = 1.2;
    /// ... and its matched model vertices are not flat: the RMS spread along
    /// their thinnest direction is at least this (resolutions; true
    /// detections: 5th percentile 1.7) ...
    double min_support_thickness_resolutions = 1.4;
    /// ... or, when they are flat (a flange seen face on, or its face matched
    /// on the floor or a box top with its body sunk behind it), the flat
    /// surface ends where the model does (pose/flat_continuation.h). Counted
    /// are the scene points within flat_continuation_radius model radii (half
    /// bounding-box diagonals) of its centroid, within
    /// flat_plane_tolerance_resolutions of the matched vertices' plane and
    /// with normals within flat_normal_deg of its normal (either sign). At
    /// least 3 of them lie on the model (the face itself); a share of at most
    /// max_flat_continuation (0-1) are farther than the verification's final
    /// distance from every model vertex (the floor goes on past the rim); at
    /// most max_flat_enclosed of those lie in a hole of the matched face (a
    /// box top fills a flange's bore); and the free-space conflict
    /// (FreeSpaceCount::conflict_fraction: of the sensor-facing vertices with
    /// a scene point on their ray, the share in seen free space) at a margin
    /// of flat_free_space_margin_resolutions is at most
    /// max_flat_free_space_conflict (nothing of the model stands in front of
    /// a face seen face on). Set on scenes 200-249 and checked on 50-99: true
    /// face-on flanges read share 0.0, 0 enclosed and conflict 0.024-0.034
    /// with free_space_along_plane (0.034-0.049 without; scenes 207 and 210
    /// read 0.088 and 0.086, their neck beside the bore). Cast into the model
    /// (free_space_cast_model, the default) they read 0.000-0.002 (scenes 3,
    /// 7, 451, 459, 466), and 207 and 210 pass. A negative
    /// max_flat_continuation refuses every flat match.
    double max_flat_continuation = 0.3;               ///< share, 0-1
    double flat_continuation_radius = 1.5;            ///< model radii
    double flat_plane_tolerance_resolutions = 0.5;    ///< resolutions
    double flat_normal_deg = 30.0;                    ///< degrees
    int max_flat_enclosed = 2;                        ///< scene points
    double max_flat_free_space_conflict = 0.05;       ///< share, 0-1
    double flat_free_space_margin_resolutions = 1.0;  ///< resolutions
    /// ... and of its sensor-facing vertices that have a scene point on their
    /// ray, at most this fraction lie in front of scene surface the sensor saw
    /// through them (behind / (agree + behind), pose/free_space.h; true
    /// detections: 95th percentile 0.06); 1 = off.
    double max_free_space_conflict = 0.08;
    /// Margin of the free-space test, resolutions.
    double free_space_margin_resolutions = 3.0;
    /// The free-space tests (this one, and the face-on one when
    /// free_space_cast_model is 0) compare each
    /// scene point's range with where its ray meets the vertex's tangent
    /// plane (SensorView::check), not with the vertex's own range, which on
    /// a surface seen obliquely differs by up to 1.5 resolutions times the
    /// tangent of the incidence angle. Measured on the five evaluation sets:
    /// 3 objects more found (scenes 16, 230, 284), the same false positives.
    bool free_space_along_plane = true;
    /// Scene rays compared per vertex in the free-space tests
    /// (SensorView::check): a vertex is in seen free space only when all
    /// of them are behind it. 3 found 5 objects more on the five sets
    /// (scene 210's face-on flange among them, its neck's 6.5 mm wall beside
    /// the bore), but 3 false flanges more (their conflict fell from
    /// 0.085-0.135 to 0.045-0.079), so 1 stays.
    int free_space_rays = 1;
    /// 0: the free-space tests compare scene ranges with the vertex (or its
    /// tangent plane, above). 1: with where the scene point's ray first
    /// meets the posed model's triangles (SensorView::check with faces; this
    /// overrides free_space_along_plane), and a ray that misses the model is
    /// not counted; for the face-on test only. 2: for both tests. The turn
    /// test (turn_free_space_slack) always casts. With 1, scenes 207 and
    /// 210's face-on flanges pass (their neck beside the bore, above).
    int free_space_cast_model = 1;
    /// ... and at most this share of its vertices lie more than
    /// below_plane_margin_resolutions behind a large plane of the scene (a
    /// floor, a wall; pose/scene_planes.h) that the sensor saw around it:
    /// nothing sinks through a floor, though all of it under the floor is
    /// hidden from the free-space test. The planes are the scene's largest,
    /// a floor or a wall: at most max_scene_planes, each with at least
    /// min_scene_plane_share of the scene's points within
    /// plane_tolerance_resolutions of it (a box top at 6 percent, with a
    /// valve's handwheel in its plane, refused the valve standing beside the
    /// box in scene 96). 1 = off. The margin is 1.5 resolutions (3 before
    /// session 14): a flange posed with its disc flush in the floor and its
    /// hub along a standing cylinder sinks its disc 24 mm, under 3
    /// resolutions of a 10 mm scan; of the 5033 verified hypotheses within
    /// 10 degrees and 2 cm of an object over the evaluation's ten sets, none
    /// has a vertex 1.5 resolutions under a plane.
    double max_below_plane = 0.02;                ///< share, 0-1
    double below_plane_margin_resolutions = 1.5;  ///< resolutions
    double plane_tolerance_resolutions = 1.0;     ///< scene resolutions
    int max_scene_planes = 2;
    double min_scene_plane_share = 0.2;  ///< share, 0-1
    /// Two detections of one model are duplicates when their centroids are
    /// closer than this fraction of the model's diameter; the better stays.
    double duplicate_distance_fraction = 0.25;
    /// A detection sharing more than this fraction of its matched scene
    /// points with a better one (of any model) is dropped.
    double max_shared_fraction = 0.3;
    /// ... or more than that fraction of whose matched scene points lie
    /// within this distance (resolutions) of a better detection's posed
    /// model surface (the better one explains them: a look-alike part).
    double explained_distance_resolutions = 1.5;
    /// After that, each kept detection is checked against every other kept
    /// one (not in order): when more than this fraction of its matched scene
    /// points lie on another model's detection, while less than
    /// max_shared_fraction of that one's lie on it, it is a look-alike part
    /// of it and is dropped; 1 = off.
    double max_contained_fraction = 0.6;
    /// At most this many correspondences per model are grouped (the most
    /// similar; grouping is quadratic in their number).
    int max_grouped = 400;
    /// At most this many correspondences per model enter the consistency
    /// filter: every scene point's most similar first, then its second, ...
    int max_filtered = 1500;
    /// A group's pose explains a correspondence when it maps the model point
    /// within this distance of the scene point (resolutions); groups are
    /// ranked by how many they explain ...
    double inlier_resolutions = 2.0;
    /// ... and at most this many per model are verified.
    int max_hypotheses = 24;
    /// All-vertex ICP passes that polish each detection's pose at the end
    /// (the verification of many hypotheses stops early). More passes slide
    /// models with a symmetry of revolution about their axis: 6 measured
    /// worse than 2 (60.4 against 61.5 percent recognized, 0.22 against 0.20
    /// false positives per scene; measured on scenes 0-49, the only choice
    /// made on them). 0 = no polish.
    int polish_iterations = 2;
    /// Each detection is compared with its near-symmetric turns
    /// (pose/near_symmetries.h: a fan turned by a blade pitch, a flange by
    /// any angle) against the model's detailed surface, and the turn that
    /// lies under the most scene points replaces it (pose/surface_fit.h),
    /// before the polish.
    bool resolve_near_symmetries = true;
    NearSymmetryParams symmetry;  ///< found when the Recognizer is made
    /// A model has a symmetry of revolution when at least this share of the
    /// turns tried about one axis are near-symmetries; its correspondences
    /// are then filtered and grouped along rings
    /// (match/ring_correspondences.h, pose/hypothesize_ring_poses.h). Needs
    /// resolve_near_symmetries (which finds the turns).
    bool use_rings = true;
    double ring_min_turn_share = 0.9;
    /// The defaults of the turn test below (spacing, fit points, matched
    /// share) assume the turns are compared on a full-resolution scan: the
    /// scene itself, or a SceneDetail when the scene is sub-sampled. On a
    /// sub-sampled scene without one, the CAD mesh with 6000 points flipped
    /// the flange's turn (docs/modules/recognition.md).
    ///
    /// Spacing of the detailed surface's samples (model resolutions): 0.1
    /// puts the fan's (27 mm resolution) 2.7 mm apart, finer than the
    /// 2.9 mm fit tolerance on a full-resolution scan at its 5.8 mm (below).
    double detail_spacing_resolutions = 0.1;
    /// surface_fit() tolerance: this many scene resolutions, at least the
    /// sample spacing.
    double symmetry_fit_tolerance_resolutions = 0.5;
    /// At most this many scene points (of those within the model's bounding
    /// sphere, evenly spread) are compared; with more turns than
    /// `symmetry_finalists`, all are first compared on a fifth of them, and
    /// the best finalists on all. 6000 is the density 1500 gave on a scan
    /// sub-sampled by 2, on one at full resolution (SceneDetail). Together
    /// with the CAD mesh as the detailed surface, the turns compared on the
    /// full-resolution scan, the 0.1 spacing above and
    /// turn_min_matched_share 0.8, over the evaluation's ten sets: 605
    /// against 572 of 932 objects, 143 against 139 of 157 in the 50-70 bin,
    /// 27 against 32 false positives, 20 against 50 ambiguous
    /// (docs/modules/recognition.md). Each alone, in earlier sessions, gained
    /// no more than it lost.
    int symmetry_fit_points = 6000;
    int symmetry_finalists = 6;
    /// A turn must fit better by this paired z (pose/surface_fit.h) to
    /// replace the pose. 0: the best-fitting turn wins. It was 2 until
    /// session 12; over the evaluation's ten sets the turn that fits best was
    /// right more often than the pose as verified (docs/modules/recognition.md,
    /// "Ambiguous turns").
    double symmetry_min_z = 0.0;
    /// The rival turns a detection does not beat by this paired z are its
    /// turn_alternatives (where a fan's blades may be instead).
    double turn_alternative_z = 2.0;
    /// The same for a model of revolution (use_rings): its hypotheses leave
    /// the pose about the axis to this test, so the accepted turn has no
    /// evidence of its own to defend (0: the best-fitting turn wins when it
    /// fits better at all, z > 0).
    double ring_symmetry_min_z = 0.0;
    /// A detection (of a model that is not a ring) whose turn_margin_z is
    /// below this is ambiguous: a distinct near-symmetric turn, one that is
    /// not the same shape (NearSymmetry::exact), fits the detailed surface
    /// better, so the evidence does not pick the pose reported. That is so
    /// when the better turn did not win by symmetry_min_z, and when it won
    /// but its polished pose matched fewer vertices and was dropped. With
    /// the best-fitting turn winning (symmetry_min_z 0), the margin is at
    /// least 0, and below this the fit cannot tell the pose from a rival. It
    /// goes to RecognitionResult::ambiguous instead of the detections (a fan
    /// seen where its struts and bolt holes do not show). 0 = only when a
    /// rival fits better; -inf = never (every detection is reported as one).
    /// A ring's turn about its axis is left to the best fit
    /// (ring_symmetry_min_z).
    double ambiguous_turn_margin_z = 0.25;
    /// A turn that replaced the pose is kept when its polished pose matches
    /// at least this share of the vertices the accepted pose matched;
    /// otherwise the pose as accepted stays. The accepted pose is the best
    /// of the verification's ICP over the remeshed model, which cannot tell
    /// the turns apart, so the right turn may match a little less of it (the
    /// fan of scene 360: turned by 72 degrees and right at 0.8, dropped at
    /// 1). For rings too (their turn is left to the fit). In [0, 1].
    double turn_min_matched_share = 0.8;
    /// Before the detailed surface compares a detection's near-symmetric
    /// turns, the pose and each turn are put to the free-space test cast into
    /// the model (SensorView::check with its triangles, at
    /// free_space_margin_resolutions), and those whose conflict share exceeds
    /// turn_free_space_ratio times another's plus turn_free_space_slack,
    /// where that other is not the same pose (SymmetricTurnParams::
    /// same_pose_deg; an exact twin differs only by the remesh), are ruled
    /// out (best_symmetric_turn's
    /// `refuted`): neither chosen nor rivals. Not for rings. A fan turned
    /// off its blade pitch puts blades across the gaps between them. A
    /// negative slack = off.
    double turn_free_space_slack = 0.004;  ///< share, 0-1
    double turn_free_space_ratio = 2.0;
    /// A hypothesis of a model of revolution (a flange) that passed the
    /// acceptance tests above is refused when more than max_hull_intruding
    /// scene points lie inside its hull of revolution (pose/hull_intrusion.h),
    /// by at least hull_margin_resolutions, and farther than
    /// hull_surface_distance_resolutions from its detailed surface: another
    /// surface passes through the space it claims (a flange posed on a
    /// standing cylinder's top fills its bore with the top). Needs
    /// resolve_near_symmetries and use_rings (the hull is that of the ring
    /// axis found, about the detailed surface). A negative max = off.
    int max_hull_intruding = 5;
    double hull_margin_resolutions = 1.0;
    double hull_surface_distance_resolutions = 2.0;
    /// Other poses of each detection's object: up to this many verified
    /// hypotheses of its model at its place (centroid within
    /// duplicate_distance_fraction of model sizes) that were accepted and
    /// lost as duplicates, or were refused for flat support (their
    /// correspondence count is not asked again) or only for few
    /// correspondences, and that match at least turn_min_matched_share of
    /// what it matched, most matched first (those not put to the plane,
    /// free-space and hull tests are put to them here, and must pass). Before
    /// its near-symmetric turns are compared, the pose that fits the detailed
    /// surface best among the detection's and these (surface_fit.h
    /// best_fitting_pose(), at symmetry_min_z) replaces it. Duplicate
    /// suppression keeps the pose that explains the most scene points on the
    /// remeshed model, which cannot tell a vessel from itself turned by 90
    /// degrees about its legs, or a flange's faces apart when it is seen face
    /// on (best_fitting_pose() at ring_symmetry_min_z for a ring). A winning
    /// rival is polished turned, then unturned, and when neither matches
    /// enough the accepted pose is compared and polished as without rivals.
    /// Needs resolve_near_symmetries. 0 = off.
    int place_rivals = 4;
    /// Keep each model's correspondence lists in the result (for reports and
    /// tuning: which of them are true is known only to an evaluation).
    bool keep_correspondences = false;
};

/// One recognized instance.
struct Detection {
    int model = 0;     ///< index into the recognizer's models
    std::string name;  ///< model name
    Eigen::Isometry3d model_to_scene = Eigen::Isometry3d::Identity();
    double score = 0;  ///< matched_fraction * (1 - rms / max rms), in [0, 1]
    double matched_fraction = 0;
    double rms_m = 0;
    double free_space_conflict = 0;  ///< FreeSpaceCount::conflict_fraction
    /// RMS spread of the matched model vertices along their thinnest
    /// direction, m (0 = flat)
    double support_thickness_m = 0;
    /// FlatContinuation::share of the plane of a flat match; -1 when not
    /// computed (not flat, or refused before: few matched, RMS)
    double flat_continuation = -1;
    int flat_enclosed = -1;  ///< FlatContinuation::enclosed; -1 as above
    /// Free-space conflict at flat_free_space_margin_resolutions, computed
    /// for flat matches that pass the other flat tests; else -1
    double flat_free_space_conflict = -1;
    /// PlanePenetration::share, the largest over the scene's planes; -1
    /// when not computed (refused before: few matched, RMS, flat support;
    /// or the test off, or no plane found)
    double below_plane = -1;
    /// HullIntrusion of a model of revolution (max_hull_intruding); -1 when
    /// not computed (not a ring, or refused before)
    int hull_inside = -1;
    int hull_intruding = -1;
    int correspondences = 0;  ///< size of the group it grew from
    /// Turn (degrees) of a near-symmetry that replaced the verified pose
    /// because the detailed surface fits it better; 0 = none.
    double symmetric_turn_deg = 0;
    /// SymmetricTurn::margin_z of the pose chosen among its near-symmetric
    /// turns: how clearly the detailed surface prefers it to its nearest
    /// rival turn (paired z; near 0 = the turns cannot be told apart; below
    /// 0, a rival fits better). +inf when the model has no near-symmetries,
    /// when they were not compared, or when every turn compared is an exact
    /// symmetry (the valve's half turn).
    double turn_margin_z = std::numeric_limits<double>::infinity();
    /// Whether the pose is that of another verified hypothesis at the
    /// detection's place, which the detailed surface fits better
    /// (RecognizeParams::place_rivals); its measures stay those it was
    /// accepted with.
    bool place_rival = false;
    /// PoseChoice::margin_z of the pose chosen among the detection's and its
    /// place rivals: how clearly the detailed surface prefers it to the
    /// others; +inf when there were none. When a winning rival gave way to
    /// the accepted pose (place_rival false), still the winner's margin.
    double place_margin_z = std::numeric_limits<double>::infinity();
    /// Whether the pose as verified stood in seen free space while one of
    /// its turns did not (turn_free_space_slack): a turn then replaced it,
    /// and the detection is ambiguous unless that turn beats its rivals by
    /// symmetry_min_z and by ambiguous_turn_margin_z.
    bool verified_pose_refuted = false;
    /// The poses (model -> sensor) of the rival turns the detailed surface
    /// does not tell from this one by turn_alternative_z: where a fan's blades
    /// may be instead. Empty when there are none.
    std::vector<Eigen::Isometry3d> turn_alternatives;
};

/// One verified hypothesis and what became of it (for reports and tuning).
struct VerifiedHypothesis {
    Detection pose;  ///< the verified pose and its measures
    /// "accepted", "duplicate", "few matched", "few correspondences", "rms",
    /// "flat support", "below a plane", "free space", "hull intrusion",
    /// "ambiguous turn"
    /// (accepted, then reported in RecognitionResult::ambiguous)
    std::string fate;
};

/// Seconds spent per stage.
struct RecognitionTiming {
    double spin = 0;    ///< scene point selection and scene spin images
    double match = 0;   ///< similarity and correspondence selection
    double group = 0;   ///< filtering and grouping
    double verify = 0;  ///< pose, ICP verification, acceptance
};

/// What happened to one model (for reports and tuning).
struct ModelRecognitionStats {
    std::string name;
    int selected = 0;  ///< correspondences from the outlier selection
    int filtered = 0;  ///< left after the similarity and consistency filters
    int groups = 0;    ///< groups verified
    double best_matched_fraction = 0;  ///< best verified hypothesis ...
    double best_rms_m = 0;             ///< ... and its RMS distance
    /// With RecognizeParams::keep_correspondences: the correspondences the
    /// outlier selection gave, and those left after filtering.
    std::vector<PointCorrespondence> selected_list, filtered_list;
};

/// Result of Recognizer::recognize().
struct RecognitionResult {
    std::vector<Detection> detections;  ///< best score first
    /// Models found in place whose turn about a near-symmetry cannot be
    /// told (RecognizeParams::ambiguous_turn_margin_z): the pose is
    /// model_to_scene or one of turn_alternatives. Not among the detections;
    /// best score first.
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
/// the tests that tell a detection's near-symmetric turns apart: a fan's
/// struts and bolt holes, a few millimetres across, show only at the
/// sensor's own resolution.
struct SceneDetail {
    Points3 points;           ///< sensor frame, m
    double resolution_m = 0;  ///< its mesh resolution, m
};

/// Holds the models (and what is derived from them: adjacency, padded
/// stacks) for repeated recognition.
class Recognizer {
public:
    /// \throws InputError naming the model when it is empty, its stack does
    /// not match its points or parameters, or its faces are out of range
    Recognizer(std::vector<RecognitionModel> models,
               const RecognizeParams& params = {});
    ~Recognizer();
    Recognizer(Recognizer&&) noexcept;
    Recognizer& operator=(Recognizer&&) noexcept;

    const std::vector<RecognitionModel>& models() const;
    const RecognizeParams& params() const;
    /// The near-symmetries found for model k (empty when
    /// resolve_near_symmetries is off or it has none).
    const std::vector<NearSymmetry>& near_symmetries(std::size_t k) const;
    /// Model k's axis of revolution, when it has one (use_rings).
    const std::optional<RevolutionAxis>& revolution_axis(std::size_t k) const;

    /// Recognizes the models in a scene: its oriented points (sensor frame, m,
    /// normals towards the sensor) and mesh resolution. With `detail`, the
    /// near-symmetric turns of each detection (RecognizeParams::
    /// resolve_near_symmetries) are compared on it, surface fit and free
    /// space, rather than on `scene`.
    /// \throws InputError when the scene has fewer than 10 points or the
    ///         resolution is not positive, or `detail` has fewer than 10
    ///         points, a point that is not finite, or a resolution that is
    ///         not positive
    RecognitionResult recognize(const OrientedPoints& scene,
                                double scene_resolution_m,
                                const SceneDetail* detail = nullptr) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan
