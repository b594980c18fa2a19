// The operator's workspace file: scans, regions, runs, decisions with their
// history and undo, optimistic versions, and a writer killed mid-change.
#include "artisan/modeldb/workspace.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "artisan/modeldb/model_database.h"

namespace fs = std::filesystem;
using namespace artisan;
using namespace artisan::modeldb;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() /
                       ("artisan_ws_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

Eigen::Matrix4d pose(double angle, const Eigen::Vector3d& t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.rotate(Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()));
    T.translation() = t;
    return T.matrix();
}

/// A workspace with one scan, one run of two detections.
struct Fixture {
    fs::path dir;
    Workspace ws;
    RunRecord run;
    std::vector<DetectionRecord> dets;
    explicit Fixture(const std::string& name)
        : dir(fresh_dir(name)), ws(dir / "site.workspace") {
        const ScanRecord s = ws.add_scan({.path = "scans/a.arimg", .sha256 = "00", .width = 256,
                                          .height = 256,
                                          .sensor_to_world = pose(0.7, {1.0, 2.0, 3.0})});
        const RoiRecord r = ws.add_roi({.scan_id = s.id, .x0 = 10, .y0 = 20, .x1 = 100, .y1 = 120});
        run = ws.begin_run({.scan_id = s.id, .roi_id = r.id, .db_path = "/x/models.db",
                            .models = "elbow,tee", .params_json = R"({"seed":1})"});
        run = ws.finish_run(run.id, R"({"detections":2})",
                            {{"elbow", pose(0.3, {0.1, 0.2, 2.0}), 0.8, "{}"},
                             {"tee", pose(-1.1, {-0.3, 0.0, 2.5}), 0.6, "{}"}});
        dets = ws.detections(run.id);
    }
};

}  // namespace

TEST(Workspace, RecordsScansRegionsRunsAndDetectionsExactly) {
    Fixture f("roundtrip");
    EXPECT_EQ(f.run.status, "done");
    ASSERT_EQ(f.dets.size(), 2u);
    EXPECT_EQ(f.dets[0].found.model, "elbow");
    EXPECT_EQ(f.dets[1].decision, Decision::pending);
    // Poses are stored as float64: exact.
    EXPECT_EQ(f.dets[0].found.pose, pose(0.3, {0.1, 0.2, 2.0}));
    // Reopened: the same.
    Workspace again(f.dir / "site.workspace", {.create = false, .read_only = true});
    ASSERT_EQ(again.scans().size(), 1u);
    EXPECT_EQ(again.scans()[0].path, "scans/a.arimg");
    EXPECT_EQ(again.scans()[0].sensor_to_world, pose(0.7, {1.0, 2.0, 3.0}));
    EXPECT_EQ(again.rois(again.scans()[0].id)[0].x1, 100);
    EXPECT_EQ(again.runs()[0].models, "elbow,tee");
    EXPECT_EQ(again.detections()[1].found.pose, pose(-1.1, {-0.3, 0.0, 2.5}));
    EXPECT_THROW(again.decide(f.dets[0].id, Decision::accepted), DatabaseError);
}

TEST(Workspace, RefusesPathsOutsideItsDirectoryAndBadRegions) {
    Fixture f("paths");
    EXPECT_THROW(f.ws.add_scan({.path = "/etc/passwd"}), InputError);
    EXPECT_THROW(f.ws.add_scan({.path = "../outside.arimg"}), InputError);
    EXPECT_THROW(f.ws.add_scan({.path = "scans/../../outside.arimg"}), InputError);
    EXPECT_NO_THROW(f.ws.add_scan({.path = "scans/./b.arimg"}));
    EXPECT_EQ(f.ws.scans().back().path, "scans/b.arimg");
    const std::int64_t scan = f.ws.scans()[0].id;
    EXPECT_THROW(f.ws.add_roi({.scan_id = scan, .x0 = 0, .y0 = 0, .x1 = 257, .y1 = 10}), InputError);
    EXPECT_THROW(f.ws.add_roi({.scan_id = scan, .x0 = 5, .y0 = 0, .x1 = 5, .y1 = 10}), InputError);
    EXPECT_THROW(f.ws.add_roi({.scan_id = 999, .x0 = 0, .y0 = 0, .x1 = 1, .y1 = 1}), InputError);
}

TEST(Workspace, DecisionsAdjustmentsAndFitsAreUndoneInTurn) {
    Fixture f("undo");
    const std::int64_t a = f.dets[0].id, b = f.dets[1].id;
    f.ws.decide(a, Decision::accepted);
    f.ws.decide(b, Decision::rejected);
    const Eigen::Matrix4d nudged = pose(0.31, {0.11, 0.2, 2.0});
    f.ws.adjust_pose(a, nudged, "nudge");
    f.ws.set_fit(a, R"({"kind":"cylinder","radius_m":0.05})");
    DetectionRecord d = *f.ws.detection(a);
    EXPECT_EQ(d.decision, Decision::accepted);
    EXPECT_EQ(d.pose(), nudged);
    EXPECT_EQ(d.version, 4);
    ASSERT_EQ(f.ws.accepted().size(), 1u);
    ASSERT_EQ(f.ws.history().size(), 4u);
    EXPECT_EQ(f.ws.history()[0].action, "fit");

    // A second adjustment, undone first: the first one's pose and how return.
    const Eigen::Matrix4d refined = pose(0.305, {0.105, 0.2, 2.0});
    f.ws.adjust_pose(a, refined, "icp");
    EXPECT_EQ(f.ws.detection(a)->adjusted_how, "icp");
    ASSERT_TRUE(f.ws.undo());
    EXPECT_EQ(f.ws.detection(a)->pose(), nudged);
    EXPECT_EQ(f.ws.detection(a)->adjusted_how, "nudge");
    ASSERT_TRUE(f.ws.undo());  // the fit
    EXPECT_EQ(f.ws.detection(a)->fit_json, "");
    ASSERT_TRUE(f.ws.undo());  // the nudge
    EXPECT_FALSE(f.ws.detection(a)->adjusted_pose);
    EXPECT_EQ(f.ws.detection(a)->pose(), f.dets[0].found.pose);
    ASSERT_TRUE(f.ws.undo());  // b rejected
    EXPECT_EQ(f.ws.detection(b)->decision, Decision::pending);
    EXPECT_EQ(f.ws.detection(a)->decision, Decision::accepted);
    ASSERT_TRUE(f.ws.undo());  // a accepted
    EXPECT_EQ(f.ws.detection(a)->decision, Decision::pending);
    EXPECT_FALSE(f.ws.undo());
    EXPECT_TRUE(f.ws.accepted().empty());
    for (const HistoryEntry& h : f.ws.history()) EXPECT_TRUE(h.undone);
}

TEST(Workspace, AStaleVersionIsAConflictAndChangesNothing) {
    Fixture f("version");
    const std::int64_t a = f.dets[0].id;
    const DetectionRecord d = f.ws.decide(a, Decision::accepted, 1);
    EXPECT_EQ(d.version, 2);
    EXPECT_THROW(f.ws.decide(a, Decision::rejected, 1), VersionConflict);
    EXPECT_EQ(f.ws.detection(a)->decision, Decision::accepted);
    EXPECT_EQ(f.ws.history().size(), 1u);
    EXPECT_THROW(f.ws.decide(12345, Decision::accepted), InputError);
    Eigen::Matrix4d sheared = Eigen::Matrix4d::Identity();
    sheared(0, 1) = 0.1;
    EXPECT_THROW(f.ws.adjust_pose(a, sheared, "nudge"), InputError);
    EXPECT_THROW(parse_decision("maybe"), InputError);
}

TEST(Workspace, RefusesAModelDatabaseAndANewerSchema) {
    const fs::path dir = fresh_dir("foreign");
    { ModelDatabase db(dir / "models.db"); }
    EXPECT_THROW(Workspace(dir / "models.db"), DatabaseError);
    { Workspace ws(dir / "w.workspace"); }
    EXPECT_THROW(ModelDatabase(dir / "w.workspace"), DatabaseError);
    EXPECT_THROW(Workspace(dir / "none.workspace", {.create = false}), DatabaseError);
}

// A writer killed with SIGKILL between (or inside) its transactions leaves a
// workspace whose every committed change is whole: each decision change has
// exactly one history entry and the version counts them.
TEST(Workspace, AWriterKilledMidChangeLeavesWholeChanges) {
    fs::path file;
    std::int64_t a = 0;
    {
        Fixture f("kill");  // closed before any fork: SQLite connections do not cross fork()
        file = f.dir / "site.workspace";
        a = f.dets[0].id;
    }
    for (int round = 0; round < 5; ++round) {
        const std::size_t before = Workspace(file).history(1000000).size();
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            try {
                Workspace ws(file);
                for (int k = 0;; ++k)
                    ws.decide(a, k % 2 ? Decision::accepted : Decision::rejected);
            } catch (...) {
            }
            ::_exit(2);
        }
        // Killed once it has committed some changes, at a time that varies.
        for (int wait = 0; wait < 2000; ++wait) {
            if (Workspace(file).history(1000000).size() > before + 20) break;
            ::usleep(1000);
        }
        ::usleep(3000 * round);
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        EXPECT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself (an error)";
        Workspace ws(file);
        const DetectionRecord d = *ws.detection(a);
        const auto history = ws.history(1000000);
        EXPECT_EQ(d.version, 1 + std::int64_t(history.size())) << "round " << round;
        EXPECT_GT(history.size(), before + 20);
    }
}
