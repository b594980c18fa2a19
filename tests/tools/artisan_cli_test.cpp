// End-to-end tests of the `artisan` command: real binary, real SQLite files,
// real samples.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "fixtures/cli.h"

namespace {

namespace fs = std::filesystem;
namespace fixtures = artisan::fixtures;

using fixtures::CliRun;
using fixtures::slurp;

fs::path tmp_dir() {
    static const fs::path d = fixtures::fresh_temp_dir("artisan_cli_test_");
    return d;
}

CliRun run(const std::string& args) { return fixtures::run_artisan(tmp_dir(), args); }

std::string sample(const std::string& file) {
    return (fs::path(std::getenv("ARTISAN_SOURCE_DIR")) / "samples" / "models" /
            file)
        .string();
}
std::string data(const std::string& file) {
    return (fs::path(std::getenv("ARTISAN_TEST_DATA")) / file).string();
}

nlohmann::json list_json(const std::string& db) {
    CliRun r = run("db list --db " + db + " --json");
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
}

TEST(ArtisanCli, HelpAndUsageErrors) {
    CliRun h = run("--help");
    EXPECT_EQ(h.code, 0);
    for (const char* s : {"import", "db", "spin"})
        EXPECT_NE(h.out.find(s), std::string::npos) << s;
    EXPECT_NE(run("db --help").out.find("export"),
              std::string::npos);  // lists its subcommands
    for (const char* sub :
         {"import --help", "db list --help", "db show --help",
          "db remove --help", "db check --help", "db export --help",
          "db migrate --help", "spin --help"}) {
        CliRun r = run(sub);
        EXPECT_EQ(r.code, 0) << sub;
        EXPECT_NE(r.out.find("--db"), std::string::npos) << sub << ":\n"
                                                         << r.out;
    }
    // Every option prints its default.
    {
        const std::string help = run("import --help").out;
        auto line_of = [&](const std::string& flag) {  // the flag's own line
            const auto at = help.find("\n  " + flag + " ");
            return at == std::string::npos
                       ? std::string()
                       : help.substr(at + 1, help.find('\n', at + 1) - at - 1);
        };
        EXPECT_NE(line_of("--image-width").find("=15"), std::string::npos)
            << help;
        EXPECT_NE(line_of("--support-angle").find("=60"), std::string::npos)
            << help;
        EXPECT_NE(line_of("--target-vertices").find("=3000"), std::string::npos)
            << help;
        EXPECT_NE(line_of("--unit").find("=m"), std::string::npos) << help;
    }
    EXPECT_EQ(run("").code, 2);
    EXPECT_EQ(run("import").code, 2);
    EXPECT_EQ(run("import " + sample("valve.stl")).code, 2);  // --db missing
    EXPECT_EQ(run("frobnicate").code, 2);
    EXPECT_EQ(run("db list").code, 2);
    EXPECT_EQ(run("import --bogus x --db y").code, 2);
    const std::string db = (tmp_dir() / "usage.db").string();
    CliRun two = run("import " + sample("valve.stl") + " " +
                     sample("elbow.obj") + " --name x --db " + db);
    EXPECT_EQ(two.code, 2);
    EXPECT_NE(two.err.find("--name"), std::string::npos);
    EXPECT_EQ(
        run("import " + sample("valve.stl") + " --unit furlong --db " + db)
            .code,
        2);
}

TEST(ArtisanCli, ImportListShowExportSpinRemove) {
    const std::string db = (tmp_dir() / "lib.db").string();
    CliRun imp =
        run("import " + sample("flange.ply") + " --unit in --db " + db);
    ASSERT_EQ(imp.code, 0) << imp.err;
    EXPECT_NE(imp.out.find("flange:"), std::string::npos) << imp.out;
    EXPECT_NE(imp.err.find("remesh"), std::string::npos)
        << "no progress on stderr";

    auto list = list_json(db);
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0]["name"], "flange");
    EXPECT_EQ(list[0]["unit"], "in");

    CliRun again =
        run("import " + sample("flange.ply") + " --unit in --db " + db);
    EXPECT_EQ(again.code, 1);
    EXPECT_NE(again.err.find("--replace"), std::string::npos) << again.err;
    CliRun rep = run("import " + sample("flange.ply") +
                     " --unit in --replace --target-vertices 5000 --db " + db);
    EXPECT_EQ(rep.code, 0) << rep.err;
    list = list_json(db);
    ASSERT_EQ(list.size(), 1u);

    CliRun show = run("db show flange --db " + db + " --json");
    ASSERT_EQ(show.code, 0) << show.err;
    auto j = nlohmann::json::parse(show.out);
    EXPECT_EQ(j["name"], "flange");
    EXPECT_EQ(j["source_sha256"].get<std::string>().size(), 64u);
    const double res = j["resolution_m"], target = j["target_edge_m"];
    EXPECT_GT(res, 0.0);
    EXPECT_LT(j["hausdorff_m"].get<double>(), 0.5 * target);
    EXPECT_LT(j["report"]["remesh"]["after"]["relative_stddev"].get<double>(),
              0.25);
    EXPECT_GT(j["vertices"].get<int>(),
              4000);  // --target-vertices 5000 took effect on replace
    EXPECT_EQ(j["stacks"].size(), 1u);
    EXPECT_EQ(run("db show flange --db " + db).code, 0);
    EXPECT_EQ(run("db show nosuch --db " + db).code, 1);

    const std::string ply = (tmp_dir() / "flange_out.ply").string();
    CliRun ex = run("db export flange --db " + db + " --mesh " + ply);
    ASSERT_EQ(ex.code, 0) << ex.err;
    std::string head = slurp(ply).substr(0, 200);
    EXPECT_NE(
        head.find("element vertex " + std::to_string(j["vertices"].get<int>())),
        std::string::npos)
        << head;
    // The imported mesh is stored too: the flange's 864 CAD vertices, not
    // the remesh's.
    EXPECT_EQ(j["detail_vertices"].get<int>(), 864);
    EXPECT_EQ(j["source_kind"], "cad");
    EXPECT_TRUE(j["scans"].empty());
    EXPECT_EQ(j["detail_faces"].get<int>(), 1760);
    const std::string cad = (tmp_dir() / "flange_cad.ply").string();
    CliRun exd = run("db export flange --detail --db " + db + " --mesh " + cad);
    ASSERT_EQ(exd.code, 0) << exd.err;
    head = slurp(cad).substr(0, 200);
    EXPECT_NE(head.find("element vertex 864"), std::string::npos) << head;
    EXPECT_NE(head.find("element face 1760"), std::string::npos) << head;
    EXPECT_NE(
        run("db export flange --detail --normals --db " + db + " --mesh " + cad)
            .code,
        0);
    CliRun mig = run("db migrate --db " + db);
    EXPECT_EQ(mig.code, 0) << mig.err;
    EXPECT_NE(mig.out.find("schema version 4 (already current)"),
              std::string::npos)
        << mig.out;

    const std::string png = (tmp_dir() / "spin.png").string();
    CliRun sp = run("spin flange --db " + db + " --point 0 --point 17 --png " +
                    png + " --json");
    ASSERT_EQ(sp.code, 0) << sp.err;
    EXPECT_EQ(slurp(png).substr(0, 4), "\x89PNG");
    EXPECT_EQ(
        run("spin flange --db " + db + " --point 999999 --png " + png).code, 1);

    CliRun chk = run("db check --db " + db + " --json");
    EXPECT_EQ(chk.code, 0) << chk.out;
    EXPECT_TRUE(nlohmann::json::parse(chk.out)["ok"].get<bool>());

    EXPECT_EQ(run("db remove flange --db " + db).code, 0);
    EXPECT_EQ(run("db remove flange --db " + db).code, 1);
    EXPECT_EQ(list_json(db).size(), 0u);
}

TEST(ArtisanCli, BadInputsLeaveTheDatabaseAlone) {
    const std::string db = (tmp_dir() / "bad.db").string();
    ASSERT_EQ(run("import " + sample("tee.off") + " --unit cm --db " + db).code,
              0);
    for (const char* f : {"empty.stl", "truncated_binary.stl", "nan.obj",
                          "no_triangles.obj", "unknown_format.xyzw"}) {
        CliRun r = run("import " + data(f) + " --db " + db);
        EXPECT_EQ(r.code, 1) << f;
        EXPECT_NE(r.err.find(f), std::string::npos)
            << "error does not name the file: " << r.err;
    }
    // A batch with one bad file: the good ones land, the exit code says
    // something failed.
    CliRun batch = run("import " + sample("valve.stl") + " " + data("nan.obj") +
                       " --unit mm --db " + db);
    EXPECT_EQ(batch.code, 1);
    auto list = list_json(db);
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0]["name"], "tee");
    EXPECT_EQ(list[1]["name"], "valve");
    EXPECT_EQ(run("db check --db " + db).code, 0);
    // Not a database / not an artisan database.
    CliRun notdb = run("db list --db " + sample("tee.off"));
    EXPECT_EQ(notdb.code, 1);
    EXPECT_NE(notdb.err.find("tee.off"), std::string::npos) << notdb.err;
    EXPECT_EQ(run("db list --db " + (tmp_dir() / "missing.db").string()).code,
              1);
}

TEST(ArtisanCli, KillNineDuringImportLeavesNoPartialModel) {
    const std::string db = (tmp_dir() / "kill.db").string();
    const std::string files = sample("valve.stl") + " " + sample("elbow.obj") +
                              " " + sample("pump.dae") + " " +
                              sample("fan.glb");
    // Kill at several moments; whatever was committed must be whole, nothing
    // else present.
    for (int delay_ms : {150, 400, 900, 1600}) {
        pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            const std::string cmd = std::string(std::getenv("ARTISAN_BIN")) +
                                    " import " + files +
                                    " --unit mm --replace -q --db " + db;
            execl("/bin/sh", "sh", "-c",
                  ("exec " + cmd + " >/dev/null 2>&1").c_str(), (char*)nullptr);
            _exit(127);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        CliRun chk = run("db check --db " + db);
        EXPECT_EQ(chk.code, 0)
            << "after kill at " << delay_ms << " ms: " << chk.out << chk.err;
        for (const auto& m : list_json(db)) {
            CliRun ex =
                run("db export " + m["name"].get<std::string>() + " --db " +
                    db + " --mesh " + (tmp_dir() / "k.ply").string());
            EXPECT_EQ(ex.code, 0) << ex.err;
        }
    }
}

TEST(ArtisanCli, ConcurrentImportsIntoOneDatabase) {
    const std::string db = (tmp_dir() / "concurrent.db").string();
    const char* cmds[] = {"valve.stl --unit mm", "elbow.obj --unit mm",
                          "tee.off --unit cm", "flange.ply --unit in"};
    std::vector<pid_t> pids;
    for (const char* c : cmds) {
        std::string args(c);
        const std::string file = args.substr(0, args.find(' '));
        const std::string rest = args.substr(args.find(' '));
        pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            const std::string cmd = std::string(std::getenv("ARTISAN_BIN")) +
                                    " import " + sample(file) + rest +
                                    " --threads 1 -q --db " + db +
                                    " >/dev/null 2>&1";
            execl("/bin/sh", "sh", "-c", cmd.c_str(), (char*)nullptr);
            _exit(127);
        }
        pids.push_back(pid);
    }
    for (pid_t p : pids) {
        int status = 0;
        waitpid(p, &status, 0);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    auto list = list_json(db);
    EXPECT_EQ(list.size(), 4u);
    EXPECT_EQ(run("db check --db " + db).code, 0);
}

}  // namespace

namespace {

TEST(ArtisanCli, ScanAndProcessASampleScene) {
    const std::string db = (tmp_dir() / "scan.db").string();
    ASSERT_EQ(
        run("import " + sample("valve.stl") + " --unit mm -q --db " + db).code,
        0);
    ASSERT_EQ(run("import " + sample("pump.dae") + " -q --db " + db).code, 0);
    const std::string scene = (fs::path(std::getenv("ARTISAN_SOURCE_DIR")) /
                               "samples/scenes/valve_and_pump.json")
                                  .string();
    const std::string out = (tmp_dir() / "scan_out").string();
    CliRun s = run("scan " + scene + " --db " + db + " --out " + out +
                   " --frames 3 --seed 7 --pcd");
    ASSERT_EQ(s.code, 0) << s.err;
    for (const char* f : {"scan.arimg", "scan.pcd", "truth.json", "scene.json",
                          "frame00.arimg", "frame02.arimg"})
        EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
    auto truth = nlohmann::json::parse(slurp(fs::path(out) / "truth.json"));
    ASSERT_EQ(truth["objects"].size(), 4u);
    EXPECT_EQ(truth["objects"][0]["model"], "valve");
    const double occ = truth["objects"][0]["occlusion"];
    EXPECT_GT(occ, 0.4);  // a single view hides about half of a model or more
    EXPECT_LT(occ, 0.95);
    EXPECT_EQ(truth["objects"][0]["model_to_sensor"].size(), 4u);
    // Same seed, same scan; another seed, other noise.
    const std::string out2 = (tmp_dir() / "scan_out2").string(),
                      out3 = (tmp_dir() / "scan_out3").string();
    ASSERT_EQ(run("scan " + scene + " --db " + db + " --out " + out2 +
                  " --frames 3 --seed 7")
                  .code,
              0);
    ASSERT_EQ(run("scan " + scene + " --db " + db + " --out " + out3 +
                  " --frames 3 --seed 8")
                  .code,
              0);
    EXPECT_EQ(slurp(fs::path(out) / "scan.arimg"),
              slurp(fs::path(out2) / "scan.arimg"));
    EXPECT_NE(slurp(fs::path(out) / "scan.arimg"),
              slurp(fs::path(out3) / "scan.arimg"));

    const std::string png = (tmp_dir() / "preview.png").string(),
                      mesh = (tmp_dir() / "scene.ply").string();
    CliRun p =
        run("process " + out + "/scan.arimg --roi 20,20,236,236 --json --png " +
            png + " --out " + mesh);
    ASSERT_EQ(p.code, 0) << p.err;
    auto j = nlohmann::json::parse(p.out);
    ASSERT_EQ(j["steps"].size(), 5u);
    EXPECT_EQ(j["steps"][0]["step"], "grid mesh");
    EXPECT_GT(j["vertices"].get<int>(), 10000);
    EXPECT_GT(j["resolution_m"].get<double>(), 0.002);
    EXPECT_LT(j["resolution_m"].get<double>(), 0.02);
    EXPECT_EQ(slurp(png).substr(0, 4), "\x89PNG");
    EXPECT_NE(slurp(mesh).find("element face"), std::string::npos);
    // The PCD written next to it processes to the same mesh: PCD stores float32
    // x y z (the .arimg float32 ranges), so a few edges right at the
    // discontinuity threshold may differ.
    CliRun q = run("process " + out + "/scan.pcd --roi 20,20,236,236 --json");
    ASSERT_EQ(q.code, 0) << q.err;
    EXPECT_NEAR(nlohmann::json::parse(q.out)["vertices"].get<double>(),
                j["vertices"].get<double>(),
                0.001 * j["vertices"].get<double>());
    // Human-readable report names every step.
    CliRun h = run("process " + out + "/scan.arimg");
    for (const char* step :
         {"grid mesh", "incidence", "small patches", "smooth", "resolution"})
        EXPECT_NE(h.out.find(step), std::string::npos) << step;
    // Errors: malformed ROI is usage (2); an empty or outside ROI, a missing
    // file, bad format: 1.
    EXPECT_EQ(run("process " + out + "/scan.arimg --roi 1,2,3").code, 2);
    EXPECT_EQ(run("process " + out + "/scan.arimg --roi 10,10,10,50").code, 1);
    EXPECT_EQ(run("process " + out + "/scan.arimg --roi 0,0,999,999").code, 1);
    EXPECT_EQ(run("process " + out + "/nothing.arimg").code, 1);
    CliRun bad = run("process " + sample("valve.stl"));
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("valve.stl"), std::string::npos);
    // Scan errors: unknown model, neither scene nor --random.
    EXPECT_EQ(run("scan --db " + db + " --out " + out).code, 2);
    const fs::path badscene = tmp_dir() / "bad_scene.json";
    std::ofstream(badscene)
        << R"({"sensor": {"kind": "laser_scanner", "pose": {"position": [2,0,1], "look_at": [0,0,0]}},
                                 "objects": [{"model": "nosuch", "pose": {"translation_m": [0,0,0]}}]})";
    CliRun unk =
        run("scan " + badscene.string() + " --db " + db + " --out " + out);
    EXPECT_EQ(unk.code, 1);
    EXPECT_NE(unk.err.find("nosuch"), std::string::npos) << unk.err;
    // A CAD file named by a relative path is found next to the scene file,
    // whatever the working directory (the test runs from the build tree).
    fs::create_directories(tmp_dir() / "scene_dir");
    fs::copy_file(sample("flange.ply"), tmp_dir() / "scene_dir" / "part.ply",
                  fs::copy_options::overwrite_existing);
    const fs::path file_scene = tmp_dir() / "scene_dir" / "scene.json";
    std::ofstream(file_scene)
        << R"({"sensor": {"kind": "laser_scanner", "pose": {"position": [0,-1.2,0.6], "look_at": [0,0,0]}},
        "objects": [{"file": "part.ply", "unit": "in", "name": "part", "pose": {"translation_m": [0,0,0]}}]})";
    CliRun fr = run("scan " + file_scene.string() + " --db " + db + " --out " +
                    out + " --frames 1");
    EXPECT_EQ(fr.code, 0) << fr.err;
    EXPECT_NE(fr.out.find("part"), std::string::npos) << fr.out;
    // Degenerate and non-rigid sensor poses are refused, naming the problem.
    const char* bad_poses[] = {
        R"({"position": [0,0,2], "look_at": [0,0,0]})",  // straight down along
                                                         // up
        R"({"position": [1,1,1], "look_at": [1,1,1]})",  // no viewing direction
        R"([[2,0,0,0],[0,1,0,0],[0,0,1,2],[0,0,0,1]])",  // scaled: not rigid
        R"({"position": [1,2], "look_at": [0,0,0]})"};   // 2 numbers
    for (const char* pose : bad_poses) {
        std::ofstream(badscene)
            << R"({"sensor": {"kind": "laser_scanner", "pose": )" << pose
            << R"(}, "objects": [{"model": "valve", "pose": {"translation_m": [0,0,0]}}]})";
        CliRun r =
            run("scan " + badscene.string() + " --db " + db + " --out " + out);
        EXPECT_EQ(r.code, 1) << pose;
        EXPECT_NE(r.err.find("sensor.pose"), std::string::npos)
            << pose << ": " << r.err;
    }
}

TEST(ArtisanCli, RandomScenesAreReproducible) {
    const std::string db = (tmp_dir() / "random.db").string();
    ASSERT_EQ(run("import " + sample("valve.stl") + " " + sample("elbow.obj") +
                  " --unit mm -q --db " + db)
                  .code,
              0);
    const std::string a = (tmp_dir() / "rand_a").string(),
                      b = (tmp_dir() / "rand_b").string();
    ASSERT_EQ(
        run("scan --random --seed 5 --frames 2 --models 2 --clutter 3 --db " +
            db + " --out " + a)
            .code,
        0);
    ASSERT_EQ(
        run("scan --random --seed 5 --frames 2 --models 2 --clutter 3 --db " +
            db + " --out " + b)
            .code,
        0);
    EXPECT_EQ(slurp(fs::path(a) / "scene.json"),
              slurp(fs::path(b) / "scene.json"));
    EXPECT_EQ(slurp(fs::path(a) / "scan.arimg"),
              slurp(fs::path(b) / "scan.arimg"));
    auto scene = nlohmann::json::parse(slurp(fs::path(a) / "scene.json"));
    int clutter = 0, models = 0;
    for (const auto& o : scene["objects"])
        (o.value("clutter", false) ? clutter : models)++;
    EXPECT_EQ(models, 2);
    EXPECT_GE(clutter, 2);  // floor + clutter (a clutter object may not fit)
}

TEST(ArtisanCli, ScanWithScannerPresets) {
    const std::string db = (tmp_dir() / "presets.db").string();
    ASSERT_EQ(
        run("import " + sample("valve.stl") + " --unit mm -q --db " + db).code,
        0);
    const std::string args =
        "scan --random --seed 4 --frames 1 --models 1 --clutter 2 --db " + db;
    const std::string plain = (tmp_dir() / "preset_plain").string(),
                      perceptron = (tmp_dir() / "preset_perceptron").string(),
                      depth = (tmp_dir() / "preset_depth").string(),
                      again = (tmp_dir() / "preset_again").string();
    ASSERT_EQ(run(args + " --out " + plain).code, 0);
    // the perceptron is the default: the same scan, the preset named
    ASSERT_EQ(run(args + " --scanner perceptron --out " + perceptron).code, 0);
    EXPECT_EQ(slurp(fs::path(plain) / "scan.arimg"),
              slurp(fs::path(perceptron) / "scan.arimg"));
    auto truth =
        nlohmann::json::parse(slurp(fs::path(perceptron) / "truth.json"));
    EXPECT_EQ(truth["scanner"], "perceptron");
    EXPECT_FALSE(nlohmann::json::parse(slurp(fs::path(plain) / "truth.json"))
                     .contains("scanner"));
    // the depth camera: a 640 x 480 pinhole; its scene.json names it, so
    // scanning that file again gives the same scan
    CliRun d = run(args + " --scanner depth_camera_640 --out " + depth);
    ASSERT_EQ(d.code, 0) << d.err;
    EXPECT_NE(d.out.find("640x480"), std::string::npos) << d.out;
    auto scene = nlohmann::json::parse(slurp(fs::path(depth) / "scene.json"));
    EXPECT_EQ(scene["scanner"], "depth_camera_640");
    EXPECT_EQ(scene["sensor"]["kind"], "pinhole");
    ASSERT_EQ(run("scan " + (fs::path(depth) / "scene.json").string() +
                  " --seed 4 --frames 1 --db " + db + " --out " + again)
                  .code,
              0);
    EXPECT_EQ(slurp(fs::path(depth) / "scan.arimg"),
              slurp(fs::path(again) / "scan.arimg"));
    // usage errors: an unknown preset, --scanner with --sensor
    CliRun bad = run(args + " --scanner kinect --out " + again);
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("noisy_laser"), std::string::npos) << bad.err;
    EXPECT_EQ(
        run(args + " --scanner noisy_laser --sensor pinhole --out " + again)
            .code,
        2);
    // --help lists every preset
    const std::string help = run("scan --help").out;
    for (const char* name : {"perceptron", "noisy_laser", "depth_camera_640"})
        EXPECT_NE(help.find(name), std::string::npos) << name;
}

}  // namespace
