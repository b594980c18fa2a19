#pragma once
/// \file
/// What the parts of the recognition evaluation (recognition_eval.cpp) share:
/// its options, the correctness box, portable random numbers and a library
/// model as the evaluation holds it. A benchmark, never a test.
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "artisan/core/types.h"
#include "artisan/mesh/mesh.h"
#include "artisan/mesh/vertex_adjacency.h"
#include "artisan/pose/pose_error.h"
#include "artisan/recognition/recognize.h"
#include "artisan/scene/choose_subsample.h"
#include "artisan/spin/model_stack.h"

namespace artisan::eval {

using Clock = std::chrono::steady_clock;

constexpr double kMaxRotationDeg = 10.0;   // correct detection: rotation ...
constexpr double kMaxTranslationM = 0.02;  // ... and translation error below

/// First scene index of the held-out part (docs/evaluation.md): scenes
/// kHeldOutFirst .. kHeldOutFirst + kHeldOutScenes - 1 of every library,
/// scanner and layout are looked at only as a summary table.
constexpr int kHeldOutFirst = 1000;
constexpr int kHeldOutScenes = 200;

inline double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

inline double rad(double deg) { return deg * M_PI / 180.0; }

struct Options {
    int scenes = 60;
    int first = 0;  ///< index of the first scene (to rerun one scene alone)
    Seed seed = 1;
    int threads = 0;
    int others = 2;
    int subsample = 0;  ///< as `artisan recognize`; 0 = auto (choose_subsample())
    /// As `artisan recognize --max-noise-ratio` (SubsampleParams).
    double max_noise_ratio = SubsampleParams{}.max_noise_ratio;
    int frames = 5;
    std::string json_path;
    bool verbose = false;
    bool probe = false;
    /// The detailed surface given to the recognizer, as `artisan recognize
    /// --detail-surface`: "cad" (the imported mesh) or "remeshed".
    std::string detail_surface = "cad";
    /// Surface points per bin edge that fill the models' spin images
    /// (ModelStackParams::surface_density; 0 = the vertices only).
    double model_surface_density = ModelStackParams{}.surface_density;
    /// As `artisan recognize --detail-subsample`: with a coarser
    /// --subsample, the turn tests use the scene processed again at this
    /// sub-sampling (SceneDetail); 0 = the recognized scene.
    int detail_subsample = 1;
    bool uses_detail(int k) const {
        return detail_subsample > 0 && detail_subsample < k;
    }
    std::vector<std::string> set;  ///< RecognizeParams overrides, NAME=VALUE
    /// Diagnostic: each processed scene's oriented points (x y z nx ny nz,
    /// sensor frame, m) go to DIR/scene_<index>.xyz, and each model's to
    /// DIR/model_<name>.xyz (model frame, m); empty = none.
    std::string dump_dir;
    /// The model set: DIR/models.json; role "model" entries (or entries
    /// without a role) are library models, role "clutter" ones clutter shapes.
    std::string library;  ///< empty = samples/models (bench::samples_dir())
    /// DIR/models.json of captured models: each library model with an entry
    /// of the same name is recognized with the captured surface (mapped by
    /// its to_model) instead of its CAD mesh; the scenes still show the CAD.
    std::string captured;
    /// Clutter shapes of the site layout: DIR/models.json's role "clutter"
    /// entries; empty = those of `library`, or of samples/heldout_models when
    /// it has none.
    std::string clutter;
    std::string scanner = "perceptron";  ///< scanner_preset() name
    std::string layout = "classic";      ///< "classic" or "site"
    std::string targets = "issue4";      ///< "issue4" or "heldout"
    /// Allows per-scene output (stderr lines, --verbose, --json scenes,
    /// --probe, --dump-dir) for held-out scenes; off, they print none.
    bool open_heldout = false;
};

/// Portable uniform numbers (std::uniform_real_distribution differs between
/// standard libraries; mt19937_64's output does not).
class Random {
public:
    explicit Random(Seed seed) : rng_(seed) {}
    double u01() { return double(rng_() >> 11) * 0x1.0p-53; }
    double uniform(double a, double b) { return a + (b - a) * u01(); }
    int below(int n) { return int(rng_() % std::uint64_t(n)); }
    bool chance(double p) { return u01() < p; }

private:
    std::mt19937_64 rng_;
};

struct LibraryModel {
    std::string name;
    Mesh cad;  ///< the imported CAD mesh: what the scanner sees
    Points3 cad_vertices;
    RecognitionModel rec;       ///< what the recognizer gets
    VertexAdjacency adjacency;  ///< of rec's mesh (verifying the true pose)
    double build_s = 0;
    /// Mean occlusion of the model alone, upright on the floor, seen from 2 m
    /// (the scanner's stand-off + 0.5 m) at 35 degrees elevation from four
    /// sides (its self-occlusion).
    double single_view_occlusion = 0;
};

/// A clutter shape of a model set (role "clutter"): never given to the
/// recognizer.
struct ClutterShape {
    std::string name;
    Mesh mesh;  ///< imported in its manifest unit, m
    Points3 vertices;
};

/// Error ranking: within the correctness box first, then the larger of the two
/// errors relative to its limit.
inline double error_rank(const PoseError& e) {
    return std::max(e.rotation_deg / kMaxRotationDeg,
                    e.translation_m / kMaxTranslationM);
}

inline bool is_correct(const PoseError& e) {
    return e.rotation_deg < kMaxRotationDeg &&
           e.translation_m < kMaxTranslationM;
}

}  // namespace artisan::eval
