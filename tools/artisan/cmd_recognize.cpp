// artisan recognize --db DB --scene SCENE-FILE (--models a,b | --all):
// find library models in a range scan with spin images, print each detection
// and its pose; --truth compares with the ground truth of `artisan scan`;
// --png draws the models found over the shaded scan (Figure 10 of the Artisan
// paper).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "artisan/commands.h"
#include "artisan/library_index_store.h"
#include "artisan/core/error.h"
#include "artisan/core/units.h"
#include "artisan/mesh/mesh.h"
#include "artisan/mesh/mesh_io.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/overlay.h"
#include "artisan/pose/pose_error.h"
#include "artisan/recognition/explain.h"
#include "artisan/recognition/recognize.h"
#include "artisan/scene/choose_subsample.h"
#include "artisan/scene/estimate_range_noise.h"
#include "artisan/record_run.h"
#include "artisan/scene_input.h"
#include "artisan/workspace_scene.h"
#include "common/cli.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct RecognizeCmd {
    std::string db, scene, json_out, png, mesh_out, truth, stack, explain;
    std::vector<std::string> set;  ///< RecognizeParams fields, NAME=VALUE
    bool hypotheses = false;
    std::vector<std::string> models;
    bool all = false;
    Seed seed = 1;
    int threads = 0;
    double scene_fraction = RecognizeParams{}.selection.scene_fraction;
    double second_pass = RecognizeParams{}.second_pass.fraction;
    bool no_regroup = false;  ///< SecondPassParams::regroup_unexplained off
    /// Sub-sampling of the scene the near-symmetric turns are compared on,
    /// when finer than --subsample (0 = on the recognized scene).
    int detail_subsample = 1;
    std::string detail_surface = "cad";  ///< "cad" or "remeshed"
    std::string index = "auto";          ///< "auto", "on" or "off"
    int max_verified = -1;               ///< -1 = kIndexMaxVerified with the index, all without
    IndexQueryParams query;
    ProcessOptions process;
    std::string workspace;         ///< record the run in this workspace file
    std::int64_t workspace_run = 0;  ///< complete this begun run (artisan serve)
};

/// One ground-truth object of truth.json (written by `artisan scan`).
struct TruthObject {
    std::string model;
    Eigen::Isometry3d model_to_sensor = Eigen::Isometry3d::Identity();
    double occlusion = 0;
    bool detected = false;  ///< a correct detection was matched to it
    /// a model reported ambiguous in its turn lies within 2 cm of it
    bool ambiguous = false;
};

std::vector<TruthObject> read_truth(const std::string& path) {
    std::ifstream is(path);
    if (!is) throw FormatError(path + ": cannot open the truth file");
    std::vector<TruthObject> out;
    try {
        const json j = json::parse(is);
        for (const json& o : j.at("objects")) {
            if (o.value("clutter", false)) continue;
            TruthObject t;
            t.model = o.at("model").get<std::string>();
            const json& m = o.at("model_to_sensor");
            if (!m.is_array() || m.size() != 4)
                throw FormatError(path + ": model_to_sensor of '" + t.model +
                                  "' is not a 4x4 matrix");
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c)
                    t.model_to_sensor.matrix()(r, c) =
                        m.at(std::size_t(r)).at(std::size_t(c)).get<double>();
            t.occlusion = o.value("occlusion", 0.0);
            out.push_back(std::move(t));
        }
    } catch (const json::exception& e) {
        throw FormatError(path +
                          ": not a truth file of `artisan scan`: " + e.what());
    }
    return out;
}

/// A turn margin z, null when infinite (the model has no near-symmetric turns
/// to tell apart).
json margin_json(double z) {
    return std::isfinite(z) ? json(z) : json(nullptr);
}

/// "37.2 deg about (0.12, -0.34, 0.93)".
std::string format_rotation(const Eigen::Matrix3d& R) {
    const Eigen::AngleAxisd aa(R);
    const Eigen::Vector3d a = aa.axis();
    return fmt::format("{:.1f} deg about ({:.3f}, {:.3f}, {:.3f})",
                       rad_to_deg(aa.angle()), a.x(), a.y(), a.z());
}

/// The stack of `rec` to recognize with: the one stored under `key`, or the
/// first. \throws InputError listing the stored keys when `key` matches none
const modeldb::StackRecord& choose_stack(const modeldb::ModelRecord& rec,
                                         const std::string& key,
                                         const std::string& db) {
    if (rec.stacks.empty())
        throw InputError(
            fmt::format("{}: model '{}' has no spin stack", db, rec.info.name));
    if (key.empty()) return rec.stacks.front();
    std::vector<std::string> keys;
    for (const auto& s : rec.stacks) {
        if (params_key(s.params) == key) return s;
        keys.push_back("'" + params_key(s.params) + "'");
    }
    throw InputError(fmt::format(
        "{}: model '{}' has no stack '{}' (stored: {}; see `artisan db show {} "
        "--db {}`)",
        db, rec.info.name, key, fmt::join(keys, ", "), rec.info.name, db));
}

/// Hypotheses verified per pass with the library index (--max-verified):
/// over a library most models gather a few chance hypotheses.
constexpr int kIndexMaxVerified = 256;

/// Models the recognizer loaded (all, without the library index).
std::size_t loaded_models(const Recognizer& r) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < r.models().size(); ++k) n += r.loaded(k);
    return n;
}

/// The stored library index as the recognizer's correspondence source, over
/// `names` (all of its models or some); null when --index auto finds none
/// or a stale one (the models' own stacks are compared instead).
/// \throws InputError with --index on when there is no current index
std::shared_ptr<const CorrespondenceSource> index_source(const modeldb::ModelDatabase& db,
                                                         const RecognizeCmd& o,
                                                         const std::vector<std::string>& names,
                                                         const CorrespondenceParams& outliers,
                                                         std::int64_t& built_at) {
    const auto t0 = Clock::now();
    bool stale = false;
    std::optional<modeldb::LibraryIndexRecord> rec = db.load_index(std::nullopt, &stale);
    if (!rec || stale) {
        const std::string why =
            !rec ? fmt::format("{} has no library index", o.db)
                 : fmt::format("the library index of {} is stale (built at revision {}, the "
                               "library is at {})",
                               o.db, rec->built_at_revision, db.library_revision());
        if (o.index == "on")
            throw InputError(why + "; run `artisan index build --db " + o.db + "`");
        if (rec)
            std::cerr << why << ": comparing every model's own stack instead (run `artisan "
                                "index build --db "
                      << o.db << "`)\n";
        return nullptr;
    }
    built_at = rec->built_at_revision;
    bool rebuilt = false;
    LibraryIndex index = make_index(*rec, &rebuilt);
    std::vector<int> to_recognizer(rec->models.size(), -1), wanted;
    for (std::size_t k = 0; k < rec->models.size(); ++k) {
        const auto it = std::find(names.begin(), names.end(), rec->models[k]);
        if (it == names.end()) continue;
        to_recognizer[k] = int(it - names.begin());
        wanted.push_back(int(k));
    }
    if (wanted.size() != names.size())
        throw InputError(fmt::format("{}: the library index lacks a model looked for; run "
                                     "`artisan index build --db {}`",
                                     o.db, o.db));
    if (wanted.size() < rec->models.size()) index = index.subset(wanted, index_build_params(*rec));
    std::cerr << fmt::format(
        "library index {}: {} rows of {} components over {} of its {} models{} ({:.2f} s)\n",
        params_key(rec->params), index.projections().rows(), index.pca().dims(), wanted.size(),
        rec->models.size(), rebuilt ? ", its kd-trees built again" : "", seconds_since(t0));
    return std::make_shared<IndexCorrespondences>(
        std::make_shared<const LibraryIndex>(std::move(index)), rec->params,
        IndexQueryParams{.neighbours = o.query.neighbours,
                         .checks = o.query.checks,
                         .distribution_sample = o.query.distribution_sample,
                         .correspondence = outliers},
        std::move(to_recognizer));
}

int run_recognize(const RecognizeCmd& o) {
    if (o.all && !o.models.empty())
        throw UsageError(
            "recognize: give either --models a,b,... or --all, "
            "not both");
    if (!o.all && o.models.empty())
        throw UsageError(
            "recognize: give the models to look for: --models "
            "a,b,... or --all");
    const ProcessSceneParams process_params =
        resolve(o.process);  // a malformed --roi is a usage error
    const bool json_stdout = o.json_out == "-";
    std::ostream& report = std::cout;
    const auto t_start = Clock::now();

    // The models: check the names before any heavy work.
    if (!std::filesystem::exists(o.db))
        throw DatabaseError(o.db + ": no such database file");
    modeldb::ModelDatabase db(o.db, {.create = false, .read_only = true});
    const std::vector<modeldb::ModelInfo> library = db.list();
    std::vector<std::string> names;
    if (o.all) {
        if (library.empty())
            throw InputError(o.db +
                             ": the database has no models to recognize "
                             "(add some with `artisan import`)");
        for (const auto& m : library) names.push_back(m.name);
    } else {
        for (const auto& n : o.models) {
            if (n.empty())
                throw UsageError("--models: empty model name in the list");
            if (std::find(names.begin(), names.end(), n) == names.end())
                names.push_back(n);
        }
        for (const auto& n : names)
            if (!db.find(n)) {
                std::vector<std::string> available;
                for (const auto& m : library) available.push_back(m.name);
                throw InputError(fmt::format(
                    "model '{}' is not in {} (available: {})", n, o.db,
                    available.empty()
                        ? std::string("none")
                        : fmt::format("{}", fmt::join(available, ", "))));
            }
    }

    // A recorded run's scan must lie inside the workspace's directory.
    if (!o.workspace.empty())
        workspace_relative(std::filesystem::absolute(o.workspace).parent_path(), o.scene);

    // The scene, read as `artisan process` reads it.
    const SceneInput in = read_scene_input(o.scene);
    if (!o.png.empty() && !in.image && !in.cloud)
        throw InputError(fmt::format(
            "--png draws the scan from its pixel grid: give a range image or an "
            "organized scan (.arimg, organized .pcd, Stanford range-grid .ply); "
            "{} is a mesh without one",
            o.scene));

    RecognizeParams params;
    params.seed = o.seed;
    params.threads = o.threads;
    params.selection.scene_fraction = o.scene_fraction;
    params.second_pass.fraction = o.second_pass;
    params.second_pass.regroup_unexplained = !o.no_regroup;
    for (const auto& kv : o.set) {
        const auto eq = kv.find('=');
        double v = 0;
        try {
            if (eq == std::string::npos) throw std::invalid_argument(kv);
            std::size_t used = 0;
            v = std::stod(kv.substr(eq + 1), &used);
            if (used != kv.size() - eq - 1) throw std::invalid_argument(kv);
        } catch (const std::exception&) {
            throw UsageError("--set " + kv + ": expected NAME=NUMBER, e.g. "
                             "acceptance.free_space.max_conflict=0.1");
        }
        set_field(params, kv.substr(0, eq), v);
    }

    // The library index, when the database has a current one.
    std::shared_ptr<const CorrespondenceSource> source;
    std::int64_t built_at = -1;  ///< the revision the index was built at
    // --stack chooses the models' own stacks: the index is then not used.
    if (o.index == "on" && !o.stack.empty())
        throw UsageError("--stack chooses the models' own stacks; it cannot go with --index on");
    if (o.index != "off" && o.stack.empty())
        source = index_source(db, o, names, params.matching.correspondence, built_at);
    const bool set_max_verified =
        std::any_of(o.set.begin(), o.set.end(), [](const std::string& kv) {
            return kv.rfind("hypotheses.max_verified=", 0) == 0;
        });
    if (o.max_verified >= 0)
        params.hypotheses.max_verified = o.max_verified;
    else if (source && !set_max_verified)
        params.hypotheses.max_verified = kIndexMaxVerified;
    std::vector<modeldb::ModelRecord> records(names.size());
    std::vector<RecognitionModel> models;
    // Near-symmetries stored by `artisan index build` for these parameters
    // are not found again (they are the same).
    ModelLoader loader;
    if (source) {
        // Headers: the models are loaded when the index's matches name them.
        for (const auto& n : names) {
            RecognitionModel m;
            m.name = n;
            m.resolution_m = db.find(n)->resolution_m;
            models.push_back(std::move(m));
        }
        loader = [&db, &records, &names, &o, &params, built_at,
                  spin = source->params()](std::size_t k) {
            // The index's point numbers hold for the models it was built from.
            if (db.library_revision() != built_at)
                throw DatabaseError(o.db + ": a model was added, replaced or removed during "
                                           "recognition; the library index is stale (run "
                                           "`artisan index build --db " + o.db + "`)");
            records[k] = db.load(names[k], false);
            RecognitionModel m =
                recognition_model(records[k], spin, {}, o.detail_surface == "cad");
            // Stored near-symmetries were found on the CAD surface.
            if (o.detail_surface == "cad")
                m.near_symmetries = stored_near_symmetries(db, names[k], params);
            return m;
        };
    } else {
        std::cerr << fmt::format("loading {} model(s) from {}...\n", names.size(), o.db);
        for (std::size_t k = 0; k < names.size(); ++k) {
            records[k] = db.load(names[k]);
            const modeldb::StackRecord& st = choose_stack(records[k], o.stack, o.db);
            models.push_back(recognition_model(records[k], st.params, st.images,
                                                        o.detail_surface == "cad"));
            if (o.detail_surface == "cad")
                models.back().near_symmetries = stored_near_symmetries(db, names[k], params);
        }
    }
    const double load_s = seconds_since(t_start);

    std::cerr << fmt::format("processing {}...\n", o.scene);
    auto t0 = Clock::now();
    // --subsample auto: the scan at full resolution tells the sub-sampling
    // that brings it nearest the models' resolution (a mesh has no grid).
    ProcessSceneParams pp = process_params;
    std::optional<ProcessedScene> full;
    /// What --subsample auto measured and chose.
    struct AutoSubsample {
        RangeNoise noise;
        SubsampleChoice choice;
    };
    std::optional<AutoSubsample> auto_subsample;
    if (pp.grid.subsample == 0) {
        pp.grid.subsample = 1;
        if (!in.mesh) {
            full = process_input(in, pp);
            std::vector<double> resolutions;
            for (const RecognitionModel& m : models) resolutions.push_back(m.resolution_m);
            const RangeNoise noise = estimate_range_noise(*in.cloud, {.roi = pp.grid.roi});
            const SubsampleChoice choice =
                choose_subsample(full->resolution_m, resolutions, noise.ratio,
                                 o.process.subsample_auto);
            pp.grid.subsample = choice.subsample;
            std::cerr << fmt::format(
                "sub-sampling {} (auto: range noise {} = {:.2f} x the {} pixel spacing "
                "asks for {}; the scan's resolution {} against the models' median {} "
                "allows {})\n",
                choice.subsample, format_length(noise.sigma_m), noise.ratio,
                format_length(noise.spacing_m), choice.for_noise,
                format_length(full->resolution_m),
                format_length(choice.median_model_resolution_m), choice.for_models);
            auto_subsample = AutoSubsample{noise, choice};
        }
    }
    const ProcessedScene scene = full && pp.grid.subsample == 1
                                     ? std::move(*full)
                                     : process_input(in, pp);
    // A sub-sampled range grid is processed again at the finer sub-sampling
    // for the turn tests (the full-resolution scan when it is that).
    std::optional<SceneDetail> detail;
    if (!in.mesh && o.detail_subsample > 0 && o.detail_subsample < pp.grid.subsample) {
        ProcessSceneParams dp = pp;
        dp.grid.subsample = o.detail_subsample;
        ProcessedScene fine =
            full && o.detail_subsample == 1 ? std::move(*full) : process_input(in, dp);
        detail = SceneDetail{.points = std::move(fine.points.points),
                             .resolution_m = fine.resolution_m};
        std::cerr << fmt::format(
            "scene detail for the turn tests (models with near-symmetric "
            "turns): sub-sampling {}, {} points (resolution {})\n",
            o.detail_subsample, detail->points.rows(),
            format_length(detail->resolution_m));
    }
    const double process_s = seconds_since(t0);

    t0 = Clock::now();
    const Recognizer recognizer(std::move(models), params, source, loader);
    const double prepare_s = seconds_since(t0);
    std::cerr << fmt::format(
        "recognizing {} model(s) in {} scene points (resolution {})...\n",
        names.size(), scene.points.size(), format_length(scene.resolution_m));
    const RecognitionResult result = recognizer.recognize(
        scene.points, scene.resolution_m, detail ? &*detail : nullptr,
        scene.surface.sensor_origin);

    // Ground truth: each detection against the nearest object of its model.
    std::optional<std::vector<TruthObject>> truth;
    struct Assessment {
        int truth = -1;  ///< index into *truth, -1 = no object of the model
        PoseError error;
        bool correct = false;
    };
    std::vector<Assessment> assessed(result.detections.size());
    std::vector<Assessment> assessed_ambiguous(result.ambiguous.size());
    if (!o.truth.empty()) {
        truth = read_truth(o.truth);
        auto assess = [&](const Detection& det) {
            const modeldb::ModelRecord& rec = records[std::size_t(det.model)];
            Assessment a;
            for (std::size_t t = 0; t < truth->size(); ++t) {
                if ((*truth)[t].model != det.name) continue;
                const PoseError e =
                    pose_error(det.model_to_scene, (*truth)[t].model_to_sensor,
                               rec.points.points, rec.info.resolution_m);
                const bool better = a.truth < 0 ||
                                    e.translation_m < a.error.translation_m ||
                                    (e.translation_m == a.error.translation_m &&
                                     e.rotation_deg < a.error.rotation_deg);
                if (better) {
                    a.truth = int(t);
                    a.error = e;
                }
            }
            a.correct = a.truth >= 0 && a.error.rotation_deg < 10.0 &&
                        a.error.translation_m < 0.02;
            return a;
        };
        for (std::size_t d = 0; d < result.detections.size(); ++d) {
            assessed[d] = assess(result.detections[d]);
            if (assessed[d].correct)
                (*truth)[std::size_t(assessed[d].truth)].detected = true;
        }
        for (std::size_t d = 0; d < result.ambiguous.size(); ++d) {
            const Assessment& a = assessed_ambiguous[d] =
                assess(result.ambiguous[d]);
            if (a.truth >= 0 && a.error.translation_m < 0.02)
                (*truth)[std::size_t(a.truth)].ambiguous = true;
        }
    }
    auto error_json = [](const Assessment& a) {
        return a.truth < 0 ? json(nullptr)
                           : json{{"rotation_deg", a.error.rotation_deg},
                                  {"translation_m", a.error.translation_m},
                                  {"symmetric", a.error.symmetric},
                                  {"correct", a.correct}};
    };

    // Outputs, now that recognition succeeded.
    if (!o.png.empty()) {
        std::vector<OverlayModel> drawn;
        auto draw = [&](const Detection& det, const std::string& label) {
            const modeldb::ModelRecord& rec = records[std::size_t(det.model)];
            drawn.push_back({label, mesh_vertices(rec.mesh),
                             mesh_faces(rec.mesh), det.model_to_scene});
        };
        for (const Detection& det : result.detections) draw(det, det.name);
        for (const Detection& det : result.ambiguous)
            draw(det, det.name + " (turn ambiguous)");
        const GridProjection grid = in.image ? GridProjection(*in.image)
                                             : GridProjection(*in.cloud);
        write_recognition_overlay(o.png, grid, scene.surface,
                                  scene.points.normals, drawn);
    }
    if (!o.mesh_out.empty()) {
        Eigen::Index nv = 0, nf = 0;
        for (const Detection& det : result.detections) {
            nv +=
                Eigen::Index(records[std::size_t(det.model)].mesh.n_vertices());
            nf += Eigen::Index(records[std::size_t(det.model)].mesh.n_faces());
        }
        Points3 V(nv, 3);
        Faces3 F(nf, 3);
        Eigen::Index v0 = 0, f0 = 0;
        for (const Detection& det : result.detections) {
            const Mesh& mesh = records[std::size_t(det.model)].mesh;
            const Points3 mv = mesh_vertices(mesh);
            const Faces3 mf = mesh_faces(mesh);
            for (Eigen::Index i = 0; i < mv.rows(); ++i)
                V.row(v0 + i) =
                    (det.model_to_scene * Eigen::Vector3d(mv.row(i)))
                        .transpose();
            F.middleRows(f0, mf.rows()) = mf.array() + int(v0);
            v0 += mv.rows();
            f0 += mf.rows();
        }
        write_ply(o.mesh_out, V, F);
    }

    const RecognitionTiming& tm = result.timing;
    if (!o.json_out.empty() || !o.workspace.empty()) {
        auto detection_json = [&](const Detection& det, const Assessment& a) {
            json j = {{"model", det.name},
                      {"pose", pose_to_json(det.model_to_scene)},
                      {"score", det.score},
                      {"matched_fraction", det.matched_fraction},
                      {"rms_m", det.rms_m},
                      {"correspondences", det.correspondences},
                      {"free_space_conflict", det.free_space_conflict},
                      {"symmetric_turn_deg", det.symmetric_turn_deg},
                      {"place_rival", det.place_rival},
                      {"place_margin_z", margin_json(det.place_margin_z)},
                      {"turn_margin_z", margin_json(det.turn_margin_z)}};
            if (truth) j["error"] = error_json(a);
            return j;
        };
        json dets = json::array();
        for (std::size_t d = 0; d < result.detections.size(); ++d)
            dets.push_back(detection_json(result.detections[d], assessed[d]));
        // Found in place, but the turn about a near-symmetry is not told:
        // the pose is `pose` or one of `alternatives`.
        json ambiguous = json::array();
        for (std::size_t d = 0; d < result.ambiguous.size(); ++d) {
            const Detection& det = result.ambiguous[d];
            json j = detection_json(det, assessed_ambiguous[d]);
            j["alternatives"] = json::array();
            for (const auto& T : det.turn_alternatives)
                j["alternatives"].push_back(pose_to_json(T));
            ambiguous.push_back(std::move(j));
        }
        json stats = json::array();
        for (const ModelRecognitionStats& m : result.models)
            stats.push_back({{"model", m.name},
                             {"selected", m.selected},
                             {"filtered", m.filtered},
                             {"groups", m.groups},
                             {"best_matched_fraction", m.best_matched_fraction},
                             {"best_rms_m", m.best_rms_m}});
        json out = {
            {"scene", o.scene},
            {"detections", dets},
            {"ambiguous", ambiguous},
            {"timing_s",
             {{"process", process_s},
              {"spin", tm.spin},
              {"match", tm.match},
              {"group", tm.group},
              {"verify", tm.verify},
              {"load_models", tm.load}}},
            {"db", o.db},
            {"models", names},
            {"seed", o.seed},
            {"scene_points", result.scene_points},
            {"sampled_points", result.sampled_points},
            {"scene_resolution_m", scene.resolution_m},
            {"subsample", pp.grid.subsample},
            {"subsample_auto",
             auto_subsample
                 ? json{{"range_noise_m", auto_subsample->noise.sigma_m},
                        {"pixel_spacing_m", auto_subsample->noise.spacing_m},
                        {"noise_ratio", auto_subsample->noise.ratio},
                        {"for_noise", auto_subsample->choice.for_noise},
                        {"for_models", auto_subsample->choice.for_models},
                        {"median_model_resolution_m",
                         auto_subsample->choice.median_model_resolution_m}}
                 : json(nullptr)},
            {"detail_points",
             detail ? json(detail->points.rows()) : json(nullptr)},
            {"detail_resolution_m",
             detail ? json(detail->resolution_m) : json(nullptr)},
            {"correspondences", result.correspondences},
            {"hypotheses", result.hypotheses},
            {"model_stats", stats},
            {"other_timing_s", {{"load", load_s}, {"prepare", prepare_s}}}};
        if (truth) {
            json missed = json::array();
            for (const auto& t : *truth)
                if (!t.detected && std::find(names.begin(), names.end(),
                                             t.model) != names.end())
                    missed.push_back({{"model", t.model},
                                      {"occlusion", t.occlusion},
                                      {"reported_ambiguous", t.ambiguous}});
            out["truth"] = o.truth;
            out["missed"] = missed;
        }
        if (!o.workspace.empty()) {
            const json run_params = {{"seed", o.seed},
                                     {"scene_fraction", o.scene_fraction},
                                     {"second_pass", o.second_pass},
                                     {"index", o.index},
                                     {"process", process_params_json(pp)},
                                     {"set", o.set}};
            const modeldb::RunRecord run = record_run(
                {o.workspace, o.workspace_run}, o.scene,
                o.process.roi.empty() ? std::nullopt : std::optional(pp.grid.roi), o.db,
                o.all ? std::string("*") : fmt::format("{}", fmt::join(names, ",")), run_params,
                out);
            std::cerr << fmt::format("recorded as run {} in {}\n", run.id, o.workspace);
        }
        if (json_stdout) {
            std::cout << out.dump(2) << "\n";
        } else if (!o.json_out.empty()) {
            std::ofstream os(o.json_out);
            if (!(os << out.dump(2) << "\n"))
                throw FormatError(o.json_out +
                                  ": cannot write the JSON report");
        }
    }
    if (!o.explain.empty()) {
        json hyps = json::array();
        for (std::size_t i = 0; i < result.verified.size(); ++i) {
            const VerifiedHypothesis& h = result.verified[i];
            const Detection& d = h.pose;
            const RecognitionModel& M = recognizer.models()[std::size_t(d.model)];
            const std::vector<TestReading> readings = acceptance_readings(
                h, M.resolution_m, scene.resolution_m, recognizer.params());
            json tests = json::array();
            for (const TestReading& r : readings)
                tests.push_back({{"test", r.test},
                                 {"unit", r.unit},
                                 {"value", std::isfinite(r.value) ? json(r.value)
                                                                  : json(nullptr)},
                                 {"bar", r.bar},
                                 {"relation", r.relation},
                                 {"passed", r.passed ? json(*r.passed) : json(nullptr)}});
            json refused_by = nullptr;
            if (const TestReading* r = refusing_reading(readings, h.fate))
                refused_by = r->test;
            else if (h.fate != Fate::accepted)
                refused_by = std::string(to_string(h.fate));
            json j = {{"index", i},
                      {"model", d.name},
                      {"pass", d.pass},
                      {"pose", pose_to_json(d.model_to_scene)},
                      {"correspondences", d.correspondences},
                      {"matched_fraction", d.matched_fraction},
                      {"rms_m", d.rms_m},
                      {"score", d.score},
                      {"fate", to_string(h.fate)},
                      {"stage", to_string(stage_of(h.fate))},
                      {"refused_by", refused_by},
                      {"tests", tests}};
            if (truth) {
                double best_rot = INFINITY, best_tr = INFINITY;
                for (const auto& t : *truth) {
                    if (t.model != d.name) continue;
                    const PoseError e = pose_error(d.model_to_scene, t.model_to_sensor,
                                                   M.points.points, M.resolution_m);
                    if (e.translation_m < best_tr) {
                        best_tr = e.translation_m;
                        best_rot = e.rotation_deg;
                    }
                }
                j["truth_error"] =
                    std::isfinite(best_tr)
                        ? json{{"rotation_deg", best_rot}, {"translation_m", best_tr}}
                        : json(nullptr);
            }
            hyps.push_back(std::move(j));
        }
        json params = json::object();
        for (const auto& [name, value] : fields(recognizer.params())) params[name] = value;
        json detections = json::array();
        for (const Detection& det : result.detections)
            detections.push_back({{"model", det.name},
                                  {"pose", pose_to_json(det.model_to_scene)},
                                  {"score", det.score},
                                  {"symmetric_turn_deg", det.symmetric_turn_deg},
                                  {"turn_margin_z", margin_json(det.turn_margin_z)},
                                  {"place_rival", det.place_rival},
                                  {"place_margin_z", margin_json(det.place_margin_z)}});
        const json out = {{"scene", o.scene},
                          {"db", o.db},
                          {"models", names},
                          {"scene_points", result.scene_points},
                          {"scene_resolution_m", scene.resolution_m},
                          {"subsample", pp.grid.subsample},
                          {"params", params},
                          {"detections", detections},
                          {"hypotheses", hyps}};
        std::ofstream os(o.explain);
        if (!(os << out.dump(2) << "\n"))
            throw FormatError(o.explain + ": cannot write the explanation");
    }
    if (json_stdout) return 0;  // stdout holds the JSON alone

    report << fmt::format(
        "{}: {} scene points (resolution {}), {} given spin images; {} "
        "correspondences, {} hypotheses verified\n",
        o.scene, result.scene_points, format_length(scene.resolution_m),
        result.sampled_points, result.correspondences, result.hypotheses);
    if (result.detections.empty()) report << "no detection\n";
    auto pose_line = [&](const Detection& det) {
        const Eigen::Vector3d t = det.model_to_scene.translation();
        return fmt::format(
            "{:<10} score {:.3f}  matched {:5.1f}%  rms {:.2f} mm  "
            "t ({:.3f}, {:.3f}, {:.3f}) m  rotation {}  ({} "
            "correspondences)\n",
            det.name, det.score, 100.0 * det.matched_fraction, det.rms_m * 1e3,
            t.x(), t.y(), t.z(), format_rotation(det.model_to_scene.linear()),
            det.correspondences);
    };
    for (std::size_t d = 0; d < result.detections.size(); ++d) {
        const Detection& det = result.detections[d];
        report << pose_line(det);
        if (truth) {
            const Assessment& a = assessed[d];
            if (a.truth < 0)
                report << fmt::format(
                    "           truth: no '{}' in {}: false detection\n",
                    det.name, o.truth);
            else
                report << fmt::format(
                    "           truth: rotation error {:.2f} deg, translation "
                    "error {:.1f} mm{}: {}\n",
                    a.error.rotation_deg, a.error.translation_m * 1e3,
                    a.error.symmetric ? " (up to a symmetry)" : "",
                    a.correct ? "correct" : "WRONG");
        }
    }
    for (std::size_t d = 0; d < result.ambiguous.size(); ++d) {
        const Detection& det = result.ambiguous[d];
        report << "ambiguous  " << pose_line(det)
               << fmt::format(
                      "           its turn is not told from {} other turn(s) "
                      "(margin z {:.2f}); not counted as a detection\n",
                      det.turn_alternatives.size(), det.turn_margin_z);
        if (truth) {
            const Assessment& a = assessed_ambiguous[d];
            if (a.truth < 0)
                report << fmt::format("           truth: no '{}' in {}\n",
                                      det.name, o.truth);
            else
                report << fmt::format(
                    "           truth: rotation error {:.2f} deg, translation "
                    "error {:.1f} mm\n",
                    a.error.rotation_deg, a.error.translation_m * 1e3);
        }
    }
    for (const ModelRecognitionStats& m : result.models)
        report << fmt::format(
            "  {:<10} {} correspondences selected, {} after filtering, {} "
            "group(s) verified; best hypothesis matched {:.1f}%, rms {:.2f} "
            "mm\n",
            m.name, m.selected, m.filtered, m.groups,
            100.0 * m.best_matched_fraction, m.best_rms_m * 1e3);
    if (o.hypotheses) {
        report << fmt::format("{} hypotheses verified:\n",
                              result.verified.size());
        for (const auto& h : result.verified) {
            const auto& d = h.pose;
            std::string err;
            if (truth) {
                double best_rot = INFINITY, best_tr = INFINITY;
                for (const auto& t : *truth) {
                    if (t.model != d.name) continue;
                    const auto& M = recognizer.models()[std::size_t(d.model)];
                    const PoseError e =
                        pose_error(d.model_to_scene, t.model_to_sensor,
                                   M.points.points, M.resolution_m);
                    if (e.translation_m < best_tr) {
                        best_tr = e.translation_m;
                        best_rot = e.rotation_deg;
                    }
                }
                err = std::isfinite(best_tr)
                          ? fmt::format("  truth {:.1f} deg {:.1f} mm",
                                        best_rot, best_tr * 1e3)
                          : "  truth: not in scene";
            }
            report << fmt::format(
                "  {:10} matched {:5.1f}%  rms {:5.2f} mm  free-space "
                "{:4.2f}  group {:3}  {}{}\n",
                d.name, 100.0 * d.matched_fraction, d.rms_m * 1e3,
                d.free_space_conflict, d.correspondences,
                to_string(h.fate), err);
        }
    }
    if (truth) {
        int correct = 0, objects = 0;
        for (const auto& a : assessed) correct += a.correct;
        for (const auto& t : *truth) {
            const bool searched =
                std::find(names.begin(), names.end(), t.model) != names.end();
            objects += searched;
            if (!t.detected && searched)
                report << fmt::format(
                    "missed     {} (occlusion {:.2f}){}\n", t.model,
                    t.occlusion,
                    t.ambiguous ? "; found in place, reported ambiguous" : "");
        }
        report << fmt::format(
            "truth: {} of {} objects of the searched models found correctly, "
            "{} detection(s) wrong\n",
            std::count_if(truth->begin(), truth->end(),
                          [](const TruthObject& t) { return t.detected; }),
            objects, int(result.detections.size()) - correct);
    }
    report << fmt::format("timing  load     {:8.3f} s\n", load_s)
           << fmt::format("        process  {:8.3f} s\n", process_s)
           << fmt::format("        prepare  {:8.3f} s\n", prepare_s)
           << fmt::format("        spin     {:8.3f} s\n", tm.spin)
           << fmt::format("        match    {:8.3f} s\n", tm.match)
           << (source ? fmt::format("        load     {:8.3f} s ({} of {} models loaded)\n",
                                    tm.load, loaded_models(recognizer), names.size())
                      : std::string())
           << fmt::format("        group    {:8.3f} s\n", tm.group)
           << fmt::format("        verify   {:8.3f} s\n", tm.verify);
    for (const std::string* f : {&o.json_out, &o.png, &o.mesh_out, &o.explain})
        if (!f->empty()) report << "wrote " << *f << "\n";
    return 0;
}

}  // namespace

void add_recognize_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<RecognizeCmd>();
    CLI::App* s = app.add_subcommand(
        "recognize",
        "find library models in a range scan with spin images (poses in the "
        "sensor frame, m)");
    s->add_option("--db", o->db, "model database file")->required();
    s->add_option("--scene", o->scene,
                  "scene file: .arimg range image, organized .pcd, or .ply "
                  "mesh (sensor frame, m)")
        ->required();
    s->add_option("--models", o->models,
                  "models to look for, comma-separated (or use --all)")
        ->delimiter(',');
    s->add_flag("--all", o->all, "look for every model of the database");
    s->add_option("--stack", o->stack,
                  "spin stack to use, by its key (e.g. \"bin=0.004000000m "
                  "w=15 angle=60deg\", see `artisan db show`); default: the "
                  "first stored");
    s->add_option("--seed", o->seed, "seed of the scene point selection")
        ->capture_default_str();
    s->add_option("--threads", o->threads,
                  "threads (0 = all cores; results do not depend on it)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1024));
    s->add_option("--scene-fraction", o->scene_fraction,
                  "share of scene points given spin images (0..1]")
        ->capture_default_str()
        ->check(CLI::Range(1e-6, 1.0));
    s->add_option("--second-pass", o->second_pass,
                  "share of the scene points no detection explains given spin "
                  "images in a second pass (0 = none: the pass only regroups "
                  "the first pass's points, see --no-regroup; 0.1 finds more "
                  "objects at high occlusion, about 25 percent slower, as "
                  "measured without the flange and other models of "
                  "revolution, which it now also looks for)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    s->add_flag("--no-regroup", o->no_regroup,
                "with --second-pass 0, no second pass at all: the first "
                "pass's correspondences that no detection explains are not "
                "grouped again (the regroup adds no spin images, about 0.1 s "
                "per scene)");
    add_process_options(s, o->process, /*automatic_subsample=*/true);
    s->add_option("--detail-subsample", o->detail_subsample,
                  "with --subsample k > 1 on a range grid, compare each "
                  "detection's near-symmetric turns (a fan's blade pitches) on "
                  "the scene processed again at this finer sub-sampling, "
                  "where small parts such as struts and bolt holes show "
                  "(0 = on the recognized scene)")
        ->capture_default_str()
        ->check(CLI::Range(0, 64));
    s->add_option("--detail-surface", o->detail_surface,
                  "model surface the turns are compared against: cad (the "
                  "imported mesh stored in the database; the remeshed one "
                  "when none is stored) or remeshed")
        ->capture_default_str()
        ->check(CLI::IsMember({"cad", "remeshed"}));
    s->add_option("--index", o->index,
                  "matching through the database's library index (`artisan index build`): "
                  "auto = when it is current, else every model's own stack; on = fail without "
                  "a current one; off = compare with every model's own stack")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "on", "off"}));
    s->add_option("--max-verified", o->max_verified,
                  "hypotheses of all models verified per pass, those whose quick screen "
                  "(model vertices landing on alike scene surface) matches most; 0 = all "
                  "(default: " + std::to_string(kIndexMaxVerified) +
                      " with the library index, all without)")
        ->check(CLI::Range(0, 1000000));
    s->add_option("--index-neighbours", o->query.neighbours,
                  "with the index: nearest library images looked at per scene image")
        ->capture_default_str()
        ->check(CLI::Range(1, 100000));
    s->add_option("--index-checks", o->query.checks,
                  "with the index: kd-tree leaves visited per scene image (more = nearer exact)")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000000));
    s->add_flag("--hypotheses", o->hypotheses,
                "list every verified pose hypothesis and why it was accepted "
                "or refused (with --truth: its error)");
    s->add_option("--explain", o->explain,
                  "write every verified hypothesis as JSON to this file: model, "
                  "pose, correspondences, matched fraction, RMS, each acceptance "
                  "test with its value and bar, its fate and the stage and test "
                  "that refused it, and the parameters used");
    s->add_option("--set", o->set,
                  "override a recognizer parameter by its path, NAME=VALUE "
                  "(repeatable; e.g. acceptance.free_space.max_conflict=0.1; the "
                  "names and values in force are listed by --explain)");
    s->add_option("--truth", o->truth,
                  "ground truth (truth.json of `artisan scan`): print each "
                  "detection's rotation (deg) and translation (mm) error and "
                  "the missed objects");
    s->add_option("--workspace", o->workspace,
                  "record the run in this workspace file (created when missing; the scene "
                  "must lie in its directory): the scan, region, parameters and every "
                  "detection, pending the operator's decision (`artisan world`, `artisan "
                  "serve`)");
    s->add_option("--workspace-run", o->workspace_run,
                  "complete this run already begun in the workspace (used by `artisan serve`)")
        ->needs("--workspace")
        ->group("");
    s->add_option("--json", o->json_out,
                  "write the detections as JSON to this file ('-' = stdout, "
                  "instead of the report)");
    s->add_option("--png", o->png,
                  "write the scan, shaded, with each model found drawn as a "
                  "wireframe (a scan with a pixel grid: .arimg, organized .pcd, "
                  "range-grid .ply)");
    s->add_option("--mesh-out", o->mesh_out,
                  "write the meshes of the models found, posed in the sensor "
                  "frame (m), as one PLY");
    actions.emplace_back(s, [o] { return run_recognize(*o); });
}

}  // namespace artisan::tools
