// Recognizer::recognize(): the stages in order (stages.h names the file of
// each).
#include "artisan/recognition/recognize.h"

#include <algorithm>
#include <mutex>
#include <numeric>
#include <optional>

#include <tbb/task_arena.h>

#include "artisan/core/error.h"
#include "stages.h"

namespace artisan {

using namespace detail;

struct Recognizer::Impl {
    std::vector<RecognitionModel> models;
    RecognizeParams params;
    std::vector<ModelData> data;
    std::shared_ptr<const CorrespondenceSource> source;
    ModelLoader loader;
    std::mutex loading;

    void load(const std::vector<std::size_t>& which) {
        const std::lock_guard<std::mutex> lock(loading);
        std::vector<std::size_t> fresh;
        for (std::size_t k : which) {
            if (data[k].loaded) continue;
            RecognitionModel m = loader(k);
            m.name = models[k].name;
            models[k] = std::move(m);
            fresh.push_back(k);
        }
        prepare_models(models, params, fresh, !source, data);
        for (std::size_t k : fresh) data[k].loaded = true;
    }
    void complete(const std::vector<std::size_t>& which) {
        const std::lock_guard<std::mutex> lock(loading);
        complete_details(models, params, which, data);
    }
    Library library() {
        Library lib{models, data, source.get(), {}, {}};
        if (loader) lib.load = [this](const std::vector<std::size_t>& k) { load(k); };
        lib.complete = [this](const std::vector<std::size_t>& k) { complete(k); };
        return lib;
    }
};

Recognizer::Recognizer(std::vector<RecognitionModel> models,
                       const RecognizeParams& params)
    : Recognizer(std::move(models), params, nullptr) {}

Recognizer::Recognizer(std::vector<RecognitionModel> models, const RecognizeParams& params,
                       std::shared_ptr<const CorrespondenceSource> source,
                       ModelLoader loader)
    : impl_(std::make_unique<Impl>()) {
    validate(params);
    if (models.empty()) throw InputError("Recognizer: no models given");
    if (loader && !source)
        throw InputError("Recognizer: a model loader needs a correspondence source");
    impl_->data.resize(models.size());
    std::vector<std::size_t> now;
    for (std::size_t k = 0; k < models.size(); ++k) {
        if (loader && models[k].points.size() == 0) {
            if (!(models[k].resolution_m > 0))
                throw InputError("model '" + models[k].name +
                                 "': a header needs its resolution (> 0)");
            impl_->data[k].loaded = false;
        } else {
            now.push_back(k);
        }
    }
    prepare_models(models, params, now, !source, impl_->data);
    impl_->models = std::move(models);
    impl_->params = params;
    impl_->source = std::move(source);
    impl_->loader = std::move(loader);
}

Recognizer::~Recognizer() = default;
Recognizer::Recognizer(Recognizer&&) noexcept = default;
Recognizer& Recognizer::operator=(Recognizer&&) noexcept = default;

const std::vector<RecognitionModel>& Recognizer::models() const {
    return impl_->models;
}
const RecognizeParams& Recognizer::params() const { return impl_->params; }
bool Recognizer::loaded(std::size_t k) const { return impl_->data.at(k).loaded; }
const std::vector<NearSymmetry>& Recognizer::near_symmetries(std::size_t k) const {
    return impl_->data.at(k).symmetries;
}
const std::optional<RevolutionAxis>& Recognizer::revolution_axis(std::size_t k) const {
    return impl_->data.at(k).ring;
}

namespace {

void check_scene(const OrientedPoints& scene, double resolution_m,
                 const SceneDetail* detail) {
    if (scene.size() < 10)
        throw InputError("recognize: the scene has " + std::to_string(scene.size()) +
                         " oriented points; at least 10 are needed");
    if (scene.normals.rows() != scene.size())
        throw InputError("recognize: scene points and normals differ in number");
    if (!(resolution_m > 0))
        throw InputError("recognize: scene resolution must be > 0");
    if (!detail) return;
    if (detail->points.rows() < 10)
        throw InputError("recognize: the scene detail has " +
                         std::to_string(detail->points.rows()) +
                         " points; at least 10 are needed");
    if (!(detail->resolution_m > 0))
        throw InputError("recognize: scene detail resolution must be > 0");
    if (!detail->points.allFinite())
        throw InputError("recognize: a scene detail point is not finite");
}

/// What the passes share: the accepted detections and the alternates.
struct PassOutcome {
    std::vector<Accepted> accepted, alternates;
};

/// One pass over scene points `pick` (sorted): matching of those not
/// compared before, hypotheses, verification and acceptance.
void run_pass(const std::vector<int>& pick, int pass, int max_hypotheses,
              const SceneContext& ctx, const Library& lib,
              const RecognizeParams& P, tbb::task_arena& arena,
              MatchState& state, PassOutcome& out, RecognitionResult& result) {
    std::vector<int> fresh;
    for (int i : pick)
        if (!state.compared[std::size_t(i)]) fresh.push_back(i);
    result.sampled_points += int(fresh.size());
    if (!fresh.empty())
        match_points(fresh, ctx, lib, P, arena, state, result.timing);

    auto t0 = Clock::now();
    load_matched_models(pick, state, lib, P.matching);
    result.timing.load += seconds_since(t0);

    t0 = Clock::now();
    PassCorrespondences corr = gather_correspondences(pick, fresh, state, lib);
    result.timing.match += seconds_since(t0);

    t0 = Clock::now();
    std::vector<Hypothesis> hyps =
        hypothesize(corr, pass, max_hypotheses, ctx, lib, P, arena, result);
    result.timing.group += seconds_since(t0);

    t0 = Clock::now();
    keep_best_screened(hyps, ctx, lib, P, arena);
    verify_hypotheses(hyps, corr, ctx, lib, P, arena);
    result.hypotheses += int(hyps.size());
    accept_hypotheses(hyps, pass, ctx, lib, P, result, out.accepted, out.alternates);
    result.timing.verify += seconds_since(t0);
}

}  // namespace

namespace {

/// Moves every pose of `result` by `shift` (applied after the pose).
void move_poses(RecognitionResult& result, const Eigen::Translation3d& shift) {
    auto move = [&](Detection& d) {
        d.model_to_scene = shift * d.model_to_scene;
        for (auto& T : d.turn_alternatives) T = shift * T;
    };
    for (auto& d : result.detections) move(d);
    for (auto& d : result.ambiguous) move(d);
    for (auto& v : result.verified) move(v.pose);
}

}  // namespace

RecognitionResult Recognizer::recognize(const OrientedPoints& scene,
                                        double scene_resolution_m,
                                        const SceneDetail* detail,
                                        const Eigen::Vector3d& sensor_origin) const {
    if (!sensor_origin.allFinite())
        throw InputError("recognize: the sensor origin is not finite");
    if (sensor_origin.isZero(0)) return recognize_from_origin(scene, scene_resolution_m, detail);
    // The stages look from the origin: the scene moved so that its sensor is
    // there (spin images, matching and ICP do not change under the move),
    // and the poses moved back.
    OrientedPoints moved = scene;
    moved.points.rowwise() -= sensor_origin.transpose();
    std::optional<SceneDetail> moved_detail;
    if (detail) {
        moved_detail = *detail;
        moved_detail->points.rowwise() -= sensor_origin.transpose();
    }
    RecognitionResult result = recognize_from_origin(
        moved, scene_resolution_m, moved_detail ? &*moved_detail : nullptr);
    move_poses(result, Eigen::Translation3d(sensor_origin));
    return result;
}

RecognitionResult Recognizer::recognize_from_origin(const OrientedPoints& given,
                                                    double scene_resolution_m,
                                                    const SceneDetail* detail) const {
    const RecognizeParams& P = impl_->params;
    const Library lib = impl_->library();
    check_scene(given, scene_resolution_m, detail);
    RecognitionResult result;
    result.scene_points = int(given.size());
    result.models.resize(lib.models.size());
    for (std::size_t k = 0; k < lib.models.size(); ++k)
        result.models[k].name = lib.models[k].name;
    tbb::task_arena arena(P.threads > 0 ? P.threads : tbb::task_arena::automatic);

    auto t0 = Clock::now();
    const OrientedPoints scene =
        scene_at_model_scale(given, scene_resolution_m, lib, P.scene_normals, P.threads);
    result.timing.spin += seconds_since(t0);
    t0 = Clock::now();
    const SceneContext ctx(scene, scene_resolution_m, P);
    result.timing.verify += seconds_since(t0);
    MatchState state(int(scene.size()));
    std::mt19937_64 rng(P.seed);
    PassOutcome found;

    // First pass over a share of the scene's points.
    t0 = Clock::now();
    const std::vector<int> first = select_first_pass(
        int(scene.size()), first_pass_share(P.selection, scene_resolution_m, lib), rng);
    result.timing.spin += seconds_since(t0);
    run_pass(first, 0, P.hypotheses.max_hypotheses, ctx, lib, P, arena, state, found,
             result);

    // Second pass over what the first pass's detections leave unexplained.
    if (P.second_pass.fraction > 0 || P.second_pass.regroup_unexplained) {
        t0 = Clock::now();
        int drawn = 0;
        const std::vector<int> second =
            select_second_pass(first, found.accepted, state, ctx, lib, P, rng, drawn);
        result.timing.spin += seconds_since(t0);
        if (drawn > 0 || (P.second_pass.regroup_unexplained && !second.empty()))
            run_pass(second, 1, P.second_pass.max_hypotheses, ctx, lib, P, arena,
                     state, found, result);
    }

    t0 = Clock::now();
    replace_by_better_poses(found.alternates, found.accepted, lib, P.duplicates,
                            result.verified);
    Kept kept = suppress_duplicates(found.accepted, ctx, lib, P.duplicates,
                                    result.verified);
    drop_contained(kept, ctx, lib, P.duplicates, result.verified);
    {
        std::vector<std::size_t> pending;
        for (const Accepted* a : kept.detections)
            if (lib.data[std::size_t(a->det.model)].detail_pending)
                pending.push_back(std::size_t(a->det.model));
        std::sort(pending.begin(), pending.end());
        pending.erase(std::unique(pending.begin(), pending.end()), pending.end());
        if (!pending.empty()) lib.complete(pending);
    }
    const auto rivals = collect_place_rivals(kept, result.verified, ctx, lib, P);
    std::vector<Detection> polished =
        resolve_and_polish(kept, rivals, ctx, detail, lib, P, arena);
    report_detections(std::move(polished), kept, lib, P.turns, result);
    result.timing.verify += seconds_since(t0);
    return result;
}

}  // namespace artisan
