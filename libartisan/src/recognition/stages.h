#pragma once
// The stages of Recognizer::recognize() and what they hand each other
// (private to src/recognition/). One stage per file:
//   prepare_models.cpp   what the Recognizer derives from each model
//   scene_context.cpp    the scene's tree, rays and large planes
//   select_points.cpp    the scene points of each pass
//   match_points.cpp     scene spin images, similarities, correspondences
//   hypothesize.cpp      filtering, grouping, pose hypotheses
//   verify_hypotheses.cpp  spreading ICP
//   accept.cpp           the acceptance tests and each hypothesis's fate
//   duplicates.cpp       better poses, duplicates, look-alike parts
//   place_rivals.cpp     other verified poses of each detection's object
//   turns.cpp            near-symmetric turns on the detailed surface
//   polish.cpp           the final ICP, and which detections are ambiguous
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "artisan/match/correspondences.h"
#include "artisan/match/ring_correspondences.h"
#include "artisan/mesh/vertex_adjacency.h"
#include "artisan/pose/free_space.h"
#include "artisan/pose/near_symmetries.h"
#include "artisan/pose/scene_planes.h"
#include "artisan/pose/verify_pose.h"
#include "artisan/recognition/recognize.h"
#include "artisan/search/kd_tree.h"

namespace artisan::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A model's points under a pose.
Points3 posed_points(const Points3& points, const Eigen::Isometry3d& T);

/// Whether a posed model surface explains scene point `p`: a point of it
/// lies closer than `tol`.
bool explains(const KdTree& surface, const Eigen::Vector3d& p, double tol);

/// What the Recognizer derives from one model when it is made.
struct ModelData {
    bool loaded = true;  ///< false: a header the loader has not loaded yet
    VertexAdjacency adjacency;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double diameter = 0;  ///< bounding-box diagonal, m
    double radius = 0;    ///< largest vertex distance from the centroid, m
    std::string key;      ///< params_key of its stack
    /// Dense samples of the detailed surface (model frame) and their tree;
    /// only with resolve_near_symmetries.
    std::unique_ptr<KdTree> detail;
    /// The near-symmetries were given: the samples are made when a
    /// detection of the model first needs them (Library::complete).
    bool detail_pending = false;
    double detail_spacing = 0;  ///< m
    Eigen::Vector3d detail_centre = Eigen::Vector3d::Zero();
    double detail_radius = 0;  ///< largest sample distance from the centre, m
    std::vector<NearSymmetry> symmetries;
    /// Set when the model has a symmetry of revolution: its correspondences
    /// are grouped along rings (pose/hypothesize_ring_poses.h).
    std::optional<RevolutionAxis> ring;
    std::unique_ptr<KdTree> vertex_tree;  ///< of the model points
    std::vector<RingPoint> rings;         ///< ring_points() (rings only)
};

struct MatchState;

/// The models and what is derived from them.
struct Library {
    const std::vector<RecognitionModel>& models;
    const std::vector<ModelData>& data;
    /// Matching through a library index instead of the models' stacks.
    const CorrespondenceSource* source = nullptr;
    /// Loads the given headers (null when every model is loaded).
    std::function<void(const std::vector<std::size_t>&)> load;
    /// Makes the detailed-surface samples of the given models where pending.
    std::function<void(const std::vector<std::size_t>&)> complete;
};

/// What the Recognizer derives from models[k] for each k of `which` into
/// data[k], the detailed surfaces in parallel; `stacks` = whether the models
/// must have spin stacks. \throws InputError naming the model
void prepare_models(const std::vector<RecognitionModel>& models, const RecognizeParams& P,
                    const std::vector<std::size_t>& which, bool stacks,
                    std::vector<ModelData>& data);

/// The pending detailed-surface samples of models[k] for each k of `which`.
void complete_details(const std::vector<RecognitionModel>& models, const RecognizeParams& P,
                      const std::vector<std::size_t>& which, std::vector<ModelData>& data);

/// With models loaded on demand: loads those that enough of the pass's
/// scene points `pick` match (MatchingParams::index_min_scene_points,
/// index_max_models).
void load_matched_models(const std::vector<int>& pick, const MatchState& state,
                         const Library& lib, const MatchingParams& P);

/// The scene and what every stage asks of it.
struct SceneContext {
    SceneContext(const OrientedPoints& scene, double resolution_m,
                 const RecognizeParams& P);
    const OrientedPoints& scene;
    double resolution_m;
    KdTree tree;                     ///< closest scene points
    SensorView view;                 ///< the scene's rays (free space)
    std::vector<ScenePlane> planes;  ///< large planes: a floor, a wall
    /// The resolution distances of a model are measured in.
    double res(const RecognitionModel& m) const {
        return std::max(m.resolution_m, resolution_m);
    }
};

/// FreeSpaceParams::rays for a model on a scene of `scene_resolution_m`:
/// `rays` when positive, else the scene rays in one model vertex's cell.
int free_space_rays(const FreeSpaceParams& S, const RecognitionModel& m,
                    double scene_resolution_m);

/// Each scene point's correspondences over all models, once compared.
struct MatchState {
    explicit MatchState(int scene_points)
        : of(std::size_t(scene_points)), compared(std::size_t(scene_points), 0) {}
    std::vector<std::vector<PointCorrespondence>> of;
    std::vector<char> compared;
};

/// The models' median mesh resolution, m (core/median.h; 0 without models).
double median_model_resolution(const Library& lib);

/// The scene with its normals refitted at the models' scale
/// (SceneNormalParams), each turned to the side of its given normal; the
/// scene itself when it is not finer than the models or the step is off.
OrientedPoints scene_at_model_scale(const OrientedPoints& scene,
                                    double scene_resolution_m, const Library& lib,
                                    const SceneNormalParams& P, int threads);

/// The share of the scene's points the first pass gives images:
/// selection.scene_fraction, times (scene res / median model res)^2 on a
/// scene finer than the models (SelectionParams::at_model_resolution).
double first_pass_share(const SelectionParams& P, double scene_resolution_m,
                        const Library& lib);

/// The first pass's scene points: `share` of them, by a partial
/// Fisher-Yates shuffle, sorted.
std::vector<int> select_first_pass(int scene_points, double share,
                                   std::mt19937_64& rng);

/// Spin images of `fresh` scene points (sorted, not compared before),
/// their similarities to every model image, and each point's outliers over
/// all models into `state`.
void match_points(const std::vector<int>& fresh, const SceneContext& ctx,
                  const Library& lib, const RecognizeParams& P,
                  tbb::task_arena& arena, MatchState& state,
                  RecognitionTiming& timing);

/// One pass's correspondences, per model.
struct PassCorrespondences {
    /// Per model, per scene point of the pass, its correspondences in order
    /// of similarity.
    std::vector<std::vector<PointCorrespondence>> lists;
    /// ranks[k][i]: the place of lists[k][i] among its scene point's
    /// correspondences of model k.
    std::vector<std::vector<int>> ranks;
    std::vector<char> fresh;  ///< per scene point: first compared in this pass
};

/// The correspondences of a pass's scene points (sorted), per model (those
/// of models not loaded left out); `fresh` marks the points first compared
/// in this pass.
PassCorrespondences gather_correspondences(const std::vector<int>& pick,
                                           const std::vector<int>& fresh,
                                           const MatchState& state,
                                           const Library& lib);

/// A pose hypothesis of one model.
struct Hypothesis {
    int model = 0;
    std::vector<int> group;  ///< indices into that model's correspondences
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    VerifiedPose verified;
    /// A ring hypothesis keeps its pose and seeds: its model points were
    /// turned along their rings, so the group's own points do not fit.
    bool ring = false;
    std::vector<int> seeds;
};

/// Filtering and grouping per model; at most `max_hypotheses` distinct
/// hypotheses per model. The lists are filtered in place; counts go to
/// `result`.
std::vector<Hypothesis> hypothesize(PassCorrespondences& corr, int pass,
                                    int max_hypotheses, const SceneContext& ctx,
                                    const Library& lib, const RecognizeParams& P,
                                    tbb::task_arena& arena,
                                    RecognitionResult& result);

/// With HypothesesParams::max_verified, the hypotheses of all models whose
/// screens match the most vertices, at most that many, in their order.
void keep_best_screened(std::vector<Hypothesis>& hyps, const SceneContext& ctx,
                        const Library& lib, const RecognizeParams& P, tbb::task_arena& arena);

/// Spreading ICP of every hypothesis (in parallel).
void verify_hypotheses(std::vector<Hypothesis>& hyps,
                       const PassCorrespondences& corr, const SceneContext& ctx,
                       const Library& lib, const RecognizeParams& P,
                       tbb::task_arena& arena);

/// A hypothesis that passed acceptance (or was refused only for few
/// correspondences: an alternate).
struct Accepted {
    Detection det;
    std::vector<int> scene_points;  ///< matched, sorted, unique
    std::size_t verified = 0;       ///< index into RecognitionResult::verified
};

/// The physical tests of a posed model, cheapest first: below a plane, free
/// space. Returns the first failed; `d` gets each measure computed.
std::optional<Fate> physical_fate(const SceneContext& ctx, const Library& lib,
                                  int model, const Eigen::Isometry3d& T,
                                  const AcceptanceParams& A, Detection& d);

/// The acceptance tests of each verified hypothesis; every one goes to
/// result.verified, the accepted to `accepted`, those refused only for few
/// correspondences to `alternates`.
void accept_hypotheses(const std::vector<Hypothesis>& hyps, int pass,
                       const SceneContext& ctx, const Library& lib,
                       const RecognizeParams& P, RecognitionResult& result,
                       std::vector<Accepted>& accepted,
                       std::vector<Accepted>& alternates);

/// The second pass's scene points: the first pass's that no accepted pose
/// explains, and second_pass.fraction of the other unexplained ones (drawn
/// from `rng`), sorted. `fresh_drawn` gets how many of those were drawn.
std::vector<int> select_second_pass(const std::vector<int>& first,
                                    const std::vector<Accepted>& accepted,
                                    const MatchState& state,
                                    const SceneContext& ctx, const Library& lib,
                                    const RecognizeParams& P,
                                    std::mt19937_64& rng, int& fresh_drawn);

/// How near a posed model's surface a scene point must lie to be explained
/// by it, m.
double explained_tolerance(const SceneContext& ctx, const RecognitionModel& m,
                           const DuplicateParams& P);

/// An alternate replaces the accepted detection of its model at its place
/// that matches better_pose_fraction times less than it.
void replace_by_better_poses(const std::vector<Accepted>& alternates,
                             std::vector<Accepted>& accepted,
                             const Library& lib, const DuplicateParams& P,
                             std::vector<VerifiedHypothesis>& verified);

/// Accepted detections that survive duplicate suppression, and their posed
/// surfaces.
struct Kept {
    std::vector<const Accepted*> detections;
    std::vector<std::unique_ptr<KdTree>> surfaces;
};

/// Duplicates resolved in favour of the detection that explains more of
/// the scene; fates set to accepted or duplicate.
Kept suppress_duplicates(std::vector<Accepted>& accepted,
                         const SceneContext& ctx, const Library& lib,
                         const DuplicateParams& P,
                         std::vector<VerifiedHypothesis>& verified);

/// Drops a kept detection that lies mostly on another's posed surface while
/// that one's lie mostly off it (a look-alike part).
void drop_contained(Kept& kept, const SceneContext& ctx, const Library& lib,
                    const DuplicateParams& P,
                    std::vector<VerifiedHypothesis>& verified);

/// Other verified poses of each kept detection's object.
std::vector<std::vector<Eigen::Isometry3d>> collect_place_rivals(
    const Kept& kept, const std::vector<VerifiedHypothesis>& verified,
    const SceneContext& ctx, const Library& lib, const RecognizeParams& P);

/// Whether a model's turns are compared, and whether they are put to the
/// free-space test first.
bool compares_turns(const ModelData& D, const TurnParams& P);
bool tests_turn_rays(const ModelData& D, const TurnParams& P);

/// The scene the turns are compared on: the finer detail when given, else
/// the scene itself.
struct TurnScene {
    TurnScene(const SceneContext& ctx, const SceneDetail* detail,
              const Kept& kept,
              const std::vector<std::vector<Eigen::Isometry3d>>& rivals,
              const Library& lib, const TurnParams& P);
    std::unique_ptr<KdTree> fine_tree;
    std::unique_ptr<SensorView> fine_view;
    const KdTree* tree;
    const SensorView* view;
    const Points3* points;
    double resolution_m;
    /// Its points within a sphere, in scene order.
    std::vector<int> within(const Eigen::Vector3d& c, double r) const;
};

/// A pose's near-symmetric turns compared: the winner (`start`, turned by
/// `deg`; the pose itself when 0), its margin and rival turns (model ->
/// model after it), and those of the pose in case the turn is dropped.
struct TurnChoice {
    Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
    double deg = 0;
    bool pose_refuted = false;
    double margin = std::numeric_limits<double>::infinity();
    double margin_of_pose = margin;
    std::vector<Eigen::Isometry3d> rivals, rivals_of_pose;
};

/// The fit tolerance of a model's turn tests, m.
double turn_tolerance(const TurnScene& ts, const ModelData& D,
                      const TurnParams& P);

/// Compares `pose` with its near-symmetric turns on the detailed surface.
TurnChoice choose_turn(const Eigen::Isometry3d& pose, const TurnScene& ts,
                       const RecognitionModel& M, const ModelData& D,
                       const RecognizeParams& P);

/// The pose among a detection's and its place rivals that fits the
/// detailed surface best; `margin_z` gets PoseChoice::margin_z.
Eigen::Isometry3d choose_place_pose(const Eigen::Isometry3d& pose,
                                    const std::vector<Eigen::Isometry3d>& rivals,
                                    const TurnScene& ts, const ModelData& D,
                                    const TurnParams& P, bool& rival_won,
                                    double& margin_z);

/// Each kept detection with its turn resolved and its pose polished.
std::vector<Detection> resolve_and_polish(
    const Kept& kept, const std::vector<std::vector<Eigen::Isometry3d>>& rivals,
    const SceneContext& ctx, const SceneDetail* detail, const Library& lib,
    const RecognizeParams& P, tbb::task_arena& arena);

/// Detections whose turn cannot be told go to result.ambiguous (fate
/// ambiguous_turn), the others to result.detections; both by score.
void report_detections(std::vector<Detection> polished, const Kept& kept,
                       const Library& lib, const TurnParams& P,
                       RecognitionResult& result);

}  // namespace artisan::detail
