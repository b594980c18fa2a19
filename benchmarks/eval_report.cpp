#include "eval_report.h"

#include <fmt/format.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>

#include "artisan/core/error.h"
#include "eval_scene.h"

namespace artisan::eval {
namespace {

using nlohmann::json;

double median(std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double mean(const std::vector<double>& v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

std::string verdict(bool ok) { return ok ? "PASS" : "MISS"; }

std::string percent(int num, int den) {
    return den ? fmt::format("{:.1f} %", 100.0 * num / den) : "-";
}

struct Bin {
    const char* label;
    double lo, hi;
};

constexpr Bin kBins[] = {{"< 50 % (outside the targets)", -1.0, 0.5},
                         {"50-70 %", 0.5, 0.7},
                         {"70-80 %", 0.7, 0.8},
                         {"80-90 %", 0.8, 0.9},
                         {"90-100 %", 0.9, 1.01}};

json margin_json(double z) {
    return std::isfinite(z) ? json(z) : json(nullptr);
}

json pose_json(const Eigen::Isometry3d& T) {
    json rows = json::array();
    for (int r = 0; r < 4; ++r) {
        json row = json::array();
        for (int c = 0; c < 4; ++c) row.push_back(T.matrix()(r, c));
        rows.push_back(row);
    }
    return rows;
}

/// Totals over the scenes.
struct Tally {
    int scenes = 0;
    std::vector<double> occl, t_err, r_err, res, pts;
    std::vector<double> st_design, st_sim, st_proc, st_spin, st_match, st_group,
        st_verify, st_total;
    int fp = 0, dup = 0, objects = 0, correct = 0, removed = 0;
    std::map<int, int> subsamples;  ///< sub-sampling -> scenes
    int amb = 0, amb_pose = 0, amb_alt = 0, amb_place = 0, amb_none = 0;
    SiteInfo site;  ///< summed over the site-layout scenes
    int skids = 0;
};

Tally tally(const std::vector<SceneResult>& results) {
    Tally t;
    t.scenes = int(results.size());
    for (const auto& r : results) {
        for (const auto& a : r.ambiguous) {
            ++t.amb;
            if (a.object < 0)
                ++t.amb_none;
            else if (a.pose_right)
                ++t.amb_pose;
            else if (a.alternative_right)
                ++t.amb_alt;
            else
                ++t.amb_place;
        }
        t.removed += int(r.scene.removed.size());
        t.fp += r.false_positives;
        t.dup += r.duplicates;
        t.res.push_back(1e3 * r.resolution_m);
        ++t.subsamples[r.subsample];
        t.pts.push_back(r.scene_points);
        t.st_design.push_back(r.design_s);
        t.st_sim.push_back(r.simulate_s);
        t.st_proc.push_back(r.process_s);
        t.st_spin.push_back(r.timing.spin);
        t.st_match.push_back(r.timing.match);
        t.st_group.push_back(r.timing.group);
        t.st_verify.push_back(r.timing.verify);
        t.st_total.push_back(r.recognition_s());
        for (const auto& ob : r.objects) {
            ++t.objects;
            t.correct += ob.correct;
            t.occl.push_back(ob.occlusion);
            if (ob.correct) {
                t.t_err.push_back(1e3 * ob.error.translation_m);
                t.r_err.push_back(ob.error.rotation_deg);
            }
        }
        const SiteInfo& s = r.scene.site_info;
        t.skids += s.skid;
        t.site.shapes.insert(t.site.shapes.end(), s.shapes.begin(),
                             s.shapes.end());
        t.site.shapes_in_front += s.shapes_in_front;
        t.site.small_clutter += s.small_clutter;
        t.site.small_between += s.small_between;
        t.site.pipes += s.pipes;
        t.site.touching_pairs += s.touching_pairs;
    }
    return t;
}

int thread_count(const Options& o) {
    return o.threads > 0 ? o.threads
                         : int(tbb::global_control::active_value(
                               tbb::global_control::max_allowed_parallelism));
}

double min_of(const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

double max_of(const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

/// "auto (1 in 40 scene(s), 2 in 10 scene(s))" or the fixed sub-sampling.
std::string subsample_text(const Options& o, const Tally& t) {
    if (o.subsample > 0) return std::to_string(o.subsample);
    std::string k = "auto (";
    for (const auto& [sub, n] : t.subsamples)
        k += fmt::format("{}{} in {} scene(s)", k.size() > 6 ? ", " : "", sub,
                         n);
    return k + ")";
}

/// What the recognizer is given besides the scene (end of the layout
/// paragraph).
std::string models_given_text(const Options& o) {
    return fmt::format(
        "{}{}",
        o.detail_surface == "cad" ? ", with the CAD meshes as detailed surfaces"
                                  : "",
        (o.subsample == 0 ? o.detail_subsample > 0 : o.uses_detail(o.subsample))
            ? fmt::format(", turns compared on the scan processed at "
                          "sub-sampling {} too",
                          o.detail_subsample)
            : std::string());
}

/// The scanner, as the header's first paragraph names it.
std::string scanner_text(const ScannerPreset& scanner) {
    if (scanner.name == "perceptron") {
        const LaserScannerParams lp = scanner.sensor.laser_params();
        return fmt::format(
            "simulated laser scanner {}x{}, {:g} deg, default "
            "noise",
            lp.width_px, lp.height_px, lp.fov_h_deg);
    }
    return fmt::format("simulated scanner preset {} ({}), its noise",
                       scanner.name, scanner.description);
}

/// The layout paragraph of the site layout.
std::string site_text(const RunInfo& info, const Tally& t) {
    std::map<std::string, int> shapes;
    for (const auto& s : t.site.shapes) ++shapes[s];
    std::string list;
    for (const auto& [name, n] : shapes)
        list += fmt::format("{}{} {}", list.empty() ? "" : ", ", name, n);
    return fmt::format(
        "Site layout: 3-5 library models close together (bounding boxes "
        "touching, within 1 cm, or 5-30 cm apart; {} touching pair(s) in "
        "all), upright or on a side, some of them on a common skid ({} "
        "scene(s) with one); clutter that is not in the library around, "
        "between and in front of them: clutter shapes of {} ({} placed, {} "
        "of them in front: {}), {} boxes and standing cylinders ({} within "
        "the models' footprint), {} lying pipe(s). Occluders (boxes, standing "
        "cylinders) in front of some models are sized by noise-free trial "
        "scans to aim at 70-80, 80-90 or 90-95 percent occlusion; the other "
        "models are hidden only by each other and the clutter. {} model(s) "
        "still over {:.0f} percent occluded were taken out of their scenes "
        "(not visible; they stay among the recognizer's models). The scanner "
        "sees the CAD meshes; the recognizer gets the remeshed models{}.\n",
        t.site.touching_pairs, t.skids, info.clutter_label,
        int(t.site.shapes.size()), t.site.shapes_in_front,
        list.empty() ? "none" : list, t.site.small_clutter,
        t.site.small_between, t.site.pipes, t.removed, 100 * kMaxOcclusion,
        models_given_text(*info.options));
}

void print_header(const RunInfo& info, const Tally& t, int threads) {
    const Options& o = *info.options;
    const int scenes = t.scenes;
    const bool site = o.layout == "site";
    const std::string layout =
        site ? site_text(info, t)
             : fmt::format(
                   "Occluders (boxes, standing cylinders) in front of the "
                   "models are sized by noise-free trial scans to aim at "
                   "70-80, 80-90 or 90-95 percent occlusion (or none); scenes "
                   "whose index is a multiple of {} put a model that one "
                   "view hides less than {:.0f} percent of in front, "
                   "unoccluded (only those reach the 50-70 bin); {} model(s) "
                   "still over {:.0f} percent occluded were taken out of "
                   "their scenes (not visible; they stay among the "
                   "recognizer's models). The scanner sees the CAD meshes; "
                   "the recognizer gets the remeshed models{}.\n",
                   kOpenFrontEvery, 100 * kOpenModelOcclusion, t.removed,
                   100 * kMaxOcclusion, models_given_text(o));
    fmt::print(
        "## Recognition evaluation\n\n"
        "{} scenes (seeds {}..{}), {} {} each with {} other "
        "model(s) given to the recognizer; {}, median of {} frame(s); "
        "process_scene defaults, whole image, subsample {}; RecognizeParams "
        "defaults; {} thread(s).\n"
        "Scene resolution {:.2f} mm median ({:.2f}-{:.2f}), {:.0f} scene "
        "points median; models built in {:.1f} s; whole run {:.0f} s.\n"
        "{}"
        "A detection is correct when its model is right and its pose is "
        "within {:g} deg and {:g} cm (smallest over the model's "
        "symmetries).\n\n",
        scenes, o.seed + Seed(o.first),
        o.seed + Seed(o.first + std::max(scenes - 1, 0)), site ? "3-5" : "1-3",
        info.library_label, o.others, scanner_text(*info.scanner), o.frames,
        subsample_text(o, t), threads, median(t.res), min_of(t.res),
        max_of(t.res), median(t.pts), info.models_s, info.run_s, layout,
        kMaxRotationDeg, 100 * kMaxTranslationM);
}

/// The table of rates by occlusion bin; returns whether its targets are met.
bool print_bins(const std::vector<SceneResult>& results, const Targets& tg,
                const Tally& t, json& summary) {
    fmt::print(
        "| occlusion | objects | recognized | rate | target | |\n"
        "|---|---|---|---|---|---|\n");
    bool all_pass = true;
    for (std::size_t bi = 0; bi < std::size(kBins); ++bi) {
        const Bin& b = kBins[bi];
        const double goal = tg.bin_rate[bi];
        int n = 0, k = 0;
        for (const auto& r : results)
            for (const auto& ob : r.objects)
                if (ob.occlusion >= b.lo && ob.occlusion < b.hi) {
                    ++n;
                    k += ob.correct;
                }
        std::string target = "-", v;
        if (goal >= 0) {
            target = fmt::format(">= {:.0f} %", 100 * goal);
            const bool ok = n > 0 && double(k) / n >= goal;
            v = verdict(ok);
            all_pass = all_pass && ok;
        }
        fmt::print("| {} | {} | {} | {} | {} | {} |\n", b.label, n, k,
                   percent(k, n), target, v);
        summary["bins"].push_back({{"bin", b.label},
                                   {"objects", n},
                                   {"correct", k},
                                   {"rate", n ? double(k) / n : 0.0}});
    }
    fmt::print("| all | {} | {} | {} | | |\n\n", t.objects, t.correct,
               percent(t.correct, t.objects));
    return all_pass;
}

/// The table of false positives, pose errors and time; returns whether its
/// targets are met.
bool print_measures(const Targets& tg, const Tally& t, int threads) {
    const double fp_rate = t.scenes ? double(t.fp) / t.scenes : 0.0;
    const double t_med = median(t.t_err), r_med = median(t.r_err);
    const double total_mean = mean(t.st_total);
    auto within = [&](double v, double goal) {
        return tg.inclusive ? v <= goal : v < goal;
    };
    const char* rel = tg.inclusive ? "<=" : "<";
    const bool fp_ok = fp_rate <= tg.false_positives_per_scene,
               t_ok = within(t_med, tg.translation_mm),
               r_ok = within(r_med, tg.rotation_deg),
               s_ok = within(total_mean, tg.seconds);
    fmt::print(
        "| measure | value | target | |\n|---|---|---|---|\n"
        "| false positives per scene | {:.3f} ({} in {} scenes; {} duplicate "
        "correct detections not counted) | <= {:g} | {} |\n"
        "| median translation error of correct detections | {:.2f} mm | {} "
        "{:g} "
        "mm | {} |\n"
        "| median rotation error of correct detections | {:.2f} deg | {} {:g} "
        "deg | {} |\n"
        "| recognition s/scene (process+spin+match+group+verify), mean | "
        "{:.3f} s | {} {:g} s ({} thread(s)) | {} |\n"
        "| reported as ambiguous in their turn (not detections) | {}: at an "
        "object of their model {} (the pose right {}, an alternative right "
        "{}, neither {}), at none {} | | |\n\n",
        fp_rate, t.fp, t.scenes, t.dup, tg.false_positives_per_scene,
        verdict(fp_ok), t_med, rel, tg.translation_mm, verdict(t_ok), r_med,
        rel, tg.rotation_deg, verdict(r_ok), total_mean, rel, tg.seconds,
        threads, verdict(s_ok), t.amb, t.amb - t.amb_none, t.amb_pose,
        t.amb_alt, t.amb_place, t.amb_none);
    return fp_ok && t_ok && r_ok && s_ok;
}

void print_stages(const Tally& t) {
    auto stage = [](const char* name, const std::vector<double>& v) {
        fmt::print("| {} | {:.3f} | {:.3f} | {:.3f} |\n", name, mean(v),
                   median(v),
                   v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
    };
    fmt::print("| stage | mean s/scene | median | max |\n|---|---|---|---|\n");
    stage("process", t.st_proc);
    stage("spin", t.st_spin);
    stage("match", t.st_match);
    stage("group", t.st_group);
    stage("verify", t.st_verify);
    stage("total (recognition)", t.st_total);
    stage("scene design: occluder trial scans (not counted)", t.st_design);
    stage("simulation (not counted)", t.st_sim);
    fmt::print("\n");
}

void print_models(const std::vector<SceneResult>& results,
                  const std::vector<LibraryModel>& library, json& summary) {
    fmt::print(
        "| model | resolution | one view hides | objects | recognized | rate | "
        "mean occlusion | median error (correct) | false positives |\n"
        "|---|---|---|---|---|---|---|---|---|\n");
    summary["models"] = json::array();
    for (std::size_t m = 0; m < library.size(); ++m) {
        int n = 0, k = 0, mfp = 0;
        std::vector<double> oc, te, re;
        for (const auto& r : results) {
            for (const auto& ob : r.objects)
                if (ob.model == int(m)) {
                    ++n;
                    k += ob.correct;
                    oc.push_back(ob.occlusion);
                    if (ob.correct) {
                        te.push_back(1e3 * ob.error.translation_m);
                        re.push_back(ob.error.rotation_deg);
                    }
                }
            for (const auto& d : r.detections)
                mfp += d.false_positive && d.d.name == library[m].name;
        }
        fmt::print(
            "| {} | {:.1f} mm | {:.0f} % | {} | {} | {} | {:.1f} % | {} "
            "| {} |\n",
            library[m].name, 1e3 * library[m].rec.resolution_m,
            100 * library[m].single_view_occlusion, n, k, percent(k, n),
            100 * mean(oc),
            te.empty()
                ? std::string("-")
                : fmt::format("{:.1f} mm, {:.2f} deg", median(te), median(re)),
            mfp);
        summary["models"].push_back({{"model", library[m].name},
                                     {"objects", n},
                                     {"correct", k},
                                     {"false_positives", mfp}});
    }
}

}  // namespace

Targets targets_named(const std::string& name) {
    if (name == "issue4")
        return {"issue4", {-1, 0.95, 0.80, -1, -1}, 0.1, 5.0, 1.0, 1.0, false};
    if (name == "heldout")
        return {"heldout", {-1, 0.95, 0.85, 0.50, -1}, 0.05, 3.0, 0.5, 1.0,
                true};
    throw InputError("unknown targets '" + name + "': issue4 or heldout");
}

void print_scene_line(const SceneResult& r, std::ostream& os) {
    std::string objs;
    for (const auto& o : r.objects)
        objs += fmt::format(" {}({:.0f}%{}{})", o.name, 100 * o.occlusion,
                            o.correct    ? " ok"
                            : o.detected ? " wrong pose"
                                         : " missed",
                            o.correct ? fmt::format(" {:.1f}mm {:.2f}deg",
                                                    1e3 * o.error.translation_m,
                                                    o.error.rotation_deg)
                                      : "");
    os << fmt::format(
        "scene {:3} seed {:<5} res {:.1f} mm, {:6} pts:{}; {} FP; {:.2f} s "
        "(process {:.2f}, spin {:.2f}, match {:.2f}, group {:.2f}, verify "
        "{:.2f}; simulate {:.2f})\n",
        r.scene.index, r.scene.seed, 1e3 * r.resolution_m, r.scene_points, objs,
        r.false_positives, r.recognition_s(), r.process_s, r.timing.spin,
        r.timing.match, r.timing.group, r.timing.verify, r.simulate_s);
}

void print_verbose(const SceneResult& r,
                   const std::vector<LibraryModel>& library) {
    print_scene_line(r, std::cout);
    std::string given;
    for (int i : r.scene.recognizer_models)
        given += " " + library[std::size_t(i)].name;
    fmt::print(
        "    view {:.2f} m at {:.0f} deg elevation, {} occluders, {} other "
        "clutter; recognizer "
        "given:{}; {} sampled, {} correspondences, {} hypotheses\n",
        r.scene.distance_m, r.scene.elevation_deg,
        int(r.scene.occluders.size()), int(r.scene.clutter.size()) - 1, given,
        r.sampled_points, r.correspondences, r.hypotheses);
    for (std::size_t i = 0; i < r.objects.size(); ++i) {
        const auto& o = r.objects[i];
        fmt::print(
            "    object {} {:<7} {:<7} occlusion {:.3f} ({} px, occluder "
            "level {}): {}",
            i, o.name, o.posture, o.occlusion, o.pixels, o.occluder_level,
            o.correct    ? "correct"
            : o.detected ? "wrong pose"
                         : "missed");
        if (o.detection >= 0)
            fmt::print(", best detection {} error {:.1f} mm {:.2f} deg{}",
                       o.detection, 1e3 * o.error.translation_m,
                       o.error.rotation_deg,
                       o.error.symmetric ? " (symmetry)" : "");
        fmt::print("\n");
        if (o.best_hypothesis >= 0)
            fmt::print(
                "      closest hypothesis {}: {:.1f} mm {:.2f} deg, {} corr, "
                "matched {:.3f}, fate {}\n",
                o.best_hypothesis, 1e3 * o.hypothesis_error.translation_m,
                o.hypothesis_error.rotation_deg, o.hypothesis_correspondences,
                o.hypothesis_matched, o.hypothesis_fate);
        fmt::print(
            "      truth pose verifies to matched {:.3f} rms {:.1f} mm; true "
            "correspondences {} selected, {} filtered\n",
            o.truth_matched, 1e3 * o.truth_rms_m, o.true_selected,
            o.true_filtered);
    }
    for (std::size_t j = 0; j < r.detections.size(); ++j) {
        const auto& d = r.detections[j];
        fmt::print(
            "    detection {} {:<7} score {:.3f} matched {:.3f} rms {:.1f} mm "
            "group {}: {}\n",
            j, d.d.name, d.d.score, d.d.matched_fraction, 1e3 * d.d.rms_m,
            d.d.correspondences,
            d.false_positive ? "FALSE POSITIVE"
            : d.duplicate ? fmt::format("duplicate of object {}", d.correct_for)
                          : fmt::format("object {}", d.correct_for));
        if (!d.false_positive) continue;
        // What it lies on: the scene objects nearest the posed model's
        // centroid (their size is their bounding box).
        const auto& lib = library[std::size_t(
            r.scene.recognizer_models[std::size_t(d.d.model)])];
        const Eigen::Vector3d c =
            r.scene.sensor_to_world * d.d.model_to_scene *
            Eigen::Vector3d(lib.rec.points.points.colwise().mean().transpose());
        std::vector<std::pair<double, std::string>> near;
        for (const SceneObject& o : r.scene.objects()) {
            if (o.name == "floor") continue;
            const Points3 v = mesh_vertices(o.mesh);
            const Eigen::Vector3d size =
                (v.colwise().maxCoeff() - v.colwise().minCoeff()).transpose();
            const Points3 w =
                (v * o.model_to_world.linear().transpose()).rowwise() +
                o.model_to_world.translation().transpose();
            const double dist =
                (w.rowwise() - c.transpose()).rowwise().norm().minCoeff();
            near.push_back(
                {dist, fmt::format("{} ({:.0f} x {:.0f} x {:.0f} mm) {:.0f} mm",
                                   o.name, 1e3 * size.x(), 1e3 * size.y(),
                                   1e3 * size.z(), 1e3 * dist)});
        }
        std::sort(near.begin(), near.end());
        std::string text;
        for (std::size_t k = 0; k < std::min<std::size_t>(2, near.size()); ++k)
            text += (k ? ", " : "") + near[k].second;
        fmt::print("      nearest vertices: {}\n", text);
    }
    for (const auto& a : r.ambiguous)
        fmt::print(
            "    ambiguous {:<7} matched {:.3f}, turn margin z {:.2f}, {} "
            "alternatives: {}\n",
            a.d.name, a.d.matched_fraction, a.d.turn_margin_z,
            a.d.turn_alternatives.size(),
            a.object < 0   ? "at no object"
            : a.pose_right ? fmt::format("object {}, the pose right", a.object)
            : a.alternative_right
                ? fmt::format("object {}, an alternative right", a.object)
                : fmt::format("object {}, no turn right", a.object));
    for (const auto& ms : r.model_stats)
        fmt::print(
            "    model {:<7} {} selected, {} filtered, {} groups verified, "
            "best matched {:.3f} rms {:.1f} mm\n",
            ms.name, ms.selected, ms.filtered, ms.groups,
            ms.best_matched_fraction, 1e3 * ms.best_rms_m);
    for (const auto& rm : r.scene.removed)
        fmt::print("    removed {} (occlusion {:.3f}: not visible)\n",
                   library[std::size_t(rm.model)].name, rm.occlusion);
}

json scene_json(const SceneResult& r,
                const std::vector<LibraryModel>& library) {
    json j = {{"index", r.scene.index},
              {"seed", r.scene.seed},
              {"sensor_to_world", pose_json(r.scene.sensor_to_world)},
              {"distance_m", r.scene.distance_m},
              {"elevation_deg", r.scene.elevation_deg},
              {"occluders", int(r.scene.occluders.size())},
              {"other_clutter", int(r.scene.clutter.size()) - 1},
              {"trial_scans", r.scene.trial_scans},
              {"recognizer_models", json::array()},
              {"resolution_m", r.resolution_m},
              {"subsample", r.subsample},
              {"noise_ratio", r.noise_ratio},
              {"scene_points", r.scene_points},
              {"sampled_points", r.sampled_points},
              {"correspondences", r.correspondences},
              {"hypotheses", r.hypotheses},
              {"false_positives", r.false_positives},
              {"duplicates", r.duplicates},
              {"timing_s",
               {{"scene_design", r.design_s},
                {"simulate", r.simulate_s},
                {"process", r.process_s},
                {"spin", r.timing.spin},
                {"match", r.timing.match},
                {"group", r.timing.group},
                {"verify", r.timing.verify},
                {"recognize_wall", r.recognize_s},
                {"recognition", r.recognition_s()},
                {"recognizer_build", r.build_s}}},
              {"objects", json::array()},
              {"detections", json::array()}};
    for (int i : r.scene.recognizer_models)
        j["recognizer_models"].push_back(library[std::size_t(i)].name);
    if (r.scene.site) {
        const SiteInfo& si = r.scene.site_info;
        j["site"] = {{"skid", si.skid},
                     {"skid_height_m", si.skid_height_m},
                     {"shapes", si.shapes},
                     {"shapes_in_front", si.shapes_in_front},
                     {"small_clutter", si.small_clutter},
                     {"small_between", si.small_between},
                     {"pipes", si.pipes},
                     {"touching_pairs", si.touching_pairs}};
    }
    j["removed_invisible"] = json::array();
    for (const auto& rm : r.scene.removed)
        j["removed_invisible"].push_back(
            {{"model", library[std::size_t(rm.model)].name},
             {"occlusion", rm.occlusion}});
    j["recognizer_stats"] = json::array();
    for (const auto& ms : r.model_stats)
        j["recognizer_stats"].push_back(
            {{"model", ms.name},
             {"selected", ms.selected},
             {"filtered", ms.filtered},
             {"groups", ms.groups},
             {"best_matched_fraction", ms.best_matched_fraction},
             {"best_rms_m", ms.best_rms_m}});
    for (const auto& o : r.objects) {
        json jo = {{"model", o.name},
                   {"posture", o.posture},
                   {"occluder_level", o.occluder_level},
                   {"open_front", o.open_front},
                   {"shiny", o.shiny},
                   {"occlusion", o.occlusion},
                   {"pixels", o.pixels},
                   {"detected", o.detected},
                   {"correct", o.correct},
                   {"detection", o.detection}};
        if (r.scene.site) {
            const Placement& pl =
                r.scene.placements[std::size_t(&o - r.objects.data())];
            jo["on_skid"] = pl.on_skid;
            jo["gap_m"] = pl.gap_m;
        }
        if (o.best_hypothesis >= 0)
            jo["closest_hypothesis"] = {
                {"index", o.best_hypothesis},
                {"rotation_error_deg", o.hypothesis_error.rotation_deg},
                {"translation_error_m", o.hypothesis_error.translation_m},
                {"correct", is_correct(o.hypothesis_error)},
                {"fate", o.hypothesis_fate},
                {"correspondences", o.hypothesis_correspondences},
                {"matched_fraction", o.hypothesis_matched}};
        jo["true_correspondences"] = {{"selected", o.true_selected},
                                      {"filtered", o.true_filtered}};
        jo["truth_verified"] = {{"matched_fraction", o.truth_matched},
                                {"rms_m", o.truth_rms_m}};
        if (o.detection >= 0) {
            jo["rotation_error_deg"] = o.error.rotation_deg;
            jo["translation_error_m"] = o.error.translation_m;
            jo["symmetric"] = o.error.symmetric;
        }
        j["objects"].push_back(jo);
    }
    j["verified"] = json::array();
    for (const auto& [vh, obj, err, res] : r.verified) {
        const Detection& d = vh.pose;
        j["verified"].push_back(
            {{"model", d.name},
             {"fate", to_string(vh.fate)},
             {"correct_for_object", obj},
             {"matched_fraction", d.matched_fraction},
             {"rms_resolutions", d.rms_m / res},
             {"correspondences", d.correspondences},
             {"free_space_conflict", d.free_space_conflict},
             {"symmetric_turn_deg", d.symmetric_turn_deg},
             {"thickness_resolutions", d.support_thickness_m / res},
             {"flat_continuation", d.flat_continuation},
             {"flat_enclosed", d.flat_enclosed},
             {"flat_free_space_conflict", d.flat_free_space_conflict},
             {"below_plane", d.below_plane},
             {"resolution_m", res},
             {"rotation_error_deg", err ? err->rotation_deg : -1.0},
             {"translation_error_m", err ? err->translation_m : -1.0}});
    }
    for (const auto& d : r.detections)
        j["detections"].push_back(
            {{"model", d.d.name},
             {"model_to_scene", pose_json(d.d.model_to_scene)},
             {"score", d.d.score},
             {"matched_fraction", d.d.matched_fraction},
             {"rms_m", d.d.rms_m},
             {"correspondences", d.d.correspondences},
             {"symmetric_turn_deg", d.d.symmetric_turn_deg},
             {"place_rival", d.d.place_rival},
             {"place_margin_z", margin_json(d.d.place_margin_z)},
             {"turn_margin_z", margin_json(d.d.turn_margin_z)},
             {"correct_for_object", d.correct_for},
             {"duplicate", d.duplicate},
             {"false_positive", d.false_positive}});
    j["ambiguous"] = json::array();
    for (const auto& a : r.ambiguous)
        j["ambiguous"].push_back(
            {{"model", a.d.name},
             {"model_to_scene", pose_json(a.d.model_to_scene)},
             {"matched_fraction", a.d.matched_fraction},
             {"turn_margin_z", margin_json(a.d.turn_margin_z)},
             {"place_rival", a.d.place_rival},
             {"place_margin_z", margin_json(a.d.place_margin_z)},
             {"alternatives", a.d.turn_alternatives.size()},
             {"object", a.object},
             {"pose_right", a.pose_right},
             {"alternative_right", a.alternative_right}});
    return j;
}

json report(const std::vector<SceneResult>& results,
            const std::vector<LibraryModel>& library, const RunInfo& info) {
    const Options& o = *info.options;
    const Tally t = tally(results);
    const int threads = thread_count(o);
    const Targets tg = targets_named(o.targets);
    print_header(info, t, threads);
    json summary = {{"scenes", t.scenes},
                    {"objects", t.objects},
                    {"correct", t.correct},
                    {"false_positives", t.fp},
                    {"duplicates", t.dup},
                    {"removed_invisible", t.removed},
                    {"ambiguous",
                     {{"reported", t.amb},
                      {"pose_right", t.amb_pose},
                      {"alternative_right", t.amb_alt},
                      {"at_object_neither_right", t.amb_place},
                      {"at_no_object", t.amb_none}}},
                    {"bins", json::array()}};
    bool all_pass = print_bins(results, tg, t, summary);
    all_pass = print_measures(tg, t, threads) && all_pass;
    print_stages(t);
    print_models(results, library, summary);
    fmt::print("\nall targets: {}\n", all_pass ? "PASS" : "MISS");

    const double fp_rate = t.scenes ? double(t.fp) / t.scenes : 0.0;
    summary["false_positives_per_scene"] = fp_rate;
    summary["median_translation_error_m"] = median(t.t_err) * 1e-3;
    summary["median_rotation_error_deg"] = median(t.r_err);
    summary["timing_mean_s"] = {
        {"scene_design", mean(t.st_design)}, {"simulate", mean(t.st_sim)},
        {"process", mean(t.st_proc)},        {"spin", mean(t.st_spin)},
        {"match", mean(t.st_match)},         {"group", mean(t.st_group)},
        {"verify", mean(t.st_verify)},       {"recognition", mean(t.st_total)}};
    summary["all_targets_met"] = all_pass;
    if (tg.name != "issue4") summary["targets"] = tg.name;
    return summary;
}

}  // namespace artisan::eval
