// Recognition evaluation (issue 4, section 3): a benchmark, never a test. It
// prints measurements next to their targets and asserts nothing.
//
// Random cluttered scenes, each seeded by base seed + index. The classic
// layout (the default, eval_scene.h): 1-3 distinct library models standing
// (or lying on a side) on a floor with random yaw, boxes and standing
// cylinders between the sensor and some of the models, and other clutter
// around them; the sensor looks down at 20-50 degrees from the scanner's
// stand-off + 0 to 1 m (1.5-2.5 m for the Perceptron). Each occluder aims at
// an occlusion bin of its model (70-80, 80-90 or 90-95 percent; Johnson and
// Hebert: 1 - visible surface area / total surface area): noise-free
// single-frame trial scans adjust its height by bisection. Models without an
// occluder keep their self-occlusion (60-80 percent for these hollow CAD
// models) plus whatever else is in front. Models that end up invisible (over
// 97 percent) are taken out of the scene. The site layout (`--layout site`,
// eval_site.h): 3-5 library models close together, touching or 5-30 cm
// apart, some on a common skid, among clutter shapes, boxes, cylinders and
// pipes around, between and in front of them.
//
// Each scene is scanned by a simulated scanner preset (`--scanner`, default
// the Perceptron-like laser scanner: 256 x 256, 30 degrees, default noise),
// `--frames` frames are median-filtered, the scan is processed with
// process_scene() (defaults, whole image) and recognized by a Recognizer
// (RecognizeParams defaults) given the models present plus `--others`
// others. A detection is correct when its model is right and its pose is
// within 10 degrees and 2 cm of the truth (pose_error(), aware of the
// model's symmetries); a detection correct for no object is a false
// positive.
//
// The models (`--library DIR`: DIR/models.json, default samples/models) are
// built as `artisan import` builds them (tools/artisan/build_model.cpp with
// the CLI defaults): import in the manifest's units, remesh_isotropic() with
// RemeshParams defaults (about 3000 vertices), plane fit normals, one spin
// stack with the bin size equal to the mesh resolution. The scanner sees the
// imported CAD meshes, not the remeshed models.
//
// Parts: eval_library (model sets), eval_scene (scenes, classic layout,
// occluder sizing), eval_site (site layout), eval_evaluator (one scene from
// design to score), eval_report (output). Scene ranges: docs/evaluation.md
// (scenes 1000-1199 of every combination are held out).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/sensor/scanner_presets.h"
#include "bench_inputs.h"
#include "eval_common.h"
#include "eval_evaluator.h"
#include "eval_library.h"
#include "eval_report.h"
#include "eval_scene.h"

namespace {

using namespace artisan;
using namespace artisan::eval;
using nlohmann::json;
namespace fs = std::filesystem;

/// Whether scene `index` is held out and its per-scene output withheld.
bool sealed(const Options& o, int index) {
    return !o.open_heldout && index >= kHeldOutFirst &&
           index < kHeldOutFirst + kHeldOutScenes;
}

fs::path library_dir(const Options& o) {
    return o.library.empty() ? bench::samples_dir() : fs::path(o.library);
}

/// The clutter shapes' directory (Options::clutter).
fs::path clutter_dir(const Options& o) {
    if (!o.clutter.empty()) return o.clutter;
    for (const ManifestEntry& e : read_manifest(library_dir(o)))
        if (e.role == "clutter") return library_dir(o);
    return bench::samples_dir().parent_path() / "heldout_models";
}

/// Builds the library models of the model set, each with its single-view
/// occlusion and adjacency (progress on stderr).
std::vector<LibraryModel> build_library(const Options& o,
                                        const ScannerPreset& scanner) {
    const fs::path dir = library_dir(o);
    std::vector<LibraryModel> library;
    const std::vector<ManifestEntry> captured =
        o.captured.empty() ? std::vector<ManifestEntry>{} : read_manifest(o.captured);
    for (const ManifestEntry& e : read_manifest(dir)) {
        if (e.role != "model") continue;
        std::cerr << fmt::format("building model {} ...", e.name) << std::flush;
        library.push_back(
            build_library_model(dir, e, o.threads, o.detail_surface == "cad",
                                {.surface_density = o.model_surface_density}));
        auto& m = library.back();
        for (const ManifestEntry& c : captured)
            if (c.name == m.name) {
                use_captured_model(m, o.captured, c, o.threads,
                                   {.surface_density = o.model_surface_density});
                std::cerr << " (captured)";
            }
        m.single_view_occlusion = single_view_occlusion(m, scanner);
        m.adjacency = vertex_adjacency(m.rec.faces, m.rec.points.size());
        std::cerr << fmt::format(
            " {} vertices, resolution {:.2f} mm, {:.1f} s; one view hides "
            "{:.0f} % of it\n",
            m.rec.points.size(), 1e3 * m.rec.resolution_m, m.build_s,
            100 * m.single_view_occlusion);
    }
    if (library.empty())
        throw InputError((dir / "models.json").string() +
                         ": no library models (role \"model\")");
    return library;
}

/// Each model's near-symmetries, found once for all the recognizers the
/// scenes need (not part of the per-scene time).
void find_near_symmetries(std::vector<LibraryModel>& library,
                          const Options& o) {
    std::vector<RecognitionModel> all;
    for (const auto& m : library) all.push_back(m.rec);
    RecognizeParams rp;
    rp.threads = o.threads;
    apply_overrides(rp, o.set);
    const Recognizer whole(std::move(all), rp);
    for (std::size_t k = 0; k < library.size(); ++k) {
        library[k].rec.near_symmetries = whole.near_symmetries(k);
        const auto& syms = whole.near_symmetries(k);
        if (syms.empty()) continue;
        std::string list;
        for (const auto& sy : syms)
            list += fmt::format(
                " {:.0f} deg about ({:.2f},{:.2f},{:.2f}) {:.3f}{};",
                sy.angle_deg, sy.axis.x(), sy.axis.y(), sy.axis.z(), sy.share,
                sy.exact ? " exact" : "");
        std::cerr << fmt::format("{}: {} near-symmetries{}{}\n",
                                 library[k].rec.name, syms.size(),
                                 whole.revolution_axis(k) ? " (ring)" : "",
                                 syms.size() > 12 ? "" : ":" + list);
    }
}

/// The --json document.
json run_json(const Options& o, const std::vector<LibraryModel>& library,
              const json& summary, const json& scenes) {
    json models = json::array();
    for (std::size_t k = 0; k < library.size(); ++k) {
        const auto& m = library[k];
        json sym = json::array();
        for (const auto& n : *m.rec.near_symmetries)
            sym.push_back({{"axis", {n.axis.x(), n.axis.y(), n.axis.z()}},
                           {"angle_deg", n.angle_deg},
                           {"share", n.share}});
        models.push_back({{"name", m.name},
                          {"vertices", m.rec.points.size()},
                          {"resolution_m", m.rec.resolution_m},
                          {"build_s", m.build_s},
                          {"single_view_occlusion", m.single_view_occlusion},
                          {"near_symmetries", sym}});
    }
    json doc = {{"config",
                 {{"scenes", o.scenes},
                  {"first", o.first},
                  {"seed", o.seed},
                  {"threads", o.threads},
                  {"others", o.others},
                  {"subsample", o.subsample},
                  {"frames", o.frames},
                  {"detail_surface", o.detail_surface},
                  {"model_surface_density", o.model_surface_density},
                  {"max_noise_ratio", o.max_noise_ratio},
                  {"detail_subsample", o.detail_subsample},
                  {"max_rotation_deg", kMaxRotationDeg},
                  {"max_translation_m", kMaxTranslationM}}},
                {"models", models},
                {"summary", summary},
                {"scenes", scenes}};
    // Options added with the model sets, scanners and layouts: recorded when
    // they are not their defaults (the default run's JSON is unchanged).
    json& config = doc["config"];
    if (!o.library.empty()) config["library"] = o.library;
    if (!o.captured.empty()) config["captured"] = o.captured;
    if (o.layout == "site") config["clutter"] = clutter_dir(o).string();
    if (o.scanner != "perceptron") config["scanner"] = o.scanner;
    if (o.layout != "classic") config["layout"] = o.layout;
    if (o.targets != "issue4") config["targets"] = o.targets;
    if (o.open_heldout) config["open_heldout"] = true;
    return doc;
}

int run(const Options& o) {
    std::unique_ptr<tbb::global_control> limit;
    if (o.threads > 0)
        limit = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism,
            std::size_t(o.threads));
    const int last = o.first + o.scenes - 1;
    const bool any_sealed = !o.open_heldout &&
                            o.first < kHeldOutFirst + kHeldOutScenes &&
                            last >= kHeldOutFirst;
    if (any_sealed && (o.verbose || o.probe || !o.dump_dir.empty()))
        throw InputError(fmt::format(
            "scenes {}-{} are held out (docs/evaluation.md): --verbose, "
            "--probe and --dump-dir show them one by one; only their summary "
            "is reported (--open-heldout once a change is fixed)",
            kHeldOutFirst, kHeldOutFirst + kHeldOutScenes - 1));
    const auto t_run = Clock::now();
    const ScannerPreset scanner = scanner_preset(o.scanner);
    auto t0 = Clock::now();
    std::vector<LibraryModel> library = build_library(o, scanner);
    find_near_symmetries(library, o);
    std::vector<ClutterShape> clutter;
    if (o.layout == "site") clutter = load_clutter_shapes(clutter_dir(o));
    const double models_s = seconds_since(t0);

    Evaluator ev(library, clutter, o, scanner);
    std::vector<SceneResult> results;
    json scenes = json::array();
    for (int i = o.first; i < o.first + o.scenes; ++i) {
        SceneResult r = ev.run(i);
        std::cerr << fmt::format("[{}/{}] ", i - o.first + 1, o.scenes);
        if (sealed(o, i)) {
            std::cerr << "held-out scene done\n";
        } else {
            print_scene_line(r, std::cerr);
            if (o.verbose) print_verbose(r, library);
            if (!o.json_path.empty()) scenes.push_back(scene_json(r, library));
        }
        results.push_back(std::move(r));
    }
    if (o.verbose) fmt::print("\n");
    RunInfo info;
    info.options = &o;
    info.scanner = &scanner;
    info.library_label =
        o.library.empty() ? "sample models" : "models of " + o.library;
    if (!o.captured.empty()) info.library_label += ", recognized with the captured models of " + o.captured;
    if (o.layout == "site") info.clutter_label = clutter_dir(o).string();
    info.models_s = models_s;
    info.run_s = seconds_since(t_run);
    const json summary = report(results, library, info);
    if (!o.json_path.empty()) {
        std::ofstream out(o.json_path);
        if (!out) throw InputError(o.json_path + ": cannot write");
        out << run_json(o, library, summary, scenes).dump(1) << "\n";
    }
    return 0;
}

/// Scene ranges, for --help (docs/evaluation.md).
std::string split_text() {
    return fmt::format(
        "Scene ranges (docs/evaluation.md), for every combination of "
        "--library, --scanner and --layout, at the default --seed 1: scenes "
        "0-{} are the tuning part (look at them one by one, tune on them; "
        "the default combination was tuned on 0-799); scenes {}-{} are held "
        "out: run them only to report their summary table, never with "
        "--verbose, --probe or --dump-dir, and without reading per-scene "
        "lines, until a change is fixed. Held-out scenes print no per-scene "
        "line and write no per-scene JSON record unless --open-heldout is "
        "given.",
        kHeldOutFirst - 1, kHeldOutFirst, kHeldOutFirst + kHeldOutScenes - 1);
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    CLI::App app{
        "Recognition evaluation: random cluttered scenes of the sample models "
        "(or another model set), scanned by the simulated laser scanner (or "
        "another scanner preset) and recognized; prints the recognition rate "
        "by occlusion, false positives, pose errors and timings next to the "
        "issue-4 targets (a benchmark: it asserts nothing)."};
    app.footer(split_text());
    app.add_option("--first", o.first,
                   "index of the first scene (scene i is seeded seed + i; "
                   "--first I --scenes 1 reruns scene I alone)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000000));
    app.add_option("--scenes", o.scenes, "number of scenes")
        ->capture_default_str()
        ->check(CLI::Range(1, 100000));
    app.add_option("--seed", o.seed, "base seed; scene i uses seed + i")
        ->capture_default_str();
    app.add_option("--threads", o.threads, "threads, 0 = all cores")
        ->capture_default_str()
        ->check(CLI::Range(0, 1024));
    app.add_option("--others", o.others,
                   "models not in the scene also given to the recognizer")
        ->capture_default_str()
        ->check(CLI::Range(0, 100));
    app.add_option(
           "--subsample", o.subsample,
           "scene grid sub-sampling (ProcessSceneParams grid.subsample); 0 = "
           "auto, as `artisan recognize`: nearest the models' median "
           "resolution")
        ->capture_default_str()
        ->check(CLI::Range(0, 16));
    app.add_option("--frames", o.frames,
                   "frames per scan, median-filtered per pixel")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    app.add_option("--json", o.json_path,
                   "write per-scene and per-object records to this file");
    app.add_option("--set", o.set,
                   "override a RecognizeParams field, NAME=VALUE (tuning; "
                   "repeatable)");
    app.add_flag("--probe", o.probe,
                 "diagnostic: where the true model point ranks for scene "
                 "points on each object");
    app.add_option("--detail-subsample", o.detail_subsample,
                   "as `artisan recognize`: with a coarser --subsample, "
                   "compare detections' near-symmetric turns on the scene "
                   "processed again at this sub-sampling (0 = on the "
                   "recognized scene)")
        ->capture_default_str()
        ->check(CLI::Range(0, 64));
    app.add_option("--detail-surface", o.detail_surface,
                   "as `artisan recognize`: the model surface the turns are "
                   "compared against, cad (the imported mesh) or remeshed")
        ->capture_default_str()
        ->check(CLI::IsMember({"cad", "remeshed"}));
    app.add_option("--max-noise-ratio", o.max_noise_ratio,
                   "as `artisan recognize`: with --subsample 0 (auto), the range noise, "
                   "in sample spacings, up to which a scan is not sub-sampled")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 100.0));
    app.add_option("--model-surface-density", o.model_surface_density,
                   "surface points per bin edge that fill the models' spin images "
                   "(ModelStackParams::surface_density; 0 = the vertices only)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 10.0));
    app.add_option("--dump-dir", o.dump_dir,
                   "diagnostic: write each processed scene's and model's "
                   "oriented points to this directory (x y z nx ny nz, m)")
        ->check(CLI::ExistingDirectory);
    app.add_option("--library", o.library,
                   "model set: DIR/models.json (the schema of "
                   "samples/models/models.json); entries of role \"model\" "
                   "(or none) are library models, each imported in its "
                   "manifest unit; role \"clutter\" shapes are clutter of "
                   "the site layout, never given to the recognizer (default: "
                   "samples/models)")
        ->check(CLI::ExistingDirectory);
    app.add_option("--captured", o.captured,
                   "captured models: DIR/models.json whose entries (with \"to_model\", the 4 x 4 "
                   "pose of the captured mesh in the library model's frame) replace what the "
                   "recognizer gets for the library models of the same names; the scenes still "
                   "show the CAD meshes (scripts/run-turntable-capture.sh)")
        ->check(CLI::ExistingDirectory);
    std::string scanners;
    for (const std::string& name : scanner_preset_names())
        scanners += "\n  " + name + ": " + scanner_preset(name).description;
    app.add_option("--scanner", o.scanner,
                   "scanner preset simulating each scene (sensor, noise, "
                   "stand-off: the scenes' sensor distance follows it):" +
                       scanners)
        ->capture_default_str()
        ->check(CLI::IsMember(scanner_preset_names()));
    app.add_option("--layout", o.layout,
                   "classic: 1-3 models apart, each with an occluder aimed at "
                   "an occlusion bin or none (the layout the recognizer was "
                   "tuned on); site: 3-5 models close together (touching or "
                   "5-30 cm apart, some on a common skid) among clutter "
                   "shapes, boxes, cylinders and pipes around, between and in "
                   "front of them")
        ->capture_default_str()
        ->check(CLI::IsMember({"classic", "site"}));
    app.add_option("--clutter", o.clutter,
                   "site layout: the clutter shapes (role \"clutter\") of "
                   "DIR/models.json (default: those of --library, or of "
                   "samples/heldout_models when it has none)")
        ->check(CLI::ExistingDirectory);
    app.add_option("--targets", o.targets,
                   "targets the report is measured against: issue4 (50-70 "
                   ">= 95 %, 70-80 >= 80 %, <= 0.1 false positives per "
                   "scene, median error < 5 mm and < 1 deg, < 1 s) or heldout "
                   "(50-70 >= 95 %, 70-80 >= 85 %, 80-90 >= 50 %, <= 0.05, <= "
                   "3 mm and <= 0.5 deg, <= 1 s)")
        ->capture_default_str()
        ->check(CLI::IsMember({"issue4", "heldout"}));
    app.add_flag("--open-heldout", o.open_heldout,
                 "allow per-scene output (lines, --verbose, --json records, "
                 "--probe, --dump-dir) for held-out scenes: only once the "
                 "change measured on them is fixed");
    app.add_flag("--verbose", o.verbose,
                 "print each scene's objects and detections");
    CLI11_PARSE(app, argc, argv);
    try {
        // --library samples/models is the default model set.
        std::error_code ec;
        if (!o.library.empty() &&
            fs::equivalent(o.library, bench::samples_dir(), ec))
            o.library.clear();
        return run(o);
    } catch (const std::exception& e) {
        std::cerr << "recognition_eval: " << e.what() << "\n";
        return 1;
    }
}