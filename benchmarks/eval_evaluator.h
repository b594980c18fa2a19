#pragma once
/// \file
/// One scene of the recognition evaluation from design to score: the scene
/// is laid out, its occluders sized, scanned with the scanner preset,
/// processed and recognized, and every detection and verified hypothesis is
/// compared with the ground truth.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "artisan/recognition/recognize.h"
#include "artisan/scene/process_scene.h"
#include "artisan/sensor/scanner_presets.h"
#include "eval_common.h"
#include "eval_scene.h"

namespace artisan::eval {

struct ObjectResult {
    int model = 0;
    std::string name, posture;
    int occluder_level = 0;
    bool open_front = false;
    bool shiny = false;  ///< scanned with the shiny-surface range bias
    double occlusion = 0;
    int pixels = 0;
    bool detected = false;  ///< some detection of the same model
    bool correct = false;
    int detection = -1;  ///< best detection of the same model
    PoseError error;     ///< of that detection
    // Diagnostics: the verified hypothesis of the same model closest to the
    // truth, and what verification makes of the true pose itself.
    int best_hypothesis = -1;  ///< index into the result's verified list
    PoseError hypothesis_error;
    std::string hypothesis_fate;
    int hypothesis_correspondences = 0;
    double hypothesis_matched = 0;
    double truth_matched = 0, truth_rms_m = 0;
    /// Correspondences of its model that the true pose explains (model point
    /// within 2 resolutions of the scene point): selected, filtered.
    int true_selected = 0, true_filtered = 0;
};

struct DetectionResult {
    Detection d;
    int correct_for = -1;  ///< object it correctly detects, -1 = none
    bool false_positive = false;
    bool duplicate = false;  ///< correct, but another one was better
};

/// A detection the recognizer reported as ambiguous in its turn
/// (RecognitionResult::ambiguous), against the objects of its model.
struct AmbiguousResult {
    Detection d;
    int object = -1;          ///< object of its model within 2 cm, -1 = none
    bool pose_right = false;  ///< its pose is correct for that object
    bool alternative_right = false;  ///< one of its turn_alternatives is
};

struct SceneResult {
    EvalScene scene;
    double resolution_m = 0;
    int subsample = 1;  ///< the grid sub-sampling recognized
    /// The scan's range noise over its spacing (estimate_range_noise()) when
    /// the sub-sampling was automatic; -1 otherwise.
    double noise_ratio = -1;
    int scene_points = 0, sampled_points = 0, correspondences = 0,
        hypotheses = 0;
    double design_s = 0, simulate_s = 0, process_s = 0, recognize_s = 0,
           build_s = 0;
    RecognitionTiming timing;
    std::vector<ModelRecognitionStats> model_stats;
    std::vector<ObjectResult> objects;
    std::vector<DetectionResult> detections;
    std::vector<AmbiguousResult> ambiguous;
    /// Every verified hypothesis, its fate, and the object it would correctly
    /// detect (-1 = none): the data acceptance rules are tuned on.
    struct Verified {
        VerifiedHypothesis h;
        int for_object = -1;
        std::optional<PoseError> error;  ///< to the closest object of its model
        double resolution_m = 0;  ///< larger of the model's and the scene's
    };
    std::vector<Verified> verified;
    int false_positives = 0;
    int duplicates = 0;
    double recognition_s() const { return process_s + recognize_s; }
};

/// --set NAME=VALUE: a RecognizeParams field by its dotted path
/// (set_field(), for tuning runs).
void apply_overrides(RecognizeParams& p, const std::vector<std::string>& set);

/// Runs scenes: lays each out (classic or site layout, Options::layout),
/// scans it with `scanner`, recognizes it with a Recognizer of the models
/// present plus Options::others others, and scores the result.
class Evaluator {
public:
    /// `clutter` are the site layout's clutter shapes (unused by the classic
    /// layout). All arguments must outlive the Evaluator.
    Evaluator(const std::vector<LibraryModel>& library,
              const std::vector<ClutterShape>& clutter, const Options& o,
              const ScannerPreset& scanner);

    /// Scene `index` (seed Options::seed + index).
    SceneResult run(int index);

private:
    /// The processed scan: what is recognized, and the finer scene the turn
    /// tests use (Options::detail_subsample).
    struct Processed {
        ProcessedScene scene;
        std::optional<SceneDetail> detail;
        int subsample = 1;
        double noise_ratio = -1;  ///< as SceneResult::noise_ratio
    };
    Processed process(const OrganizedCloud& cloud,
                      const std::vector<int>& recognizer_models) const;
    void dump(int index, const ProcessedScene& ps,
              const std::vector<int>& recognizer_models);
    /// Fills r's objects, verified hypotheses, ambiguous detections and
    /// detections' verdicts.
    void score(SceneResult& r, const RecognitionResult& res,
               const SimulatedScan& scan, const ProcessedScene& ps,
               const Recognizer& rec, int index);
    /// Diagnostic (--probe): for scene points on the object, where the true
    /// model point ranks among the model's spin images.
    void probe(const ObjectResult& obj, const LibraryModel& m,
               const Eigen::Isometry3d& truth, const ProcessedScene& ps,
               int index);
    const Recognizer& recognizer(const std::vector<int>& models);

    const std::vector<LibraryModel>& library_;
    const std::vector<ClutterShape>& clutter_;
    const Options& o_;
    const ScannerPreset& scanner_;
    std::map<std::vector<int>, Recognizer> cache_;
    std::set<int> dumped_models_;  ///< models written to --dump-dir
    std::vector<int> open_models_;
};

}  // namespace artisan::eval
