#include "eval_evaluator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>

#include "artisan/core/error.h"
#include "artisan/match/spin_similarity.h"
#include "artisan/pose/verify_pose.h"
#include "artisan/scene/choose_subsample.h"
#include "artisan/scene/estimate_range_noise.h"
#include "artisan/search/kd_tree.h"
#include "artisan/sensor/median_of_frames.h"
#include "artisan/spin/compute_spin_images.h"
#include "eval_site.h"

namespace artisan::eval {
namespace {

/// Writes oriented points as lines of x y z nx ny nz.
void write_xyz(const std::string& path, const OrientedPoints& p) {
    std::ofstream f(path);
    if (!f) throw InputError(path + ": cannot be written");
    for (Eigen::Index i = 0; i < p.size(); ++i)
        f << fmt::format("{:.6f} {:.6f} {:.6f} {:.4f} {:.4f} {:.4f}\n",
                         p.points(i, 0), p.points(i, 1), p.points(i, 2),
                         p.normals(i, 0), p.normals(i, 1), p.normals(i, 2));
    if (!f) throw InputError(path + ": write failed");
}

/// errors[i][j]: the pose error of pose j against object i's truth, when
/// pose j is of object i's model.
using PairErrors = std::vector<std::vector<std::optional<PoseError>>>;

/// Object i's detection errors (err[i]) and its best detection, and the
/// verified hypothesis of its model closest to the truth (from herr[i]).
void score_poses(ObjectResult& obj, std::size_t i, const LibraryModel& m,
                 const ScanGroundTruth& truth, SceneResult& r,
                 const RecognitionResult& res, PairErrors& err,
                 const PairErrors& herr) {
    for (std::size_t j = 0; j < r.detections.size(); ++j) {
        const Detection& d = r.detections[j].d;
        if (d.name != m.name) continue;
        err[i][j] = pose_error(d.model_to_scene, truth.model_to_sensor,
                               m.rec.points.points, m.rec.resolution_m);
        obj.detected = true;
        if (obj.detection < 0 ||
            error_rank(*err[i][j]) < error_rank(obj.error)) {
            obj.detection = int(j);
            obj.error = *err[i][j];
        }
    }
    obj.correct = obj.detection >= 0 && is_correct(obj.error);
    for (std::size_t h = 0; h < res.verified.size(); ++h) {
        if (!herr[i][h]) continue;
        const Detection& d = res.verified[h].pose;
        const PoseError& e = *herr[i][h];
        if (obj.best_hypothesis < 0 ||
            error_rank(e) < error_rank(obj.hypothesis_error)) {
            obj.best_hypothesis = int(h);
            obj.hypothesis_error = e;
            obj.hypothesis_fate = std::string(to_string(res.verified[h].fate));
            obj.hypothesis_correspondences = d.correspondences;
            obj.hypothesis_matched = d.matched_fraction;
        }
    }
}

/// Correspondences of its model that the true pose explains (model point
/// within 2 resolutions of the scene point): selected, filtered.
void count_true_correspondences(ObjectResult& obj, const LibraryModel& m,
                                const ScanGroundTruth& truth,
                                const RecognitionResult& res,
                                const ProcessedScene& ps,
                                const Recognizer& rec) {
    for (std::size_t k = 0; k < res.models.size(); ++k) {
        const auto& ms = res.models[k];
        if (ms.name != m.name) continue;
        const double tol = 2.0 * std::max(m.rec.resolution_m, ps.resolution_m);
        // For a model of revolution, a correspondence is true when
        // its model point's ring passes through the truth-mapped
        // scene point (any angle about the axis).
        const auto& axis = rec.revolution_axis(k);
        const Eigen::Isometry3d to_model = truth.model_to_sensor.inverse();
        auto count = [&](const std::vector<PointCorrespondence>& l) {
            int n = 0;
            for (const auto& c : l) {
                const Eigen::Vector3d mp =
                    m.rec.points.points.row(c.model_point).transpose();
                const Eigen::Vector3d q =
                    to_model * ps.points.points.row(c.scene).transpose();
                if (!axis) {
                    n += (mp - q).norm() < tol;
                    continue;
                }
                const Eigen::Vector3d vm = mp - axis->centre,
                                      vq = q - axis->centre;
                const double zm = vm.dot(axis->axis), zq = vq.dot(axis->axis);
                n += std::hypot((vm - zm * axis->axis).norm() -
                                    (vq - zq * axis->axis).norm(),
                                zm - zq) < tol;
            }
            return n;
        };
        obj.true_selected = count(ms.selected_list);
        obj.true_filtered = count(ms.filtered_list);
    }
}

/// What verification makes of the true pose itself.
void verify_truth(ObjectResult& obj, const LibraryModel& m,
                  const ScanGroundTruth& truth, const ProcessedScene& ps,
                  const KdTree& scene_tree, const Recognizer& rec) {
    std::vector<int> all(std::size_t(m.rec.points.size()));
    std::iota(all.begin(), all.end(), 0);
    const double res_m = std::max(m.rec.resolution_m, ps.resolution_m);
    // The true pose verified to its end: never abandoned.
    VerifyParams vp = rec.params().verification.icp;
    vp.abandon_below_fraction = vp.late_abandon_below_fraction = 0;
    vp.late_abandon_pass = 0;
    const VerifiedPose tv =
        verify_pose(m.rec.points, m.adjacency, ps.points, scene_tree,
                    truth.model_to_sensor, all, res_m, vp);
    obj.truth_matched = tv.matched_fraction;
    obj.truth_rms_m = tv.rms_m;
}

/// Each verified hypothesis against the objects of its model.
void score_verified(SceneResult& r, const RecognitionResult& res,
                    const PairErrors& herr, const ProcessedScene& ps,
                    const Recognizer& rec) {
    for (std::size_t h = 0; h < res.verified.size(); ++h) {
        SceneResult::Verified v{res.verified[h], -1, std::nullopt, 0.0};
        const int model = res.verified[h].pose.model;
        v.resolution_m = std::max(
            ps.resolution_m, rec.models()[std::size_t(model)].resolution_m);
        for (std::size_t i = 0; i < herr.size(); ++i) {
            if (!herr[i][h]) continue;
            if (!v.error || error_rank(*herr[i][h]) < error_rank(*v.error))
                v.error = herr[i][h];
            if (v.for_object < 0 && is_correct(*herr[i][h]))
                v.for_object = int(i);
        }
        r.verified.push_back(std::move(v));
    }
}

/// Each ambiguous detection against the objects of its model.
void score_ambiguous(SceneResult& r, const SimulatedScan& scan,
                     const std::vector<LibraryModel>& library) {
    const EvalScene& sc = r.scene;
    for (auto& a : r.ambiguous) {
        for (std::size_t i = 0; i < sc.placements.size(); ++i) {
            const LibraryModel& m =
                library[std::size_t(sc.placements[i].model)];
            if (m.name != a.d.name) continue;
            const Eigen::Isometry3d& truth = scan.truth[i].model_to_sensor;
            auto error = [&](const Eigen::Isometry3d& T) {
                return pose_error(T, truth, m.rec.points.points,
                                  m.rec.resolution_m);
            };
            const PoseError e = error(a.d.model_to_scene);
            if (e.translation_m >= kMaxTranslationM) continue;
            a.object = int(i);
            a.pose_right = is_correct(e);
            for (const auto& T : a.d.turn_alternatives)
                a.alternative_right =
                    a.alternative_right || is_correct(error(T));
            break;
        }
    }
}

/// Each detection: correct for an object, a duplicate, or a false positive.
void score_detections(SceneResult& r, const PairErrors& err) {
    for (std::size_t j = 0; j < r.detections.size(); ++j) {
        DetectionResult& dr = r.detections[j];
        for (std::size_t i = 0; i < r.objects.size(); ++i)
            if (err[i][j] && is_correct(*err[i][j])) {
                dr.correct_for = int(i);
                dr.duplicate = r.objects[i].detection != int(j);
                break;
            }
        dr.false_positive = dr.correct_for < 0;
        r.false_positives += dr.false_positive;
        r.duplicates += dr.duplicate;
    }
}

}  // namespace

/// --set NAME=VALUE: a RecognizeParams field by its dotted path
/// (set_field(), for tuning runs).
void apply_overrides(RecognizeParams& p, const std::vector<std::string>& set) {
    for (const auto& kv : set) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos)
            throw InputError("--set " + kv + ": expected NAME=VALUE");
        set_field(p, kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
    }
    validate(p);
}

Evaluator::Evaluator(const std::vector<LibraryModel>& library,
                     const std::vector<ClutterShape>& clutter, const Options& o,
                     const ScannerPreset& scanner)
    : library_(library), clutter_(clutter), o_(o), scanner_(scanner) {
    for (std::size_t i = 0; i < library.size(); ++i)
        if (library[i].single_view_occlusion < kOpenModelOcclusion)
            open_models_.push_back(int(i));
}

SceneResult Evaluator::run(int index) {
    SceneResult r;
    auto t0 = Clock::now();
    const Seed seed = o_.seed + Seed(index);
    r.scene = o_.layout == "site"
                  ? make_site_scene(library_, clutter_, index, seed, o_.others,
                                    scanner_)
                  : make_scene(library_, index, seed, o_.others, open_models_,
                               index % kOpenFrontEvery == 0, scanner_);
    adjust_occluders(r.scene, scanner_, 5);
    r.design_s = seconds_since(t0);
    const EvalScene& sc = r.scene;

    t0 = Clock::now();
    SimulatedScan scan =
        simulate_scan(sc.objects(), scanner_.sensor, sc.sensor_to_world,
                      o_.frames, scanner_.noise, sc.seed);
    const OrganizedCloud cloud =
        to_organized_cloud(median_of_frames(scan.frames));
    r.simulate_s = seconds_since(t0);

    t0 = Clock::now();
    const Processed p = process(cloud, sc.recognizer_models);
    r.process_s = seconds_since(t0);
    const ProcessedScene& ps = p.scene;
    r.subsample = p.subsample;
    r.noise_ratio = p.noise_ratio;
    r.resolution_m = ps.resolution_m;
    if (!o_.dump_dir.empty()) dump(index, ps, sc.recognizer_models);

    t0 = Clock::now();
    const Recognizer& rec = recognizer(sc.recognizer_models);
    r.build_s = seconds_since(t0);
    t0 = Clock::now();
    RecognitionResult res = rec.recognize(ps.points, ps.resolution_m,
                                          p.detail ? &*p.detail : nullptr);
    r.recognize_s = seconds_since(t0);
    r.timing = res.timing;
    r.scene_points = res.scene_points;
    r.sampled_points = res.sampled_points;
    r.correspondences = res.correspondences;
    r.hypotheses = res.hypotheses;
    r.model_stats = res.models;
    score(r, res, scan, ps, rec, index);
    return r;
}

Evaluator::Processed Evaluator::process(
    const OrganizedCloud& cloud,
    const std::vector<int>& recognizer_models) const {
    ProcessSceneParams pp;
    std::optional<ProcessedScene> full;
    double noise_ratio = -1;
    pp.grid.subsample = o_.subsample;
    if (pp.grid.subsample == 0) {
        // As `artisan recognize --subsample auto`: from the scan's range
        // noise and the recognizer's models' median resolution.
        pp.grid.subsample = 1;
        full = process_scene(cloud, pp);
        std::vector<double> res;
        for (int m : recognizer_models)
            res.push_back(library_[std::size_t(m)].rec.resolution_m);
        noise_ratio = estimate_range_noise(cloud).ratio;
        pp.grid.subsample =
            choose_subsample(full->resolution_m, res, noise_ratio,
                             {.max_noise_ratio = o_.max_noise_ratio})
                .subsample;
    }
    Processed out{.scene = full && pp.grid.subsample == 1
                               ? std::move(*full)
                               : process_scene(cloud, pp),
                  .detail = std::nullopt,
                  .subsample = pp.grid.subsample,
                  .noise_ratio = noise_ratio};
    if (o_.uses_detail(pp.grid.subsample)) {
        ProcessSceneParams dp = pp;
        dp.grid.subsample = o_.detail_subsample;
        ProcessedScene fine = full && o_.detail_subsample == 1
                                  ? std::move(*full)
                                  : process_scene(cloud, dp);
        out.detail = SceneDetail{.points = std::move(fine.points.points),
                                 .resolution_m = fine.resolution_m};
    }
    return out;
}

void Evaluator::dump(int index, const ProcessedScene& ps,
                     const std::vector<int>& recognizer_models) {
    write_xyz(fmt::format("{}/scene_{}.xyz", o_.dump_dir, index), ps.points);
    for (int m : recognizer_models)
        if (dumped_models_.insert(m).second)
            write_xyz(fmt::format("{}/model_{}.xyz", o_.dump_dir,
                                  library_[std::size_t(m)].name),
                      library_[std::size_t(m)].rec.points);
}

void Evaluator::score(SceneResult& r, const RecognitionResult& res,
                      const SimulatedScan& scan, const ProcessedScene& ps,
                      const Recognizer& rec, int index) {
    const EvalScene& sc = r.scene;
    for (auto& d : res.detections) r.detections.push_back({d});
    for (auto& d : res.ambiguous) r.ambiguous.push_back({d});
    // Errors of every (object, detection of its model) pair, and of every
    // (object, verified hypothesis of its model) pair.
    std::vector<std::vector<std::optional<PoseError>>> err(
        sc.placements.size(),
        std::vector<std::optional<PoseError>>(r.detections.size()));
    std::vector<std::vector<std::optional<PoseError>>> herr(
        sc.placements.size(),
        std::vector<std::optional<PoseError>>(res.verified.size()));
    for (std::size_t i = 0; i < sc.placements.size(); ++i) {
        const LibraryModel& m = library_[std::size_t(sc.placements[i].model)];
        for (std::size_t h = 0; h < res.verified.size(); ++h)
            if (res.verified[h].pose.name == m.name)
                herr[i][h] =
                    pose_error(res.verified[h].pose.model_to_scene,
                               scan.truth[i].model_to_sensor,
                               m.rec.points.points, m.rec.resolution_m);
    }
    const KdTree scene_tree(ps.points.points);
    for (std::size_t i = 0; i < sc.placements.size(); ++i) {
        const Placement& pl = sc.placements[i];
        const LibraryModel& m = library_[std::size_t(pl.model)];
        const ScanGroundTruth& truth = scan.truth[i];
        ObjectResult obj;
        obj.model = pl.model;
        obj.name = m.name;
        obj.posture = pl.posture;
        obj.occluder_level = pl.occluder_level;
        obj.open_front = pl.open_front;
        obj.shiny = sc.targets[i].shiny;
        obj.occlusion = truth.occlusion;
        obj.pixels = truth.pixels;
        score_poses(obj, i, m, truth, r, res, err, herr);
        count_true_correspondences(obj, m, truth, res, ps, rec);
        verify_truth(obj, m, truth, ps, scene_tree, rec);
        if (o_.probe) probe(obj, m, truth.model_to_sensor, ps, index);
        r.objects.push_back(obj);
    }
    score_verified(r, res, herr, ps, rec);
    score_ambiguous(r, scan, library_);
    score_detections(r, err);
}

void Evaluator::probe(const ObjectResult& obj, const LibraryModel& m,
                      const Eigen::Isometry3d& truth, const ProcessedScene& ps,
                      int index) {
    const auto& M = m.rec;
    const Eigen::Isometry3d inv = truth.inverse();
    const KdTree mtree(M.points.points);
    const double res = std::max(M.resolution_m, ps.resolution_m);
    std::vector<int> on;
    std::vector<int> truev;
    for (Eigen::Index i = 0; i < ps.points.size(); ++i) {
        const Eigen::Vector3d q = inv * ps.points.points.row(i).transpose();
        const Neighbor nb = mtree.nearest_within(q, res);
        if (nb.index < 0) continue;
        const Eigen::Vector3d n =
            inv.linear() * ps.points.normals.row(i).transpose();
        if (n.dot(M.points.normals.row(nb.index).transpose()) < 0.8) continue;
        on.push_back(int(i));
        truev.push_back(int(nb.index));
    }
    if (on.empty()) return;
    const std::size_t step = std::max<std::size_t>(1, on.size() / 80);
    OrientedPoints bases;
    std::vector<int> tv;
    std::vector<int> rows;
    for (std::size_t i = 0; i < on.size(); i += step) rows.push_back(int(i));
    bases.points.resize(Eigen::Index(rows.size()), 3);
    bases.normals.resize(Eigen::Index(rows.size()), 3);
    for (std::size_t k = 0; k < rows.size(); ++k) {
        bases.points.row(Eigen::Index(k)) =
            ps.points.points.row(on[std::size_t(rows[k])]);
        bases.normals.row(Eigen::Index(k)) =
            ps.points.normals.row(on[std::size_t(rows[k])]);
        tv.push_back(truev[std::size_t(rows[k])]);
    }
    OrientedPoints only;
    only.points.resize(Eigen::Index(on.size()), 3);
    only.normals.resize(Eigen::Index(on.size()), 3);
    for (std::size_t k = 0; k < on.size(); ++k) {
        only.points.row(Eigen::Index(k)) = ps.points.points.row(on[k]);
        only.normals.row(Eigen::Index(k)) = ps.points.normals.row(on[k]);
    }
    // The bases' normals replaced by the true model normals (posed), and
    // the angle between the two.
    OrientedPoints true_bases = bases;
    std::vector<double> normal_err;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const Eigen::Vector3d tn =
            truth.linear() * M.points.normals.row(tv[k]).transpose();
        normal_err.push_back(
            std::acos(std::clamp(
                tn.dot(bases.normals.row(Eigen::Index(k)).transpose()), -1.0,
                1.0)) * 180.0 / std::numbers::pi);
        true_bases.normals.row(Eigen::Index(k)) = tn.transpose();
    }
    std::sort(normal_err.begin(), normal_err.end());
    fmt::print("probe scene {} {} normal error median {:.1f} deg, p90 {:.1f}\n",
               index, m.name, normal_err[normal_err.size() / 2],
               normal_err[normal_err.size() * 9 / 10]);
    // The scene's images, then images of the object's own points alone
    // (no clutter in the support), then the scene's with true base normals.
    for (int pass = 0; pass < 3; ++pass) {
        const SpinImageGenerator gen =
            pass == 1 ? SpinImageGenerator(only, M.params)
                     : SpinImageGenerator(ps.points, M.params);
        const SpinStack S = gen.compute_stack(pass == 2 ? true_bases : bases, 1);
        const SimilarityMatrix C = similarity_matrix(S, M.stack, {}, 1);
        int top1 = 0, top5 = 0, top50 = 0, n = 0;
        for (Eigen::Index a = 0; a < C.rows(); ++a) {
            // The true point's neighbourhood: vertices within 1 resolution.
            const Eigen::Vector3d t =
                M.points.points.row(tv[std::size_t(a)]).transpose();
            float best_true = -INFINITY;
            for (const auto& nb : mtree.radius(t, M.resolution_m))
                best_true = std::max(best_true, C(a, nb.index));
            int rank = 0;
            for (Eigen::Index j = 0; j < C.cols(); ++j)
                rank += C(a, j) > best_true;
            ++n;
            top1 += rank < 1;
            top5 += rank < 5;
            top50 += rank < 50;
        }
        fmt::print(
            "probe scene {} {} occl {:.2f} {}: {} points on it, {} probed: "
            "true point rank 0: {}, < 5: {}, < 50: {}\n",
            index, m.name, obj.occlusion,
            pass == 1 ? "object alone" : pass == 2 ? "true normals" : "scene",
            on.size(), n, top1, top5, top50);
    }
}

const Recognizer& Evaluator::recognizer(const std::vector<int>& models) {
    auto it = cache_.find(models);
    if (it != cache_.end()) return it->second;
    if (cache_.size() >= 8) cache_.clear();  // bounded memory
    std::vector<RecognitionModel> rm;
    for (int i : models) rm.push_back(library_[std::size_t(i)].rec);
    RecognizeParams p;
    p.threads = o_.threads;
    p.keep_correspondences = true;
    apply_overrides(p, o_.set);
    return cache_.emplace(models, Recognizer(std::move(rm), p)).first->second;
}

}  // namespace artisan::eval
