// `artisan process` and `artisan recognize` read a Stanford range-grid PLY
// (tools/artisan/scene_input.h) as an organized scan: bun000.ply of
// ../shared/data/bunny, beside the source tree (skipped when it is missing).
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fixtures/cli.h"

namespace {

namespace fs = std::filesystem;
namespace fixtures = artisan::fixtures;

using fixtures::CliRun;
using fixtures::slurp;

fs::path tmp_dir() {
    static const fs::path d = fixtures::fresh_temp_dir("artisan_scene_input_");
    return d;
}

CliRun run(const std::string& args) { return fixtures::run_artisan(tmp_dir(), args); }

fs::path bunny(const std::string& file) {
    return fs::path(std::getenv("ARTISAN_SOURCE_DIR")) / ".." / "shared" /
           "data" / "bunny" / file;
}

/// The vertices of bun_zipper.ply (ASCII: x y z confidence intensity).
std::vector<Eigen::Vector3d> zipper_vertices() {
    std::ifstream is(bunny("bun_zipper.ply"));
    std::string line;
    long n = 0;
    while (std::getline(is, line) && line != "end_header")
        if (line.rfind("element vertex ", 0) == 0) n = std::stol(line.substr(15));
    std::vector<Eigen::Vector3d> v(static_cast<std::size_t>(n));
    for (auto& p : v) {
        is >> p.x() >> p.y() >> p.z();
        std::getline(is, line);
    }
    return v;
}

/// The report's one detection is the bunny at bun000's bun.conf pose (the
/// identity: bun000 is the model's frame), within 1 degree and 1 mm at every
/// vertex of the model.
void expect_bunny_at_identity(const nlohmann::json& report) {
    ASSERT_EQ(report["detections"].size(), 1u) << report.dump();
    const auto& P = report["detections"][0]["pose"];
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) T.matrix()(r, c) = P[r][c].get<double>();
    const double deg =
        Eigen::AngleAxisd(T.linear()).angle() * 180.0 / 3.14159265358979;
    EXPECT_LT(deg, 1.0);
    double moved = 0;
    for (const auto& p : zipper_vertices()) moved = std::max(moved, (T * p - p).norm());
    EXPECT_LT(moved, 1e-3);
}

TEST(SceneInputCli, ProcessAndRecognizeReadAStanfordRangeGrid) {
    if (!fs::exists(bunny("bun000.ply")) ||
        !fs::exists(bunny("bun_zipper.ply")))
        GTEST_SKIP() << "../shared/data/bunny is missing";
    const CliRun p =
        run("process " + bunny("bun000.ply").string() + " --json --png " +
            (tmp_dir() / "bun000.png").string());
    ASSERT_EQ(p.code, 0) << p.err;
    const auto j = nlohmann::json::parse(p.out);
    EXPECT_EQ(j["format"], "ply");
    EXPECT_EQ(j["input_valid_points"], 40256);
    EXPECT_EQ(j["steps"][0]["step"], "grid mesh");
    EXPECT_EQ(j["vertices"], 39134);
    EXPECT_TRUE(fs::exists(tmp_dir() / "bun000.png"));

    // recognize reads it the same way, at the same sub-sampling (what it
    // finds is the recognizer's).
    const std::string db = (tmp_dir() / "bunny.db").string();
    ASSERT_EQ(run("import " + bunny("bun_zipper.ply").string() +
                  " --name bunny -q --db " + db)
                  .code,
              0);
    const fs::path report = tmp_dir() / "r.json";
    const CliRun r =
        run("recognize --db " + db + " --scene " +
            bunny("bun000.ply").string() + " --all --subsample 1 --json " +
            report.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rj = nlohmann::json::parse(slurp(report));
    EXPECT_EQ(rj["scene_points"], 39134);
    expect_bunny_at_identity(rj);

    // At the default flags too: the free-space test looks from the scanner
    // 1 m above the scan, not from the origin of its frame (under the bunny).
    const CliRun d = run("recognize --db " + db + " --scene " +
                         bunny("bun000.ply").string() + " --all --json " +
                         report.string());
    ASSERT_EQ(d.code, 0) << d.err;
    expect_bunny_at_identity(nlohmann::json::parse(slurp(report)));

    // A PLY point cloud with neither faces nor a range grid has no pixel
    // grid: refused, naming the file.
    const fs::path cloud = tmp_dir() / "cloud.ply";
    std::ofstream(cloud) << "ply\nformat ascii 1.0\nelement vertex 1\n"
                            "property float x\nproperty float y\n"
                            "property float z\nend_header\n0 0 1\n";
    const CliRun bad = run("process " + cloud.string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find(cloud.string()), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find("range_grid"), std::string::npos) << bad.err;
    fs::remove_all(tmp_dir());
}

}  // namespace
