// End-to-end tests of `artisan recognize --workspace` and `artisan world`:
// a run recorded in a workspace, decisions, ICP refinement, undo, and the
// world model export: the glTF's nodes are the accepted objects at their
// poses in the site's world frame, its meshes are stored once, and assimp
// reads it back (the re-import).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "artisan/import/import_mesh.h"
#include "fixtures/cli.h"

namespace {

namespace fs = std::filesystem;
namespace fixtures = artisan::fixtures;
using fixtures::CliRun;
using fixtures::slurp;
using nlohmann::json;

fs::path tmp_dir() {
    static const fs::path d = fixtures::fresh_temp_dir("artisan_world_test_");
    return d;
}
CliRun run(const std::string& args) { return fixtures::run_artisan(tmp_dir(), args); }
std::string source(const std::string& rel) {
    return (fs::path(std::getenv("ARTISAN_SOURCE_DIR")) / rel).string();
}

Eigen::Matrix4d matrix(const json& rows) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = rows.at(r).at(c).get<double>();
    return m;
}

/// A library (elbow, tee, flange), a scan of pipe_rack.json inside the
/// workspace directory, and one recognition run recorded in the workspace.
struct Site {
    std::string db, ws, scan, truth;
    json report;
    bool ok = false;
};
const Site& setup() {
    static Site s = [] {
        Site s;
        const fs::path d = tmp_dir() / "site";
        s.db = (tmp_dir() / "lib.db").string();
        s.ws = (d / "site.workspace").string();
        s.scan = (d / "scans" / "scan.arimg").string();
        s.truth = (d / "scans" / "truth.json").string();
        for (const std::string& args :
             {"import " + source("samples/models/elbow.obj") + " --unit mm -q --db " + s.db,
              "import " + source("samples/models/tee.off") + " --unit cm -q --db " + s.db,
              "import " + source("samples/models/flange.ply") + " --unit in -q --db " + s.db,
              "scan " + source("samples/scenes/pipe_rack.json") + " --db " + s.db + " --out " +
                  (d / "scans").string() + " --frames 3 --seed 2",
              "recognize --db " + s.db + " --scene " + s.scan +
                  " --all --roi 8,8,248,248 --truth " + s.truth + " --workspace " + s.ws +
                  " --json " + (tmp_dir() / "rec.json").string()}) {
            const CliRun r = run(args);
            if (r.code != 0) {
                ADD_FAILURE() << "artisan " << args << " failed:\n" << r.err;
                return s;
            }
        }
        s.report = json::parse(slurp(tmp_dir() / "rec.json"));
        s.ok = true;
        return s;
    }();
    return s;
}

TEST(WorldCli, ARecordedRunHoldsTheReportsDetectionsPending) {
    const Site& s = setup();
    ASSERT_TRUE(s.ok);
    const CliRun r = run("world list --workspace " + s.ws + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const json list = json::parse(r.out);
    ASSERT_EQ(list.size(), s.report["detections"].size() + s.report["ambiguous"].size());
    ASSERT_GE(list.size(), 2u) << "the scene has three library objects";
    for (std::size_t k = 0; k < s.report["detections"].size(); ++k) {
        EXPECT_EQ(list[k]["decision"], "pending");
        EXPECT_EQ(list[k]["model"], s.report["detections"][k]["model"]);
        EXPECT_LT((matrix(list[k]["pose"]) - matrix(s.report["detections"][k]["pose"]))
                      .cwiseAbs()
                      .maxCoeff(),
                  1e-15);
    }
}

TEST(WorldCli, ExportHoldsExactlyTheAcceptedObjectsInTheWorldFrame) {
    const Site& s = setup();
    ASSERT_TRUE(s.ok);
    const json list = json::parse(run("world list --workspace " + s.ws + " --json").out);
    const json truth = json::parse(slurp(s.truth));
    const Eigen::Matrix4d sensor_to_world = matrix(truth["sensor_to_world"]);
    // Accept the detections that are right by the ground truth, reject the rest.
    std::vector<std::int64_t> accepted;
    for (std::size_t k = 0; k < s.report["detections"].size(); ++k) {
        const bool right = s.report["detections"][k]["error"]["correct"].get<bool>();
        const std::int64_t id = list[k]["id"];
        const CliRun r = run("world decide --workspace " + s.ws + " --detection " +
                             std::to_string(id) + (right ? " accepted" : " rejected"));
        ASSERT_EQ(r.code, 0) << r.err;
        if (right) accepted.push_back(id);
    }
    ASSERT_GE(accepted.size(), 2u);
    const fs::path out = fs::path(s.ws).parent_path() / "world" / "site.gltf";
    fs::create_directories(out.parent_path());
    const CliRun e = run("world export --workspace " + s.ws + " --out " + out.string() + " --json");
    ASSERT_EQ(e.code, 0) << e.err;
    const json gltf = json::parse(slurp(out));
    const json summary = json::parse(slurp(fs::path(out).replace_extension(".json")));
    ASSERT_EQ(gltf["nodes"].size(), accepted.size());
    ASSERT_EQ(gltf["scenes"][0]["nodes"].size(), accepted.size());
    ASSERT_EQ(summary["objects"].size(), accepted.size());
    EXPECT_EQ(gltf["asset"]["version"], "2.0");
    std::set<int> meshes;
    for (std::size_t k = 0; k < accepted.size(); ++k) {
        const json& node = gltf["nodes"][k];
        EXPECT_EQ(node["extras"]["detection_id"], accepted[k]);
        EXPECT_EQ(node["extras"]["decision"], "accepted");
        EXPECT_EQ(node["extras"]["source_scan"], "scans/scan.arimg");
        meshes.insert(node["mesh"].get<int>());
        Eigen::Matrix4d M;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) M(r, c) = node["matrix"][c * 4 + r].get<double>();
        // The node is the pose found, carried into the world by the scan's pose.
        const json& det = *std::find_if(list.begin(), list.end(),
                                        [&](const json& d) { return d["id"] == accepted[k]; });
        EXPECT_LT((M - sensor_to_world * matrix(det["pose"])).cwiseAbs().maxCoeff(), 1e-6);
        // ... which is where the object stands in the site (a correct detection).
        double nearest = INFINITY;
        for (const json& t : truth["objects"])
            if (t["model"] == det["model"])
                nearest = std::min(nearest, (M.topRightCorner<3, 1>() -
                                             (sensor_to_world * matrix(t["model_to_sensor"]))
                                                 .topRightCorner<3, 1>())
                                                .norm());
        EXPECT_LT(nearest, 0.02) << det["model"];
    }
    EXPECT_EQ(gltf["meshes"].size(), meshes.size()) << "each model's mesh once";
    // Re-import: assimp reads the file, one instance per node, in metres.
    const artisan::import::ImportResult back = artisan::import::import_mesh(out);
    EXPECT_EQ(back.instances, accepted.size());
    EXPECT_EQ(back.unit_source, "file");
    // Rejected or pending detections are not in the world model.
    const CliRun none = run("world decide --workspace " + s.ws + " --detection " +
                            std::to_string(accepted[0]) + " rejected");
    ASSERT_EQ(none.code, 0) << none.err;
    ASSERT_EQ(run("world export --workspace " + s.ws + " --out " + out.string()).code, 0);
    EXPECT_EQ(json::parse(slurp(out))["nodes"].size(), accepted.size() - 1);
    ASSERT_EQ(run("world undo --workspace " + s.ws).code, 0);
    ASSERT_EQ(run("world export --workspace " + s.ws + " --out " + out.string()).code, 0);
    EXPECT_EQ(json::parse(slurp(out))["nodes"].size(), accepted.size());
}

TEST(WorldCli, RefineMovesANudgedPoseBackAndUndoRestoresIt) {
    const Site& s = setup();
    ASSERT_TRUE(s.ok);
    const json list = json::parse(run("world list --workspace " + s.ws + " --json").out);
    const json& det = list[0];
    const std::string id = std::to_string(det["id"].get<int>());
    // 8 mm off along x and turned 3 degrees, by hand.
    CliRun r = run("world nudge --workspace " + s.ws + " --detection " + id +
                   " --translate 0.008,0,0 --rotate 0,0,3 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const Eigen::Matrix4d found = matrix(det["pose"]);
    const Eigen::Matrix4d off = matrix(json::parse(r.out)["pose"]);
    EXPECT_NEAR(off(0, 3) - found(0, 3), 0.008, 1e-12);
    r = run("world refine --workspace " + s.ws + " --detection " + id + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const json out = json::parse(r.out);
    EXPECT_GT(out["matched_fraction"].get<double>(), 0.2);
    EXPECT_EQ(out["detection"]["adjusted_how"], "icp");
    // ICP pulls the model back onto the scan: near the verified pose again.
    const Eigen::Matrix4d back = matrix(out["detection"]["pose"]);
    EXPECT_LT((back.topRightCorner<3, 1>() - found.topRightCorner<3, 1>()).norm(), 0.002);
    const double turn = Eigen::AngleAxisd(Eigen::Matrix3d(back.topLeftCorner<3, 3>() *
                                                          found.topLeftCorner<3, 3>().transpose()))
                            .angle() *
                        180 / M_PI;
    EXPECT_LT(turn, 1.0);
    // Undo twice: the ICP, then the nudge.
    ASSERT_EQ(run("world undo --workspace " + s.ws).code, 0);
    json again = json::parse(run("world list --workspace " + s.ws + " --json").out);
    EXPECT_EQ(again[0]["adjusted_how"], "nudge");
    EXPECT_LT((matrix(again[0]["pose"]) - off).cwiseAbs().maxCoeff(), 1e-15);
    ASSERT_EQ(run("world undo --workspace " + s.ws).code, 0);
    again = json::parse(run("world list --workspace " + s.ws + " --json").out);
    EXPECT_EQ(again[0]["adjusted"], false);
    EXPECT_EQ(again[0]["pose"], det["pose"]);
}

TEST(WorldCli, ErrorsNameWhatIsWrong) {
    const Site& s = setup();
    ASSERT_TRUE(s.ok);
    CliRun r = run("world decide --workspace " + s.ws + " --detection 9999 accepted");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("no detection 9999"), std::string::npos) << r.err;
    r = run("world decide --workspace " + s.ws + " --detection 1 maybe");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("expected pending, accepted or rejected"), std::string::npos) << r.err;
    r = run("world export --workspace " + s.ws + " --out " + (tmp_dir() / "x.glb").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(".gltf"), std::string::npos) << r.err;
    r = run("world list --workspace " + (tmp_dir() / "none.workspace").string());
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("no such workspace file"), std::string::npos) << r.err;
    // A scene outside the workspace's directory is refused before any work.
    r = run("recognize --db " + s.db + " --scene " + s.scan + " --all --workspace " +
            (tmp_dir() / "other" / "w.workspace").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("outside the workspace directory"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// A stored cylinder fit is exported as the fitted cylinder: the shared unit
// cylinder mesh scaled by the node's matrix to the fitted radius and length.
TEST(WorldCli, AFittedDetectionIsExportedAsItsCylinder) {
    const Site& s = setup();
    ASSERT_TRUE(s.ok);
    const json list = json::parse(run("world list --workspace " + s.ws + " --json").out);
    const std::string id = std::to_string(list[0]["id"].get<int>());
    ASSERT_EQ(run("world decide --workspace " + s.ws + " --detection " + id + " accepted").code, 0);
    CliRun r = run("world fit --workspace " + s.ws + " --detection " + id + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const json fit = json::parse(r.out);
    ASSERT_EQ(fit["kind"], "cylinder");
    ASSERT_EQ(fit["frame"], "scan");
    const json stored = json::parse(run("world list --workspace " + s.ws + " --json").out)[0]["fit"];
    EXPECT_EQ(stored, fit);
    const fs::path out = tmp_dir() / "fitted.gltf";
    r = run("world export --workspace " + s.ws + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const json gltf = json::parse(slurp(out));
    const auto node = std::find_if(gltf["nodes"].begin(), gltf["nodes"].end(), [&](const json& n) {
        return n["extras"]["detection_id"] == list[0]["id"];
    });
    ASSERT_NE(node, gltf["nodes"].end());
    EXPECT_EQ((*node)["extras"]["fit"], fit);
    EXPECT_EQ(gltf["meshes"][(*node)["mesh"].get<int>()]["name"], "cylinder (fitted, unit)");
    Eigen::Matrix4d M;
    for (int c = 0; c < 4; ++c)
        for (int q = 0; q < 4; ++q) M(q, c) = (*node)["matrix"][c * 4 + q].get<double>();
    EXPECT_NEAR(M.col(0).head<3>().norm(), fit["radius_m"].get<double>(), 1e-9);
    EXPECT_NEAR(M.col(1).head<3>().norm(), fit["radius_m"].get<double>(), 1e-9);
    EXPECT_NEAR(M.col(2).head<3>().norm(), fit["length_m"].get<double>(), 1e-9);
    ASSERT_EQ(run("world undo --workspace " + s.ws).code, 0);
    EXPECT_TRUE(json::parse(run("world list --workspace " + s.ws + " --json").out)[0]["fit"].is_null());
}

}  // namespace
