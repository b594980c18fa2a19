// `artisan capture`: the object of one scan becomes a model that `artisan
// recognize` finds in other scans of it. A simulated pump on a floor seen
// from two sides, and the Stanford bunny's real scans (../shared/data/bunny,
// skipped when it is missing).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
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
using nlohmann::json;

using fixtures::CliRun;
using fixtures::slurp;

fs::path tmp_dir() {
    static const fs::path d = fixtures::fresh_temp_dir("artisan_capture_");
    return d;
}

CliRun run(const std::string& args) { return fixtures::run_artisan(tmp_dir(), args); }

fs::path source(const std::string& rel) {
    return fs::path(std::getenv("ARTISAN_SOURCE_DIR")) / rel;
}

Eigen::Isometry3d pose_of(const json& rows) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) T.matrix()(r, c) = rows[r][c].get<double>();
    return T;
}

double angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() *
           180.0 / 3.14159265358979;
}

/// `T` as the commands write poses: 4 rows of 4 numbers.
json pose_rows(const Eigen::Isometry3d& T) {
    json rows = json::array();
    for (int r = 0; r < 4; ++r) {
        json row = json::array();
        for (int c = 0; c < 4; ++c) row.push_back(T.matrix()(r, c));
        rows.push_back(row);
    }
    return rows;
}

/// Writes a scene: the sample pump on a 3 m floor, the laser 1.8 m from it
/// at azimuth `az_deg`, 1 m up.
fs::path pump_scene(double az_deg) {
    const double az = az_deg * 3.14159265358979 / 180.0;
    const json scene = {
        {"sensor",
         {{"kind", "laser_scanner"},
          {"pose",
           {{"position", {1.8 * std::cos(az), 1.8 * std::sin(az), 1.0}},
            {"look_at", {0.0, 0.0, 0.2}},
            {"up", {0, 0, 1}}}}}},
        {"objects",
         {{{"model", "pump"},
           {"pose", {{"translation_m", {0, 0, 0.3}}, {"rotation_deg", {0, 0, 20}}}}},
          {{"shape", {{"box_m", {3.0, 3.0, 0.02}}}},
           {"clutter", true},
           {"name", "floor"},
           {"pose", {{"translation_m", {0, 0, -0.01}}, {"rotation_deg", {0, 0, 0}}}}}}}};
    std::string name = "scene";
    name += std::to_string(int(az_deg));
    name += ".json";
    const fs::path p = tmp_dir() / name;
    std::ofstream(p) << scene.dump();
    return p;
}

/// The output directory of the scan from azimuth `az` degrees.
fs::path scan_dir(int az) {
    std::string name = "s";
    name += std::to_string(az);
    return tmp_dir() / name;
}

/// "view00", "view01", ...
std::string fmt_view(std::size_t k) {
    std::string name = k < 10 ? "view0" : "view";
    name += std::to_string(k);
    return name;
}

class CaptureCli : public ::testing::Test {
protected:
    /// The pump imported (for the simulator) and scanned from azimuths 0 and
    /// 35 degrees; its true pose in each scan.
    static void SetUpTestSuite() {
        lib_ = (tmp_dir() / "lib.db").string();
        ASSERT_EQ(run("import " + source("samples/models/pump.dae").string() +
                      " -q --db " + lib_)
                      .code,
                  0);
        for (int az : {0, 35}) {
            const fs::path out = scan_dir(az);
            const CliRun s = run("scan " + pump_scene(az).string() + " --db " +
                                 lib_ + " --frames 3 --out " + out.string());
            ASSERT_EQ(s.code, 0) << s.err;
            const json truth = json::parse(slurp(out / "truth.json"));
            (az == 0 ? pump0_ : pump35_) =
                pose_of(truth["objects"][0]["model_to_sensor"]);
        }
    }
    static fs::path scan(int az) {
        return scan_dir(az) / "scan.arimg";
    }
    /// The pump scanned from 8 views around it into `out` (`frames` each);
    /// the views' scan files, each after a space.
    static std::string turntable(const fs::path& out, int frames) {
        const CliRun s = run("scan " + pump_scene(0).string() + " --db " + lib_ + " --frames " +
                             std::to_string(frames) + " --turntable 8 --out " + out.string());
        EXPECT_EQ(s.code, 0) << s.err;
        std::string views;
        for (std::size_t k = 0; k < 8; ++k) {
            views += ' ';
            views += (out / fmt_view(k) / "scan.arimg").string();
        }
        return views;
    }
    static inline std::string lib_;
    static inline Eigen::Isometry3d pump0_, pump35_;
};

TEST_F(CaptureCli, OneViewBecomesAModelFoundFromAnotherSide) {
    const std::string db = (tmp_dir() / "captured.db").string();
    const CliRun c = run("capture " + scan(0).string() +
                         " --name pump_view --remove-planes --json -q --db " + db);
    ASSERT_EQ(c.code, 0) << c.err;
    const json cj = json::parse(c.out);
    const json& rep = cj["report"]["capture"];
    // The floor fills most of the view; removing it leaves the pump alone,
    // no larger than the CAD pump (820 mm across).
    EXPECT_GT(rep["plane_vertices"].get<int>(), rep["kept_vertices"].get<int>());
    EXPECT_LT(cj["diameter_m"].get<double>(), 0.85);
    EXPECT_GT(cj["diameter_m"].get<double>(), 0.5);
    // The model's resolution is not finer than the scan's.
    EXPECT_GE(cj["resolution_m"].get<double>(),
              0.8 * rep["scan_resolution_m"].get<double>());

    // Without --remove-planes the floor stays part of it.
    const CliRun f = run("capture " + scan(0).string() +
                         " --name with_floor --json -q --db " + db);
    ASSERT_EQ(f.code, 0) << f.err;
    EXPECT_GT(json::parse(f.out)["diameter_m"].get<double>(), 2.0);

    // Recognized at once in the other scan, at the pose that maps the first
    // scan's frame (the model's) into the second's.
    const fs::path report = tmp_dir() / "r35.json";
    const CliRun r = run("recognize --db " + db + " --scene " + scan(35).string() +
                         " --models pump_view --json " + report.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const json rj = json::parse(slurp(report));
    ASSERT_EQ(rj["detections"].size(), 1u) << rj.dump();
    const Eigen::Isometry3d got = pose_of(rj["detections"][0]["pose"]);
    const Eigen::Isometry3d want = pump35_ * pump0_.inverse();
    EXPECT_LT(angle_deg(got, want), 1.0);
    const Eigen::Vector3d centre = pump0_.translation();  // the pump's origin
    EXPECT_LT((got * centre - want * centre).norm(), 3e-3);

    // The database says where it came from.
    const CliRun s = run("db show --json --db " + db + " pump_view");
    ASSERT_EQ(s.code, 0) << s.err;
    const json sj = json::parse(s.out);
    EXPECT_EQ(sj["source_kind"], "scans");
    ASSERT_EQ(sj["scans"].size(), 1u);
    EXPECT_EQ(sj["scans"][0]["path"], fs::absolute(scan(0)).lexically_normal().string());
    EXPECT_EQ(sj["scans"][0]["sha256"].get<std::string>().size(), 64u);
    EXPECT_EQ(sj["scans"][0]["roi"], "");
    EXPECT_EQ(pose_of(sj["scans"][0]["scan_to_model"]).matrix(),
              Eigen::Matrix4d::Identity());
    EXPECT_NE(run("db show --db " + db + " pump_view").out.find("captured from 1 scan"),
              std::string::npos);
    EXPECT_EQ(run("db check --db " + db).code, 0);
}

TEST_F(CaptureCli, EmptyRegionAndTakenNameFailWithoutWriting) {
    const std::string db = (tmp_dir() / "errors.db").string();
    ASSERT_EQ(run("capture " + scan(0).string() + " --name first -q --db " + db).code, 0);
    // A region of the sky: no surface.
    const CliRun e = run("capture " + scan(0).string() +
                         " --name sky --roi 0,0,8,8 -q --db " + db);
    EXPECT_EQ(e.code, 1);
    EXPECT_NE(e.err.find(scan(0).string()), std::string::npos) << e.err;
    // The name is taken: refused before any work, unless --replace.
    const CliRun t = run("capture " + scan(35).string() + " --name first -q --db " + db);
    EXPECT_EQ(t.code, 1);
    EXPECT_NE(t.err.find("model 'first' already exists"), std::string::npos) << t.err;
    const json list = json::parse(run("db list --json --db " + db).out);
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0]["name"], "first");
    EXPECT_EQ(run("capture " + scan(35).string() +
                  " --name first --replace -q --db " + db)
                  .code,
              0);
    // A malformed region is a usage error.
    EXPECT_EQ(run("capture " + scan(0).string() + " --name x --roi 1,2 --db " + db).code, 2);
}

TEST_F(CaptureCli, TurntableWritesViewsWithTheirTruePoses) {
    const fs::path out = tmp_dir() / "turntable";
    const CliRun t = run("scan " + pump_scene(0).string() + " --db " + lib_ +
                         " --frames 1 --turntable 3 --out " + out.string());
    ASSERT_EQ(t.code, 0) << t.err;
    const json views = json::parse(slurp(out / "views.json"))["views"];
    ASSERT_EQ(views.size(), 3u);
    const json truth0 = json::parse(slurp(out / "view00" / "truth.json"));
    const Eigen::Isometry3d pump_in_0 = pose_of(truth0["objects"][0]["model_to_sensor"]);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(views[k]["file"], fmt_view(k) + "/scan.arimg");
        EXPECT_NEAR(views[k]["turn_deg"].get<double>(), 120.0 * double(k), 1e-9);
        EXPECT_TRUE(fs::exists(out / fmt_view(k) / "scan.arimg"));
        // The pose maps view k into view 0: the pump's pose seen in view k,
        // carried into view 0, is its pose seen in view 0.
        const json truth = json::parse(slurp(out / fmt_view(k) / "truth.json"));
        const Eigen::Isometry3d pump_in_k = pose_of(truth["objects"][0]["model_to_sensor"]);
        const Eigen::Isometry3d pose = pose_of(views[k]["pose"]);
        EXPECT_LT(((pose * pump_in_k).matrix() - pump_in_0.matrix()).norm(), 1e-9)
            << k;
        if (k > 0) {
            EXPECT_GT((pump_in_k.matrix() - pump_in_0.matrix()).norm(), 0.1);
        }
    }
    // A sensor given as a 4 x 4 matrix has no look_at point to turn about.
    json scene = json::parse(slurp(pump_scene(0)));
    scene["sensor"]["pose"] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, -2}, {0, 0, 0, 1}};
    const fs::path matrix_scene = tmp_dir() / "matrix_scene.json";
    std::ofstream(matrix_scene) << scene.dump();
    const CliRun m = run("scan " + matrix_scene.string() + " --db " + lib_ +
                         " --turntable 3 --out " + (tmp_dir() / "tm").string());
    EXPECT_EQ(m.code, 1);
    EXPECT_NE(m.err.find("look_at"), std::string::npos) << m.err;
}

TEST_F(CaptureCli, TurntableViewsRegisterToTheirTruePoses) {
    const fs::path out = tmp_dir() / "ring";
    const std::string views = turntable(out, 3);
    const fs::path poses = out / "poses.json";
    const CliRun r = run("register" + views + " --remove-planes -q --out " + poses.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const json truth = json::parse(slurp(out / "views.json"))["views"];
    const json got = json::parse(slurp(poses));
    ASSERT_EQ(got["views"].size(), 8u);
    const json t0 = json::parse(slurp(out / "view00" / "truth.json"));
    const Eigen::Vector3d pump = pose_of(t0["objects"][0]["model_to_sensor"]).translation();
    for (std::size_t k = 0; k < 8; ++k) {
        const Eigen::Isometry3d want = pose_of(truth[k]["pose"]);
        const Eigen::Isometry3d have = pose_of(got["views"][k]["pose"]);
        EXPECT_LT(angle_deg(have, want), 0.2) << k;
        // Where each carries the pump's origin seen in view k.
        const Eigen::Vector3d in_k = want.inverse() * pump;
        EXPECT_LT((have * in_k - pump).norm(), 1e-3) << k;
    }
    // Every pair is listed; the neighbours (45 degrees apart) are used.
    int used = 0;
    for (const auto& p : got["pairs"]) used += p["used"].get<bool>();
    EXPECT_GE(used, 8);

    // From starting poses (the true ones turned by 1 degree about each
    // sensor, 31 mm at the pump) every pair
    // is refined by ICP instead: the poses come back within 0.3 degrees
    // (0.13 at most when measured: every pair is tried, and those that share
    // mostly the floor converge poorly), and --png draws them.
    json init = json::parse(slurp(out / "views.json"));
    for (std::size_t k = 1; k < 8; ++k) {
        const Eigen::Isometry3d off =
            pose_of(init["views"][k]["pose"]) *
            Eigen::AngleAxisd(1.0 * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitY());
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) init["views"][k]["pose"][r][c] = off.matrix()(r, c);
    }
    const fs::path init_file = out / "init.json";
    std::ofstream(init_file) << init.dump();
    const fs::path png = out / "views.png";
    const CliRun i = run("register" + views + " --init " + init_file.string() + " --png " +
                         png.string() + " -q --out " + (out / "from_init.json").string());
    ASSERT_EQ(i.code, 0) << i.err;
    const json from_init = json::parse(slurp(out / "from_init.json"));
    for (std::size_t k = 0; k < 8; ++k) {
        const Eigen::Isometry3d want = pose_of(truth[k]["pose"]);
        EXPECT_LT(angle_deg(pose_of(from_init["views"][k]["pose"]), want), 0.3) << k;
    }
    EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
    // Starting poses for another number of views are refused.
    init["views"].erase(init["views"].size() - 1);
    std::ofstream(init_file) << init.dump();
    const CliRun bad = run("register" + views + " --init " + init_file.string() + " -q --out " +
                           (out / "bad.json").string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("one entry per view"), std::string::npos) << bad.err;
}

TEST_F(CaptureCli, TurntableViewsMergeIntoTheModelsSurface) {
    const fs::path out = tmp_dir() / "merge";
    const std::string views = turntable(out, 1);
    const std::string poses = (out / "views.json").string();
    const fs::path mesh = out / "merged.ply";
    const std::string db = (out / "captured.db").string();
    const CliRun m = run("merge" + views + " --poses " + poses + " --remove-planes -q --out " +
                         mesh.string() + " --db " + db + " --name pump_merged --json");
    ASSERT_EQ(m.code, 0) << m.err;
    const json mj = json::parse(m.out);
    EXPECT_GT(mj["faces"].get<int>(), 2000);
    EXPECT_EQ(mj["views"].size(), 8u);
    const double voxel = mj["voxel_m"].get<double>();
    EXPECT_GT(voxel, 0.002);  // the scans' resolution at 1.8 m
    EXPECT_LT(voxel, 0.008);

    // The merged mesh, mapped into the pump's frame by view 0's true pose,
    // lies on the CAD surface: median under a tenth of a voxel, 95 % under
    // half of one (scripts/turntable_capture.py measures 0.45 and 1.4 mm at
    // 5.8 mm voxels, from registered poses and 3 frames per view).
    const json t0 = json::parse(slurp(out / "view00" / "truth.json"));
    const Eigen::Isometry3d to_pump = pose_of(t0["objects"][0]["model_to_sensor"]).inverse();
    const fs::path pose_file = out / "to_pump.json";
    std::ofstream(pose_file) << json{{"pose", pose_rows(to_pump)}}.dump();
    const CliRun c = run("compare " + mesh.string() + " " +
                         source("samples/models/pump.dae").string() + " --pose " +
                         pose_file.string() + " --json");
    ASSERT_EQ(c.code, 0) << c.err;
    const json acc = json::parse(c.out)["mesh_to_reference"];
    EXPECT_LT(acc["median_m"].get<double>(), 0.1 * voxel) << c.out;
    EXPECT_LT(acc["p95_m"].get<double>(), 0.5 * voxel) << c.out;
    // ... and covers the part of the pump the views saw, not its underside.
    const double covered = json::parse(c.out)["reference_to_mesh"]["share_within"].get<double>();
    EXPECT_GT(covered, 0.2);
    EXPECT_LT(covered, 0.9);

    // Stored as a captured model with its eight scans and their poses.
    const CliRun show = run("db show pump_merged --db " + db + " --json");
    ASSERT_EQ(show.code, 0) << show.err;
    const json sj = json::parse(show.out);
    EXPECT_EQ(sj["source_kind"], "scans");
    ASSERT_EQ(sj["scans"].size(), 8u);
    EXPECT_LT(angle_deg(pose_of(sj["scans"][3]["scan_to_model"]),
                        pose_of(json::parse(slurp(out / "views.json"))["views"][3]["pose"])),
              1e-9);

    // A taken name is refused before any work, and nothing is written.
    const fs::path again = out / "again.ply";
    const CliRun taken = run("merge" + views + " --poses " + poses + " -q --out " +
                             again.string() + " --db " + db + " --name pump_merged");
    EXPECT_EQ(taken.code, 1);
    EXPECT_NE(taken.err.find("already exists"), std::string::npos) << taken.err;
    EXPECT_FALSE(fs::exists(again));
    // Poses for other views, or --db without --name, are refused.
    const CliRun fewer = run("merge" + views.substr(0, views.rfind(' ')) + " --poses " + poses +
                             " -q --out " + again.string());
    EXPECT_EQ(fewer.code, 1);
    EXPECT_NE(fewer.err.find("one entry per view"), std::string::npos) << fewer.err;
    EXPECT_EQ(run("merge" + views + " --poses " + poses + " --out " + again.string() +
                  " --db " + db)
                  .code,
              2);
    EXPECT_FALSE(fs::exists(again));
    // A region of interest with nothing in it (the sky above the pump) is
    // named.
    const CliRun empty = run("merge" + views + " --poses " + poses + " --roi 0,0,20,5 -q --out " +
                             again.string());
    EXPECT_EQ(empty.code, 1);
    EXPECT_NE(empty.err.find("view00"), std::string::npos) << empty.err;
    EXPECT_FALSE(fs::exists(again));
    // Scans of different sensors (the Perceptron's 256 x 256 images and the
    // noisy laser's 320 x 320) are refused by merge and register alike.
    const fs::path other = tmp_dir() / "merge_other";
    ASSERT_EQ(run("scan " + pump_scene(0).string() + " --db " + lib_ +
                  " --frames 1 --scanner noisy_laser --out " + other.string())
                  .code,
              0);
    const std::string mixed = " " + (out / "view00" / "scan.arimg").string() + " " +
                              (other / "scan.arimg").string();
    json two = {{"views",
                 {{{"file", (out / "view00" / "scan.arimg").string()},
                   {"pose", json::parse(slurp(out / "views.json"))["views"][0]["pose"]}},
                  {{"file", (other / "scan.arimg").string()},
                   {"pose", json::parse(slurp(out / "views.json"))["views"][0]["pose"]}}}}};
    const fs::path two_file = out / "two.json";
    std::ofstream(two_file) << two.dump();
    for (const std::string& cmd : {"merge" + mixed + " --poses " + two_file.string() + " -q --out " +
                                      again.string(),
                                  "register" + mixed + " -q --out " + (out / "r.json").string()}) {
        const CliRun d = run(cmd);
        EXPECT_EQ(d.code, 1) << cmd;
        EXPECT_NE(d.err.find("different sensors"), std::string::npos) << d.err;
    }
    EXPECT_FALSE(fs::exists(again));
    EXPECT_FALSE(fs::exists(out / "r.json"));
}

TEST_F(CaptureCli, ViewsWithoutOverlapAreNamedAndNothingIsWritten) {
    const fs::path out = tmp_dir() / "apart";
    ASSERT_EQ(run("scan " + pump_scene(0).string() + " --db " + lib_ +
                  " --frames 1 --turntable 2 --out " + out.string())
                  .code,
              0);
    const fs::path poses = out / "poses.json";
    const std::string second = (out / "view01" / "scan.arimg").string();
    const CliRun r = run("register " + (out / "view00" / "scan.arimg").string() + " " +
                         second + " --remove-planes -q --out " + poses.string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("no pair of views links " + second), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(poses));
    EXPECT_EQ(run("register " + second + " --out " + poses.string()).code, 2);  // one view
}

fs::path bunny(const std::string& file) {
    return source("../shared/data/bunny/" + file);
}

/// bun.conf's pose of `scan`: p_scan = R(q) (p_world - t).
Eigen::Isometry3d bunny_pose(const std::string& scan) {
    std::ifstream is(bunny("bun.conf"));
    std::string word, file;
    while (is >> word) {
        if (word != "bmesh") continue;
        double tx, ty, tz, qx, qy, qz, qw;
        is >> file >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
        if (file != scan) continue;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
        T.translation() = -T.linear() * Eigen::Vector3d(tx, ty, tz);
        return T;
    }
    ADD_FAILURE() << scan << " is not in bun.conf";
    return Eigen::Isometry3d::Identity();
}

TEST(CaptureBunny, OneRealScanIsFoundInItsNeighbours) {
    if (!fs::exists(bunny("bun000.ply")) || !fs::exists(bunny("bun.conf")))
        GTEST_SKIP() << "../shared/data/bunny is missing";
    const std::string db = (tmp_dir() / "bunny.db").string();
    ASSERT_EQ(run("capture " + bunny("bun000.ply").string() +
                  " --name front -q --db " + db)
                  .code,
              0);
    const Eigen::Isometry3d from = bunny_pose("bun000.ply");
    for (const std::string s : {"bun045.ply", "bun315.ply"}) {
        std::string name = s;
        name += ".json";
        const fs::path report = tmp_dir() / name;
        const CliRun r = run("recognize --db " + db + " --scene " +
                             bunny(s).string() + " --all --json " + report.string());
        ASSERT_EQ(r.code, 0) << r.err;
        const json rj = json::parse(slurp(report));
        ASSERT_EQ(rj["detections"].size(), 1u) << s;
        const Eigen::Isometry3d got = pose_of(rj["detections"][0]["pose"]);
        const Eigen::Isometry3d want = bunny_pose(s) * from.inverse();
        EXPECT_LT(angle_deg(got, want), 1.0) << s;
        const Eigen::Vector3d c(-0.0268, 0.0952, 0.0089);  // about the bunny's centroid
        EXPECT_LT((got * c - want * c).norm(), 1e-3) << s;
    }
}

TEST(CaptureBunny, TheTenRealScansRegisterWithNoInitialPoses) {
    if (!fs::exists(bunny("bun000.ply")) || !fs::exists(bunny("bun.conf")))
        GTEST_SKIP() << "../shared/data/bunny is missing";
    const std::vector<std::string> scans = {"bun000.ply", "bun045.ply", "bun090.ply",
                                            "bun180.ply", "bun270.ply", "bun315.ply",
                                            "chin.ply",   "ear_back.ply", "top2.ply",
                                            "top3.ply"};
    std::string views;
    for (const auto& s : scans) {
        views += ' ';
        views += bunny(s).string();
    }
    const fs::path poses = tmp_dir() / "bunny_poses.json";
    const CliRun r = run("register" + views + " -q --out " + poses.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const json got = json::parse(slurp(poses))["views"];
    ASSERT_EQ(got.size(), scans.size());
    const Eigen::Isometry3d first = bunny_pose(scans[0]);
    const Eigen::Vector3d c(-0.0268, 0.0952, 0.0089);  // the bunny's centroid (world)
    for (std::size_t k = 0; k < scans.size(); ++k) {
        // view k -> view 0 is (world -> 0) after (k -> world).
        const Eigen::Isometry3d want = first * bunny_pose(scans[k]).inverse();
        const Eigen::Isometry3d have = pose_of(got[k]["pose"]);
        EXPECT_LT(angle_deg(have, want), 0.5) << scans[k];
        const Eigen::Vector3d in_k = bunny_pose(scans[k]) * c;
        EXPECT_LT((have * in_k - want * in_k).norm(), 1e-3) << scans[k];
    }

    // Merged at those poses, the mesh lies on bun_zipper.ply (the issue's
    // targets: median <= 0.3 mm, 95 % <= 1 mm; measured 0.08 and 0.31 mm).
    const fs::path mesh = tmp_dir() / "bunny_merged.ply";
    const CliRun m = run("merge" + views + " --poses " + poses.string() + " -q --out " +
                         mesh.string());
    ASSERT_EQ(m.code, 0) << m.err;
    const Eigen::Isometry3d to_world = first.inverse();
    const fs::path pose_file = tmp_dir() / "bun000_to_world.json";
    std::ofstream(pose_file) << pose_rows(to_world).dump();
    const CliRun cmp = run("compare " + mesh.string() + " " + bunny("bun_zipper.ply").string() +
                           " --pose " + pose_file.string() + " --json");
    ASSERT_EQ(cmp.code, 0) << cmp.err;
    const json acc = json::parse(cmp.out)["mesh_to_reference"];
    EXPECT_LE(acc["median_m"].get<double>(), 0.3e-3) << cmp.out;
    EXPECT_LE(acc["p95_m"].get<double>(), 1e-3) << cmp.out;
}

}  // namespace
