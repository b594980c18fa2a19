// End-to-end tests of `artisan recognize`: real binary, a small library
// imported from samples/models, a simulated scan of
// samples/scenes/valve_and_pump.json. Whether the detections are right is
// tested by the library's tests and the benchmark; here the command's
// contract: exit codes, messages, the JSON keys, the files it writes.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fixtures/cli.h"

namespace {

namespace fs = std::filesystem;
namespace fixtures = artisan::fixtures;

using fixtures::CliRun;
using fixtures::slurp;

fs::path tmp_dir() {
    static const fs::path d = fixtures::fresh_temp_dir("artisan_recognize_test_");
    return d;
}

CliRun run(const std::string& args) { return fixtures::run_artisan(tmp_dir(), args); }

std::string sample(const std::string& file) {
    return (fs::path(std::getenv("ARTISAN_SOURCE_DIR")) / "samples" / "models" /
            file)
        .string();
}

/// A library of valve, pump and flange (units of samples/models/models.json)
/// and a 3-frame scan of valve_and_pump.json, made once.
struct ScanSetup {
    std::string db, scan, truth, dir;
    bool ok = false;
};
const ScanSetup& scan_setup() {
    static ScanSetup s = [] {
        ScanSetup s;
        s.dir = (tmp_dir() / "scan").string();
        s.db = (tmp_dir() / "lib.db").string();
        s.scan = s.dir + "/scan.arimg";
        s.truth = s.dir + "/truth.json";
        for (const std::string& args :
             {"import " + sample("valve.stl") + " --unit mm -q --db " + s.db,
              "import " + sample("pump.dae") + " -q --db " + s.db,
              "import " + sample("flange.ply") + " --unit in -q --db " + s.db,
              std::string("scan ") + std::getenv("ARTISAN_SOURCE_DIR") +
                  "/samples/scenes/valve_and_pump.json --db " + s.db +
                  " --out " + s.dir + " --frames 3 --seed 1 --pcd"}) {
            const CliRun r = run(args);
            EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
            if (r.code != 0) return s;
        }
        s.ok = true;
        return s;
    }();
    return s;
}

TEST(RecognizeCli, HelpListsEveryOptionWithDefaults) {
    const CliRun h = run("recognize --help");
    ASSERT_EQ(h.code, 0);
    for (const char* flag : {"--db",
                             "--scene",
                             "--models",
                             "--all",
                             "--seed",
                             "--threads",
                             "--json",
                             "--png",
                             "--mesh-out",
                             "--truth",
                             "--stack",
                             "--roi",
                             "--subsample",
                             "--max-incidence",
                             "--min-patch",
                             "--scene-fraction",
                             "--second-pass",
                             "--no-regroup",
                             "--detail-subsample",
                             "--detail-surface",
                             "--explain",
                             "--set"})
        EXPECT_NE(h.out.find(flag), std::string::npos) << flag << "\n" << h.out;
    auto line_of = [&](const std::string& flag) {
        const auto at = h.out.find("\n  " + flag + " ");
        return at == std::string::npos
                   ? std::string()
                   : h.out.substr(at + 1, h.out.find('\n', at + 1) - at - 1);
    };
    EXPECT_NE(line_of("--seed").find("=1"), std::string::npos) << h.out;
    EXPECT_NE(line_of("--subsample").find("=auto"), std::string::npos) << h.out;
    EXPECT_NE(line_of("--threads").find("=0"), std::string::npos) << h.out;
    // Off by default: "=0" followed by a space or the line's end (not 0.1).
    const std::string sp = line_of("--second-pass");
    const auto at = sp.find("=0");
    ASSERT_NE(at, std::string::npos) << h.out;
    EXPECT_TRUE(at + 2 == sp.size() || sp[at + 2] == ' ') << sp;
    const std::string ds = line_of("--detail-subsample");
    const auto ds_at = ds.find("=1");
    ASSERT_NE(ds_at, std::string::npos) << h.out;
    EXPECT_TRUE(ds_at + 2 == ds.size() || ds[ds_at + 2] == ' ') << ds;
    EXPECT_NE(line_of("--detail-surface").find("=cad"), std::string::npos)
        << h.out;
    EXPECT_NE(run("--help").out.find("recognize"), std::string::npos);
}

TEST(RecognizeCli, UsageErrors) {
    // Checked before any file is opened.
    const CliRun none = run("recognize --db no.db --scene no.arimg");
    EXPECT_EQ(none.code, 2);
    EXPECT_NE(none.err.find("--models"), std::string::npos) << none.err;
    EXPECT_NE(none.err.find("--all"), std::string::npos) << none.err;
    const CliRun both =
        run("recognize --db no.db --scene no.arimg --models valve --all");
    EXPECT_EQ(both.code, 2);
    EXPECT_NE(both.err.find("--all"), std::string::npos) << both.err;
    EXPECT_EQ(run("recognize --scene no.arimg --all").code, 2);  // no --db
    EXPECT_EQ(run("recognize --db no.db --all").code, 2);        // no --scene
    EXPECT_EQ(
        run("recognize --db no.db --scene x.arimg --all --roi 1,2,3").code, 2);
    EXPECT_EQ(
        run("recognize --db no.db --scene x.arimg --all --second-pass 1.5")
            .code,
        2);
    EXPECT_EQ(
        run("recognize --db no.db --scene x.arimg --all --detail-surface fine")
            .code,
        2);
    EXPECT_EQ(
        run("recognize --db no.db --scene x.arimg --all --detail-subsample -1")
            .code,
        2);
    const CliRun nodb =
        run("recognize --db " + (tmp_dir() / "missing.db").string() +
            " --scene x.arimg --all");
    EXPECT_EQ(nodb.code, 1);
    EXPECT_NE(nodb.err.find("missing.db"), std::string::npos) << nodb.err;
}

TEST(RecognizeCli, InputErrorsNameTheCulprit) {
    const ScanSetup& s = scan_setup();
    ASSERT_TRUE(s.ok);
    // Unknown model: named, with the database and what it holds.
    const CliRun unknown = run("recognize --db " + s.db + " --scene " + s.scan +
                               " --models valve,gizmo");
    EXPECT_EQ(unknown.code, 1);
    EXPECT_NE(unknown.err.find("gizmo"), std::string::npos) << unknown.err;
    EXPECT_NE(unknown.err.find(s.db), std::string::npos) << unknown.err;
    EXPECT_NE(unknown.err.find("pump"), std::string::npos) << unknown.err;
    // Empty region of interest: the ROI error of scene processing.
    const CliRun roi = run("recognize --db " + s.db + " --scene " + s.scan +
                           " --models valve --roi 10,10,10,10");
    EXPECT_NE(roi.code, 0);
    EXPECT_NE(roi.err.find("region of interest"), std::string::npos) << roi.err;
    EXPECT_NE(roi.err.find("10,10,10,10"), std::string::npos) << roi.err;
    // Nothing left after processing.
    const CliRun empty = run("recognize --db " + s.db + " --scene " + s.scan +
                             " --models valve --min-patch 10000000");
    EXPECT_EQ(empty.code, 1);
    EXPECT_NE(empty.err.find("no vertices"), std::string::npos) << empty.err;
    // A stack key that is not stored: the stored keys are listed.
    const CliRun stack = run("recognize --db " + s.db + " --scene " + s.scan +
                             " --models valve --stack nonsense");
    EXPECT_EQ(stack.code, 1);
    EXPECT_NE(stack.err.find("nonsense"), std::string::npos) << stack.err;
    EXPECT_NE(stack.err.find("bin="), std::string::npos) << stack.err;
    // A missing scene file.
    const CliRun noscene = run("recognize --db " + s.db + " --scene " + s.dir +
                               "/nothing.arimg --all");
    EXPECT_EQ(noscene.code, 1);
    EXPECT_NE(noscene.err.find("nothing.arimg"), std::string::npos)
        << noscene.err;
    // --png needs a pixel grid: refused for a PLY scene mesh.
    const std::string ply = (tmp_dir() / "scene_mesh.ply").string();
    ASSERT_EQ(run("process " + s.scan + " --out " + ply).code, 0);
    const CliRun png =
        run("recognize --db " + s.db + " --scene " + ply +
            " --models valve --png " + (tmp_dir() / "never.png").string());
    EXPECT_EQ(png.code, 1);
    EXPECT_NE(png.err.find("--png"), std::string::npos) << png.err;
    EXPECT_FALSE(fs::exists(tmp_dir() / "never.png"));
    // An empty database with --all.
    const std::string empty_db = (tmp_dir() / "empty.db").string();
    fs::copy_file(s.db, empty_db);
    for (const char* m : {"valve", "pump", "flange"})
        ASSERT_EQ(run(std::string("db remove ") + m + " --db " + empty_db).code,
                  0);
    const CliRun nomodels =
        run("recognize --db " + empty_db + " --scene " + s.scan + " --all");
    EXPECT_EQ(nomodels.code, 1);
    EXPECT_NE(nomodels.err.find("no models"), std::string::npos)
        << nomodels.err;
}

TEST(RecognizeCli, JsonPngMeshAndTruth) {
    const ScanSetup& s = scan_setup();
    ASSERT_TRUE(s.ok);
    const fs::path json_path = tmp_dir() / "recognize.json",
                   png = tmp_dir() / "recognize.png",
                   ply = tmp_dir() / "found.ply";
    const CliRun r =
        run("recognize --db " + s.db + " --scene " + s.scan +
            " --roi 16,16,240,240 --models valve,pump,flange --subsample 1 --truth " +
            s.truth + " --json " + json_path.string() + " --png " +
            png.string() + " --mesh-out " + ply.string());
    ASSERT_EQ(r.code, 0) << r.err;
    // The human report: a line per detection (or "no detection"), timing.
    EXPECT_TRUE(r.out.find("score") != std::string::npos ||
                r.out.find("no detection") != std::string::npos)
        << r.out;
    for (const char* stage : {"process", "spin", "match", "group", "verify"})
        EXPECT_NE(r.out.find(stage), std::string::npos) << stage << r.out;

    const auto j = nlohmann::json::parse(slurp(json_path));
    EXPECT_EQ(j.at("scene"), s.scan);
    ASSERT_TRUE(j.at("detections").is_array());
    for (const char* k : {"process", "spin", "match", "group", "verify"}) {
        ASSERT_TRUE(j.at("timing_s").at(k).is_number()) << k;
        EXPECT_GE(j["timing_s"][k].get<double>(), 0.0) << k;
    }
    for (const auto& d : j["detections"]) {
        ASSERT_TRUE(d.at("model").is_string());
        EXPECT_TRUE(d["model"] == "valve" || d["model"] == "pump" ||
                    d["model"] == "flange")
            << d["model"];
        for (const char* k : {"score", "matched_fraction", "rms_m"})
            ASSERT_TRUE(d.at(k).is_number()) << k;
        EXPECT_GE(d["matched_fraction"].get<double>(), 0.0);
        EXPECT_LE(d["matched_fraction"].get<double>(), 1.0);
        EXPECT_GE(d["rms_m"].get<double>(), 0.0);
        const auto& pose = d.at("pose");
        ASSERT_TRUE(pose.is_array());
        ASSERT_EQ(pose.size(), 4u);
        Eigen::Matrix4d T;
        for (int row = 0; row < 4; ++row) {
            ASSERT_EQ(pose[std::size_t(row)].size(), 4u);
            for (int c = 0; c < 4; ++c)
                T(row, c) =
                    pose[std::size_t(row)][std::size_t(c)].get<double>();
        }
        const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(),
                  1e-6);
        EXPECT_GT(R.determinant(), 0.0);
        EXPECT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1));
        // With --truth: the error against the nearest object of the model
        // (null for a model the scene does not hold, here the flange).
        ASSERT_TRUE(d.contains("error"));
        if (!d["error"].is_null()) {
            EXPECT_TRUE(d["error"].at("rotation_deg").is_number());
            EXPECT_TRUE(d["error"].at("translation_m").is_number());
            EXPECT_TRUE(d["error"].at("correct").is_boolean());
        }
    }
    // Models found whose turn is not told (none of these three models has
    // a near-symmetry that is not exact but the flange, a ring, which is
    // never ambiguous): an array, empty here.
    ASSERT_TRUE(j.at("ambiguous").is_array());
    EXPECT_TRUE(j["ambiguous"].empty()) << j["ambiguous"].dump();
    EXPECT_TRUE(j.at("missed").is_array());
    // At --subsample 1 there is no finer scan to compare the turns on.
    EXPECT_TRUE(j.at("detail_points").is_null());
    EXPECT_EQ(j.at("subsample"), 1);
    EXPECT_GT(j.at("scene_points").get<int>(), 1000);
    EXPECT_GT(j.at("sampled_points").get<int>(), 0);
    EXPECT_EQ(slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
    const std::string mesh = slurp(ply);
    EXPECT_EQ(mesh.substr(0, 4), "ply\n");
    if (!j["detections"].empty()) {
        EXPECT_NE(mesh.find("element face"), std::string::npos);
    }

    // Sub-sampled by 2, the turns are compared on the scan processed again
    // at full resolution: about 4 times the points, at half the resolution;
    // with --detail-subsample 0, on the recognized scene.
    const std::string coarse = "recognize --db " + s.db + " --scene " + s.scan +
                               " --roi 16,16,240,240 --models valve,pump "
                               "--subsample 2 --json -";
    const CliRun c2 = run(coarse), c0 = run(coarse + " --detail-subsample 0");
    ASSERT_EQ(c2.code, 0) << c2.err;
    ASSERT_EQ(c0.code, 0) << c0.err;
    const auto jc2 = nlohmann::json::parse(c2.out),
               jc0 = nlohmann::json::parse(c0.out);
    ASSERT_TRUE(jc2.at("detail_points").is_number()) << jc2.dump();
    const double ratio = jc2["detail_points"].get<double>() /
                         jc2.at("scene_points").get<double>();
    EXPECT_GT(ratio, 3.0);
    EXPECT_LT(ratio, 5.0);
    EXPECT_NEAR(jc2.at("detail_resolution_m").get<double>() /
                    jc2.at("scene_resolution_m").get<double>(),
                0.5, 0.15);
    EXPECT_TRUE(jc0.at("detail_points").is_null());

    // By default (--subsample auto) a quiet laser scan stays at full
    // resolution: its measured range noise asks for no sub-sampling, though
    // the models (valve 12.5 mm, pump 21.3 mm) would allow 2 or more.
    const CliRun cd = run("recognize --db " + s.db + " --scene " + s.scan +
                          " --roi 16,16,240,240 --models valve,pump --json -");
    ASSERT_EQ(cd.code, 0) << cd.err;
    const auto jcd = nlohmann::json::parse(cd.out);
    EXPECT_EQ(jcd.at("subsample"), 1);
    const auto& quiet = jcd.at("subsample_auto");
    EXPECT_EQ(quiet.at("for_noise"), 1);
    EXPECT_GE(quiet.at("for_models").get<int>(), 2);
    EXPECT_LT(quiet.at("noise_ratio").get<double>(), 1.37);
    EXPECT_NEAR(quiet.at("median_model_resolution_m").get<double>(),
                0.5 * (0.0125 + 0.0213), 0.001);
    EXPECT_NE(cd.err.find("(auto: range noise"), std::string::npos) << cd.err;
    // A depth camera's scan (noise over a pixel spacing) is sub-sampled, as
    // far as the noise asks and the models allow; the turns are compared on
    // the scan at full resolution.
    const std::string depth = (tmp_dir() / "depth").string();
    const CliRun sd = run("scan --db " + s.db + " --out " + depth +
                          " --random --models 2 --scanner depth_camera_640 --frames 3 --seed 4");
    ASSERT_EQ(sd.code, 0) << sd.err;
    const CliRun ca = run("recognize --db " + s.db + " --scene " + depth +
                          "/scan.arimg --models valve,pump --json -");
    ASSERT_EQ(ca.code, 0) << ca.err;
    const auto jca = nlohmann::json::parse(ca.out);
    const auto& noisy = jca.at("subsample_auto");
    EXPECT_GT(noisy.at("noise_ratio").get<double>(), 1.37) << ca.err;
    EXPECT_GE(noisy.at("for_noise").get<int>(), 2) << ca.err;
    EXPECT_EQ(jca.at("subsample").get<int>(),
              std::min(noisy.at("for_noise").get<int>(), noisy.at("for_models").get<int>()));
    EXPECT_GE(jca.at("subsample").get<int>(), 2) << ca.err;
    EXPECT_TRUE(jca.at("detail_points").is_number());
    // An explicit sub-sampling is taken as it is, with nothing measured.
    const CliRun c1 = run("recognize --db " + s.db + " --scene " + depth +
                          "/scan.arimg --models valve --subsample 1 --json -");
    ASSERT_EQ(c1.code, 0) << c1.err;
    const auto jc1 = nlohmann::json::parse(c1.out);
    EXPECT_EQ(jc1.at("subsample"), 1);
    EXPECT_TRUE(jc1.at("subsample_auto").is_null());
    // Not a sub-sampling: refused by name.
    const CliRun bad = run("recognize --db " + s.db + " --scene " + s.scan +
                           " --models valve --subsample often");
    EXPECT_NE(bad.code, 0);
    EXPECT_NE(bad.err.find("often"), std::string::npos) << bad.err;
    EXPECT_NE(c2.err.find("scene detail for the turn tests"), std::string::npos)
        << c2.err;

    // --json - prints JSON on stdout (and no report); the result does not
    // depend on the thread count (the valve alone, to stay quick).
    const std::string valve = "recognize --db " + s.db + " --scene " + s.scan +
                              " --roi 16,16,240,240 --models valve --json -";
    const CliRun all_cores = run(valve), one = run(valve + " --threads 1");
    ASSERT_EQ(all_cores.code, 0) << all_cores.err;
    ASSERT_EQ(one.code, 0) << one.err;
    const auto ja = nlohmann::json::parse(all_cores.out),
               j1 = nlohmann::json::parse(one.out);
    EXPECT_EQ(ja.at("scene"), s.scan);
    ASSERT_EQ(j1.at("detections").size(), ja.at("detections").size());
    for (std::size_t i = 0; i < j1["detections"].size(); ++i) {
        EXPECT_EQ(j1["detections"][i]["model"], ja["detections"][i]["model"]);
        for (std::size_t row = 0; row < 4; ++row)
            for (std::size_t c = 0; c < 4; ++c)
                EXPECT_NEAR(j1["detections"][i]["pose"][row][c].get<double>(),
                            ja["detections"][i]["pose"][row][c].get<double>(),
                            1e-9);
    }
}

/// Width and height of a PNG (its IHDR chunk).
std::pair<int, int> png_size(const std::string& png) {
    auto be32 = [&](std::size_t at) {
        return int((unsigned char)png[at]) << 24 | int((unsigned char)png[at + 1]) << 16 |
               int((unsigned char)png[at + 2]) << 8 | int((unsigned char)png[at + 3]);
    };
    return png.size() < 24 ? std::pair{0, 0} : std::pair{be32(16), be32(20)};
}

TEST(RecognizeCli, ExplainEveryHypothesisAndDrawAnOrganizedPcd) {
    const ScanSetup& s = scan_setup();
    ASSERT_TRUE(s.ok);
    const std::string pcd = s.dir + "/scan.pcd";
    ASSERT_TRUE(fs::exists(pcd));
    const fs::path explain = tmp_dir() / "explain.json", png = tmp_dir() / "pcd.png",
                   arimg_png = tmp_dir() / "arimg.png";
    const std::string common = " --roi 16,16,240,240 --models valve,pump --truth " + s.truth;
    const CliRun r = run("recognize --db " + s.db + " --scene " + pcd + common +
                         " --json - --png " + png.string() + " --explain " +
                         explain.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto e = nlohmann::json::parse(slurp(explain));
    // Every verified hypothesis, with its tests and why it was refused.
    ASSERT_EQ(e.at("hypotheses").size(), j.at("hypotheses").get<std::size_t>());
    ASSERT_FALSE(e["hypotheses"].empty());
    EXPECT_DOUBLE_EQ(e.at("params").at("acceptance.min_matched_fraction").get<double>(),
                     0.11);
    int accepted = 0, refused = 0;
    for (const auto& h : e["hypotheses"]) {
        const std::string fate = h.at("fate");
        ASSERT_TRUE(h.at("tests").is_array());
        ASSERT_FALSE(h["tests"].empty());
        EXPECT_EQ(h["tests"][0].at("test"), "matched fraction");
        if (fate == "accepted") {
            ++accepted;
            EXPECT_TRUE(h.at("refused_by").is_null()) << h.dump();
            for (const auto& t : h["tests"])
                EXPECT_NE(t.at("passed"), false) << h.dump();
        } else if (fate != "duplicate" && fate != "ambiguous turn") {
            ++refused;
            EXPECT_EQ(h.at("stage"), "acceptance");
            // The test that refused it failed: its value lies on the wrong
            // side of its bar.
            const auto& by = h.at("refused_by");
            ASSERT_TRUE(by.is_string()) << h.dump();
            // The readings agree with the recognizer's own fate.
            const std::string b = by;
            if (fate == "few matched") {
                EXPECT_EQ(b, "matched fraction");
            }
            if (fate == "flat support") {
                EXPECT_TRUE(b.rfind("flat", 0) == 0) << b;
            }
            if (fate == "few correspondences") {
                EXPECT_NE(b.find("correspondences"), std::string::npos) << b;
            }
            for (const char* same : {"rms", "below a plane", "free space"}) {
                if (fate == same) {
                    EXPECT_EQ(b, same);
                }
            }
            for (const auto& t : h["tests"]) {
                if (t.at("test") != by) continue;
                EXPECT_EQ(t.at("passed"), false) << h.dump();
                const double v = t.at("value"), bar = t.at("bar");
                if (t["relation"] == ">=") {
                    EXPECT_LT(v, bar) << h.dump();
                }
                if (t["relation"] == "<=") {
                    EXPECT_GT(v, bar) << h.dump();
                }
                break;
            }
        }
    }
    EXPECT_EQ(accepted, int(j["detections"].size() + j["ambiguous"].size()));
    EXPECT_GT(refused, 0);
    // The PCD is drawn from its pixel grid, at the size of the .arimg's
    // picture.
    ASSERT_EQ(run("recognize --db " + s.db + " --scene " + s.scan + common + " --png " +
                  arimg_png.string())
                  .code,
              0);
    const auto size = png_size(slurp(png));
    EXPECT_GT(size.first, 256);
    EXPECT_EQ(size, png_size(slurp(arimg_png)));

    // --set reaches a parameter by its path; a bar no pose meets leaves no
    // detection; an unknown name is refused by name.
    const CliRun strict = run("recognize --db " + s.db + " --scene " + s.scan + common +
                              " --json - --set acceptance.min_matched_fraction=0.9"
                              " --set verification.icp.late_abandon_pass=0");
    ASSERT_EQ(strict.code, 0) << strict.err;
    EXPECT_TRUE(nlohmann::json::parse(strict.out).at("detections").empty());
    const CliRun bogus = run("recognize --db " + s.db + " --scene " + s.scan + common +
                             " --set acceptance.bogus=1");
    EXPECT_NE(bogus.code, 0);
    EXPECT_NE(bogus.err.find("acceptance.bogus"), std::string::npos) << bogus.err;
}

TEST(RecognizeCli, LibraryIndexBuiltShownUsedAndStale) {
    const ScanSetup& s = scan_setup();
    ASSERT_TRUE(s.ok);
    // A library of its own (the other tests use lib.db as it is).
    const std::string db = (tmp_dir() / "indexed.db").string();
    for (const std::string& args :
         {"import " + sample("valve.stl") + " --unit mm -q --db " + db,
          "import " + sample("pump.dae") + " -q --db " + db,
          "import " + sample("flange.ply") + " --unit in -q --db " + db}) {
        const CliRun r = run(args);
        ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
    }
    CliRun r = run("index show --db " + db);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("no library index"), std::string::npos) << r.out;

    r = run("index build --db " + db + " --json -q");
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("models"), 3);
    EXPECT_EQ(j.at("stale"), false);
    EXPECT_EQ(j.at("per_model").size(), 3u);
    EXPECT_EQ(j.at("symmetries_found"), 3);
    EXPECT_GT(j.at("dims").get<int>(), 1);
    EXPECT_LT(j.at("dims").get<int>(), 225);
    EXPECT_GE(j.at("energy").get<double>(), 0.95);
    // The flange, a model of revolution, keeps a small share of its images.
    for (const auto& m : j["per_model"]) {
        if (m["name"] == "flange") {
            EXPECT_LT(m["rows"].get<double>(), 0.3 * m["images"].get<double>()) << m;
        }
    }
    EXPECT_LT(j["rows"].get<int>(), j["images"].get<int>());

    // Recognition through the index finds both objects of the scan.
    const fs::path out = tmp_dir() / "indexed.json";
    r = run("recognize --db " + db + " --scene " + s.scan + " --all --index on --truth " +
            s.truth + " --json " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("library index"), std::string::npos) << r.err;
    j = nlohmann::json::parse(slurp(out));
    int correct = 0;
    for (const auto& d : j["detections"]) correct += d.at("error").at("correct").get<bool>();
    EXPECT_EQ(correct, 2) << j["detections"].dump(1);
    EXPECT_EQ(j["missed"].size(), 0u) << j["missed"].dump();
    EXPECT_TRUE(j.at("timing_s").at("load_models").is_number());
    EXPECT_EQ(run("recognize --db " + db + " --scene " + s.scan +
                  " --all --index on --stack 'bin=0.004000000m w=15 angle=60deg'")
                  .code,
              2);

    // A new model makes it stale: --index on refuses, auto falls back.
    r = run("import " + sample("elbow.obj") + " --unit mm -q --db " + db);
    ASSERT_EQ(r.code, 0) << r.err;
    r = run("index show --db " + db + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out).at(0).at("stale"), true);
    r = run("recognize --db " + db + " --scene " + s.scan + " --all --index on");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("stale"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("artisan index build --db " + db), std::string::npos) << r.err;
    r = run("recognize --db " + db + " --scene " + s.scan + " --models valve,pump");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("stale"), std::string::npos) << r.err;

    // Bad options; drop.
    EXPECT_EQ(run("index build --db " + db + " --energy 0.9 --dims 5 -q").code, 2);
    r = run("index build --db " + db + " --dims 400 -q");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("dims"), std::string::npos) << r.err;
    EXPECT_EQ(run("index build --db " + (tmp_dir() / "none.db").string()).code, 1);
    r = run("index drop --db " + db);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("1 library index"), std::string::npos) << r.out;
    r = run("db check --db " + db);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
}

}  // namespace
