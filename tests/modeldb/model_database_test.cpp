// Pins artisan/modeldb/model_database.h: round trips, replace, atomicity
// (on_stage failures and a real kill -9), several processes writing one new
// file, refusal of foreign/newer/broken files, migration, cascades, check()
// findings and sha256_file().
#include "artisan/modeldb/model_database.h"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/match/library_index.h"
#include "fixtures/shapes.h"

namespace artisan::modeldb {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kArtisanApplicationId = 0x41525449;

const SpinImageParams kParamsA{
    .bin_size_m = 0.004, .image_width_bins = 8, .support_angle_deg = 60};
const SpinImageParams kParamsB{
    .bin_size_m = 0.0025, .image_width_bins = 5, .support_angle_deg = 45.5};
const SpinImageParams kParamsMissing{
    .bin_size_m = 0.004, .image_width_bins = 10, .support_angle_deg = 60};

/// A fresh directory under temp_directory_path(), removed with everything in
/// it.
class TempDir {
public:
    TempDir() {
        std::string pattern =
            (fs::temp_directory_path() / "artisan_modeldb_test_XXXXXX")
                .string();
        if (!mkdtemp(pattern.data()))
            throw std::runtime_error("mkdtemp failed for " + pattern);
        path_ = pattern;
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    fs::path operator/(const std::string& name) const { return path_ / name; }

private:
    fs::path path_;
};

/// A raw sqlite3 connection, for looking behind ModelDatabase's back.
class RawDb {
public:
    explicit RawDb(const fs::path& path) {
        if (sqlite3_open_v2(path.c_str(), &db_,
                            SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                            nullptr) != SQLITE_OK)
            throw std::runtime_error("cannot open " + path.string());
    }
    RawDb(const RawDb&) = delete;
    RawDb& operator=(const RawDb&) = delete;
    ~RawDb() { sqlite3_close(db_); }

    void exec(const std::string& sql) {
        char* err = nullptr;
        if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) !=
            SQLITE_OK) {
            const std::string msg = err ? err : "?";
            sqlite3_free(err);
            throw std::runtime_error(sql + ": " + msg);
        }
    }
    std::int64_t integer(const std::string& sql) {
        sqlite3_stmt* st = nullptr;
        if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) !=
                SQLITE_OK ||
            sqlite3_step(st) != SQLITE_ROW) {
            const std::string msg = sqlite3_errmsg(db_);
            sqlite3_finalize(st);
            throw std::runtime_error(sql + ": " + msg);
        }
        const std::int64_t v = sqlite3_column_int64(st, 0);
        sqlite3_finalize(st);
        return v;
    }
    std::string text(const std::string& sql) {
        sqlite3_stmt* st = nullptr;
        if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) !=
                SQLITE_OK ||
            sqlite3_step(st) != SQLITE_ROW) {
            const std::string msg = sqlite3_errmsg(db_);
            sqlite3_finalize(st);
            throw std::runtime_error(sql + ": " + msg);
        }
        const auto* t =
            reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
        std::string v = t ? t : "";
        sqlite3_finalize(st);
        return v;
    }

private:
    sqlite3* db_ = nullptr;
};

/// Row counts of model, mesh, oriented_points, spin_stack.
std::array<std::int64_t, 5> table_counts(const fs::path& path) {
    RawDb raw(path);
    return {raw.integer("SELECT count(*) FROM model"),
            raw.integer("SELECT count(*) FROM mesh"),
            raw.integer("SELECT count(*) FROM oriented_points"),
            raw.integer("SELECT count(*) FROM spin_stack"),
            raw.integer("SELECT count(*) FROM detail_mesh")};
}

SpinStack random_stack(Eigen::Index rows, int w, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> value(0.0f, 10.0f);
    SpinStack s(rows, w * w);
    for (Eigen::Index i = 0; i < s.size(); ++i) s.data()[i] = value(rng);
    return s;
}

/// A sphere model with points = vertices, normals = normalised positions,
/// distinctive metadata and `n_stacks` (1 or 2) random stacks with kParamsA /
/// kParamsB.
ModelRecord make_record(const std::string& name, int subdivisions = 2,
                        std::uint64_t seed = 1, int n_stacks = 2) {
    ModelRecord r;
    r.mesh = fixtures::sphere(0.05 + 0.001 * static_cast<double>(seed),
                              subdivisions);
    r.points.points = mesh_vertices(r.mesh);
    r.points.normals = r.points.points.rowwise().normalized();
    ModelInfo& i = r.info;
    i.name = name;
    i.source_path = "/models/" + name + ".stl";
    i.source_sha256 = std::string(64, static_cast<char>('a' + seed % 6));
    i.unit = "mm";
    i.unit_source = seed % 2 ? "file" : "option";
    i.metres_per_unit = 0.001;
    i.resolution_m = 0.0123456789012345 * static_cast<double>(seed);
    i.target_edge_m = 1.0 / 3.0;
    i.bbox = bounding_box(r.mesh);
    i.diameter_m = mesh_diameter(r.mesh);
    i.surface_area_sq_m = surface_area(r.mesh);
    i.hausdorff_m = 1.5e-5 + 1e-17;
    i.vertices = static_cast<std::int64_t>(r.mesh.n_vertices());
    i.faces = static_cast<std::int64_t>(r.mesh.n_faces());
    i.report_json = R"({"remesh":{"iterations":3,"name":")" + name + R"("}})";
    const Eigen::Index n = r.points.size();
    r.stacks.push_back(
        {kParamsA, random_stack(n, kParamsA.image_width_bins, seed * 101)});
    if (n_stacks > 1)
        r.stacks.push_back(
            {kParamsB, random_stack(n, kParamsB.image_width_bins, seed * 103)});
    // Odd seeds carry a detailed surface (finer, and larger than the mesh so
    // that it cannot be mistaken for it), even seeds none.
    if (seed % 2)
        r.detail = fixtures::sphere(0.08 + 0.001 * static_cast<double>(seed),
                                    subdivisions + 1);
    return r;
}

template <class Matrix>
bool same_bytes(const Matrix& a, const Matrix& b) {
    // An empty matrix has no data pointer, and memcmp of a null pointer is
    // undefined even for 0 bytes (UBSan: "null pointer passed as argument").
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           (a.size() == 0 ||
            std::memcmp(a.data(), b.data(),
                        sizeof(typename Matrix::Scalar) * a.size()) == 0);
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// Every stored metadata field (not id / created_utc / stack_keys, which the
/// database assigns).
void expect_same_info(const ModelInfo& got, const ModelInfo& want) {
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.source_path, want.source_path);
    EXPECT_EQ(got.source_sha256, want.source_sha256);
    EXPECT_EQ(got.unit, want.unit);
    EXPECT_EQ(got.unit_source, want.unit_source);
    EXPECT_EQ(bits(got.metres_per_unit), bits(want.metres_per_unit));
    EXPECT_EQ(bits(got.resolution_m), bits(want.resolution_m));
    EXPECT_EQ(bits(got.target_edge_m), bits(want.target_edge_m));
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(bits(got.bbox.min[k]), bits(want.bbox.min[k]))
            << "bbox.min " << k;
        EXPECT_EQ(bits(got.bbox.max[k]), bits(want.bbox.max[k]))
            << "bbox.max " << k;
    }
    EXPECT_EQ(bits(got.diameter_m), bits(want.diameter_m));
    EXPECT_EQ(bits(got.surface_area_sq_m), bits(want.surface_area_sq_m));
    EXPECT_EQ(bits(got.hausdorff_m), bits(want.hausdorff_m));
    EXPECT_EQ(got.vertices, want.vertices);
    EXPECT_EQ(got.faces, want.faces);
    EXPECT_EQ(got.report_json, want.report_json);
    EXPECT_EQ(got.source_kind, want.source_kind);
    ASSERT_EQ(got.scans.size(), want.scans.size());
    for (std::size_t k = 0; k < got.scans.size(); ++k) {
        EXPECT_EQ(got.scans[k].path, want.scans[k].path);
        EXPECT_EQ(got.scans[k].sha256, want.scans[k].sha256);
        EXPECT_EQ(got.scans[k].roi, want.scans[k].roi);
        EXPECT_EQ(got.scans[k].scan_to_model, want.scans[k].scan_to_model)
            << "scan " << k;
    }
}

/// Everything load() returns equals what was inserted, bit for bit.
void expect_same_record(const ModelRecord& got, const ModelRecord& want) {
    expect_same_info(got.info, want.info);
    EXPECT_TRUE(same_bytes(mesh_vertices(got.mesh), mesh_vertices(want.mesh)));
    EXPECT_TRUE(same_bytes(mesh_faces(got.mesh), mesh_faces(want.mesh)));
    EXPECT_TRUE(same_bytes(got.points.points, want.points.points));
    EXPECT_TRUE(same_bytes(got.points.normals, want.points.normals));
    EXPECT_EQ(got.detail.n_vertices(), want.detail.n_vertices());
    EXPECT_TRUE(
        same_bytes(mesh_vertices(got.detail), mesh_vertices(want.detail)));
    EXPECT_TRUE(same_bytes(mesh_faces(got.detail), mesh_faces(want.detail)));
    ASSERT_EQ(got.stacks.size(), want.stacks.size());
    std::vector<std::string> keys;
    for (std::size_t k = 0; k < want.stacks.size(); ++k) {
        EXPECT_EQ(bits(got.stacks[k].params.bin_size_m),
                  bits(want.stacks[k].params.bin_size_m));
        EXPECT_EQ(got.stacks[k].params.image_width_bins,
                  want.stacks[k].params.image_width_bins);
        EXPECT_EQ(bits(got.stacks[k].params.support_angle_deg),
                  bits(want.stacks[k].params.support_angle_deg));
        EXPECT_TRUE(same_bytes(got.stacks[k].images, want.stacks[k].images))
            << "stack " << k;
        keys.push_back(params_key(want.stacks[k].params));
    }
    EXPECT_EQ(got.info.stack_keys, keys);
}

std::vector<std::string> names(const std::vector<ModelInfo>& models) {
    std::vector<std::string> out;
    for (const auto& m : models) out.push_back(m.name);
    return out;
}

void write_file(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in),
            std::istreambuf_iterator<char>()};
}

/// Runs `body` in a forked child, which exits 0 if it returns and 1 if it
/// throws.
pid_t fork_child(const std::function<void()>& body) {
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        int code = 0;
        try {
            body();
        } catch (const std::exception& e) {
            std::fprintf(stderr, "child %d: %s\n", static_cast<int>(getpid()),
                         e.what());
            code = 1;
        }
        std::_Exit(code);
    }
    if (pid < 0) throw std::runtime_error("fork failed");
    return pid;
}

/// Expects `f` to throw E whose what() contains every one of `parts`.
template <class E, class F>
void expect_error(F&& f, const std::vector<std::string>& parts) {
    try {
        f();
        ADD_FAILURE() << "no exception thrown; expected one containing '"
                      << parts.front() << "'";
    } catch (const E& e) {
        const std::string what = e.what();
        for (const auto& part : parts)
            EXPECT_NE(what.find(part), std::string::npos)
                << "'" << what << "' lacks '" << part << "'";
    }
}

struct StageFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class ModelDatabaseTest : public ::testing::Test {
protected:
    TempDir dir_;
};

// ---- round trip
// -----------------------------------------------------------------------------

TEST_F(ModelDatabaseTest, RoundTripPreservesEveryFieldAndArrayExactly) {
    const fs::path path = dir_ / "models.db";
    const ModelRecord zeta = make_record("zeta", 3, 1, 2);
    const ModelRecord alpha = make_record("alpha", 1, 2, 1);
    const ModelRecord mid = make_record("mid", 2, 3, 2);
    ASSERT_EQ(zeta.mesh.n_vertices(), 642u);
    std::int64_t zeta_id = 0;
    {
        ModelDatabase db(path);
        zeta_id = db.insert(zeta);
        db.insert(alpha);
        db.insert(mid);
    }
    ModelDatabase db(path, {.create = false});
    EXPECT_EQ(db.path(), path);
    const ModelRecord got = db.load("zeta");
    expect_same_record(got, zeta);
    EXPECT_EQ(got.info.id, zeta_id);
    EXPECT_TRUE(std::regex_match(
        got.info.created_utc, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
        << got.info.created_utc;
    expect_same_record(db.load("alpha"), alpha);
    expect_same_record(db.load("mid"), mid);

    const auto models = db.list();
    EXPECT_EQ(names(models),
              (std::vector<std::string>{"alpha", "mid", "zeta"}));
    EXPECT_EQ(models[0].stack_keys,
              std::vector<std::string>{params_key(kParamsA)});
    EXPECT_EQ(
        models[2].stack_keys,
        (std::vector<std::string>{params_key(kParamsA), params_key(kParamsB)}));
    expect_same_info(models[2], zeta.info);

    const auto found = db.find("zeta");
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(found->id, zeta_id);
    EXPECT_EQ(found->stack_keys, models[2].stack_keys);
    EXPECT_FALSE(db.find("nope").has_value());

    // Two parameter sets of one model coexist; a third is absent.
    const auto a = db.load_stack("zeta", kParamsA);
    const auto b = db.load_stack("zeta", kParamsB);
    ASSERT_TRUE(a.has_value());
    ASSERT_TRUE(b.has_value());
    EXPECT_TRUE(same_bytes(*a, zeta.stacks[0].images));
    EXPECT_TRUE(same_bytes(*b, zeta.stacks[1].images));
    EXPECT_FALSE(db.load_stack("zeta", kParamsMissing).has_value());
    EXPECT_FALSE(db.load_stack("alpha", kParamsB).has_value());
    EXPECT_FALSE(db.load_stack("nope", kParamsA).has_value());
    expect_error<InputError>([&] { db.load("nope"); },
                             {"model 'nope' is not in", path.string()});

    const CheckReport report = db.check();
    EXPECT_TRUE(report.ok) << (report.problems.empty()
                                   ? ""
                                   : report.problems.front());
    EXPECT_EQ(report.models, 3);
    EXPECT_EQ(report.stacks, 5);
    EXPECT_EQ(report.schema_version, kSchemaVersion);
}

TEST_F(ModelDatabaseTest, InsertCallsEveryStageInOrder) {
    ModelDatabase db(dir_ / "models.db");
    std::vector<std::string> stages;
    db.insert(make_record("m"), {.on_stage = [&](std::string_view s) {
                  stages.emplace_back(s);
              }});
    EXPECT_EQ(stages, (std::vector<std::string>{"model", "mesh", "points",
                                                "detail", "stack", "stack"}));
    stages.clear();
    db.insert(
        make_record("without", 2, 2),
        {.on_stage = [&](std::string_view s) { stages.emplace_back(s); }});
    EXPECT_EQ(stages, (std::vector<std::string>{"model", "mesh", "points",
                                                "stack", "stack"}));
}

TEST_F(ModelDatabaseTest, DetailedSurfaceIsOptionalAndValidated) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path);
    const ModelRecord with = make_record("with", 2, 1);
    const ModelRecord without = make_record("without", 2, 2);
    ASSERT_GT(with.detail.n_vertices(), with.mesh.n_vertices());
    ASSERT_EQ(without.detail.n_vertices(), 0u);
    db.insert(with);
    db.insert(without);
    expect_same_record(db.load("with"), with);
    expect_same_record(db.load("without"), without);
    // find() and list() report its size without loading it.
    EXPECT_EQ(db.find("with")->detail_vertices,
              std::int64_t(with.detail.n_vertices()));
    EXPECT_EQ(db.find("with")->detail_faces,
              std::int64_t(with.detail.n_faces()));
    EXPECT_EQ(db.find("without")->detail_vertices, 0);
    EXPECT_EQ(db.list().front().detail_faces,
              std::int64_t(with.detail.n_faces()));
    RawDb raw(path);
    EXPECT_EQ(raw.integer("SELECT count(*) FROM detail_mesh"), 1);
    // Removing the model removes its detailed surface.
    EXPECT_TRUE(db.remove("with"));
    EXPECT_EQ(raw.integer("SELECT count(*) FROM detail_mesh"), 0);

    ModelRecord bad = make_record("bad", 2, 3);
    bad.detail = Mesh();
    bad.detail.add_vertex(Mesh::Point(0, 0, 0));
    bad.detail.add_vertex(Mesh::Point(1, 0, 0));
    expect_error<InputError>([&] { db.insert(bad); },
                             {"bad", "detailed surface has 2 vertices"});
    EXPECT_FALSE(db.find("bad"));
}

/// Undoes what migration 004 adds to a file of this build (to make a file of
/// an older version).
void undo_migration_4(RawDb& raw) {
    raw.exec("DROP TABLE near_symmetry");
    raw.exec("DROP INDEX library_stack_params_key");
    for (const char* t : {"model_added", "model_changed", "model_removed", "points_added",
                          "points_changed", "stack_added", "stack_changed", "stack_removed"})
        raw.exec(std::string("DROP TRIGGER ") + t);
    raw.exec("DROP TABLE library_revision");
    for (const char* c : {"energy", "built_at_revision", "build_json", "entry_points",
                          "member_offsets", "member_points"})
        raw.exec(std::string("ALTER TABLE library_stack DROP COLUMN ") + c);
}

TEST_F(ModelDatabaseTest, SchemaVersion1IsMigratedAndKeepsItsModels) {
    // A version 1 file: this build's file without the table migration 002
    // adds, and its user_version set back.
    const fs::path path = dir_ / "v1.db";
    const ModelRecord old = make_record("old", 2, 2);
    {
        ModelDatabase db(path);
        db.insert(old);
    }
    {
        RawDb raw(path);
        undo_migration_4(raw);
        raw.exec("DROP TABLE detail_mesh");
        raw.exec("DROP TABLE source_scan");
        raw.exec("ALTER TABLE model DROP COLUMN source_kind");
        raw.exec("PRAGMA user_version = 1");
    }
    expect_error<DatabaseError>(
        [&] { ModelDatabase(path, {.read_only = true}); },
        {"schema version 1 is older", "open it once read-write",
         "(artisan db migrate --db " + path.string() + ")"});
    {
        ModelDatabase db(path);
        EXPECT_EQ(db.schema_version(), kSchemaVersion);
        EXPECT_EQ(db.schema_version_found(), 1);
        expect_same_record(db.load("old"), old);
        const ModelRecord with = make_record("new", 2, 3);
        db.insert(with);
        expect_same_record(db.load("new"), with);
        EXPECT_TRUE(db.check().ok);
    }
    EXPECT_EQ(ModelDatabase(path).schema_version_found(), kSchemaVersion);
    RawDb raw(path);
    EXPECT_EQ(raw.integer("PRAGMA user_version"), kSchemaVersion);
    EXPECT_EQ(raw.integer("SELECT count(*) FROM detail_mesh"), 1);
}

/// A model captured from two scans: its provenance.
ModelRecord make_captured(const std::string& name) {
    ModelRecord r = make_record(name, 2, 4);
    r.info.source_kind = "scans";
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
    pose.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())
            .toRotationMatrix();
    pose.topRightCorner<3, 1>() = Eigen::Vector3d(0.1, -0.2, 1.0 / 3.0);
    r.info.scans = {{.path = "/scans/a.pcd", .sha256 = std::string(64, 'a'),
                     .roi = "10,20,100,200",
                     .scan_to_model = Eigen::Matrix4d::Identity()},
                    {.path = "/scans/b.ply", .sha256 = std::string(64, 'b'),
                     .roi = "", .scan_to_model = pose}};
    return r;
}

TEST_F(ModelDatabaseTest, CapturedModelKeepsItsScansAndPosesExactly) {
    const fs::path path = dir_ / "captured.db";
    const ModelRecord cap = make_captured("cap");
    const ModelRecord cad = make_record("cad", 2, 5);
    {
        ModelDatabase db(path);
        db.insert(cap);
        db.insert(cad);
    }
    ModelDatabase db(path);
    expect_same_record(db.load("cap"), cap);
    expect_same_record(db.load("cad"), cad);
    const auto models = db.list();
    ASSERT_EQ(models.size(), 2u);
    expect_same_info(models[1], cap.info);  // ordered by name: cad, cap
    EXPECT_TRUE(models[0].scans.empty());
    EXPECT_TRUE(db.check().ok);
    // Removing the model removes its scans.
    EXPECT_TRUE(db.remove("cap"));
    EXPECT_EQ(RawDb(path).integer("SELECT count(*) FROM source_scan"), 0);
}

TEST_F(ModelDatabaseTest, InconsistentProvenanceIsRefusedAndFoundByCheck) {
    const fs::path path = dir_ / "prov.db";
    ModelDatabase db(path);
    ModelRecord no_scans = make_captured("a");
    no_scans.info.scans.clear();
    expect_error<InputError>([&] { db.insert(no_scans); },
                             {"model 'a'", "source_kind 'scans' with 0 source scans"});
    ModelRecord cad_with_scans = make_captured("b");
    cad_with_scans.info.source_kind = "cad";
    expect_error<InputError>([&] { db.insert(cad_with_scans); },
                             {"model 'b'", "source_kind 'cad' with 2 source scans"});
    ModelRecord bad_kind = make_record("c");
    bad_kind.info.source_kind = "guess";
    expect_error<InputError>([&] { db.insert(bad_kind); },
                             {"model 'c'", "'cad' or 'scans'", "'guess'"});
    ModelRecord bad_pose = make_captured("d");
    bad_pose.info.scans[1].scan_to_model(3, 0) = 1;
    expect_error<InputError>([&] { db.insert(bad_pose); },
                             {"model 'd'", "/scans/b.ply", "not a finite rigid"});
    EXPECT_TRUE(db.list().empty());
    // Rows changed behind the library's back are reported by check().
    db.insert(make_captured("e"));
    db.insert(make_record("f", 2, 6));
    {
        RawDb raw(path);
        raw.exec("DELETE FROM source_scan");
        raw.exec("INSERT INTO source_scan SELECT id, 0, '/x.pcd', '" +
                 std::string(64, 'c') + "', '', zeroblob(128) FROM model "
                 "WHERE name = 'f'");
    }
    const CheckReport report = db.check();
    EXPECT_FALSE(report.ok);
    const std::string all = fmt::format("{}", fmt::join(report.problems, "\n"));
    EXPECT_NE(all.find("model 'e': source_kind 'scans' but 0 source_scan rows"),
              std::string::npos) << all;
    EXPECT_NE(all.find("model 'f': source_kind 'cad' but 1 source_scan rows"),
              std::string::npos) << all;
}

TEST_F(ModelDatabaseTest, SchemaVersion2IsMigratedAndItsModelsComeFromCad) {
    const fs::path path = dir_ / "v2.db";
    const ModelRecord old = make_record("old", 2, 2);
    {
        ModelDatabase db(path);
        db.insert(old);
    }
    {
        RawDb raw(path);
        undo_migration_4(raw);
        raw.exec("DROP TABLE source_scan");
        raw.exec("ALTER TABLE model DROP COLUMN source_kind");
        raw.exec("PRAGMA user_version = 2");
    }
    ModelDatabase db(path);
    EXPECT_EQ(db.schema_version_found(), 2);
    const ModelRecord got = db.load("old");
    EXPECT_EQ(got.info.source_kind, "cad");
    expect_same_record(got, old);
    db.insert(make_captured("new"));
    EXPECT_EQ(db.load("new").info.scans.size(), 2u);
    EXPECT_TRUE(db.check().ok);
}

TEST_F(ModelDatabaseTest, FreshDatabaseHasSchemaVersionApplicationIdAndWal) {
    const fs::path path = dir_ / "new.db";
    ASSERT_FALSE(fs::exists(path));
    {
        ModelDatabase db(path);
        EXPECT_EQ(db.schema_version(), kSchemaVersion);
        EXPECT_TRUE(db.list().empty());
        EXPECT_TRUE(db.check().ok);
    }
    RawDb raw(path);
    EXPECT_EQ(raw.integer("PRAGMA user_version"), kSchemaVersion);
    EXPECT_EQ(raw.integer("PRAGMA application_id"), kArtisanApplicationId);
    EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");
    for (const char* table :
         {"model", "mesh", "oriented_points", "spin_stack", "library_stack",
          "library_stack_member", "detail_mesh"})
        EXPECT_EQ(
            raw.integer(
                std::string("SELECT count(*) FROM sqlite_schema WHERE type = "
                            "'table' AND name = '") +
                table + "'"),
            1)
            << table;
    EXPECT_EQ(raw.integer("SELECT count(*) FROM library_stack"), 0);
}

TEST_F(ModelDatabaseTest, ZeroByteFileIsInitialised) {
    const fs::path path = dir_ / "empty.db";
    write_file(path, "");
    ModelDatabase db(path, {.create = false});
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    EXPECT_EQ(db.schema_version_found(), 0);
    db.insert(make_record("m"));
    EXPECT_EQ(names(db.list()), std::vector<std::string>{"m"});
}

// ---- replace
// --------------------------------------------------------------------------------

TEST_F(ModelDatabaseTest, DuplicateNameIsRefusedUnlessReplace) {
    const fs::path path = dir_ / "models.db";
    const ModelRecord first = make_record("part", 2, 1, 2);
    const ModelRecord second =
        make_record("part", 1, 2, 1);  // other mesh size and stacks
    ModelDatabase db(path);
    db.insert(first);
    expect_error<InputError>([&] { db.insert(second); },
                             {"model 'part' already exists in " +
                              path.string() + " (use --replace)"});
    expect_same_record(db.load("part"), first);

    db.insert(second, {.replace = true, .on_stage = {}});
    EXPECT_EQ(names(db.list()), std::vector<std::string>{"part"});
    expect_same_record(db.load("part"), second);
    EXPECT_EQ(table_counts(path), (std::array<std::int64_t, 5>{1, 1, 1, 1, 0}));
    EXPECT_TRUE(db.check().ok);
}

// ---- atomicity
// ------------------------------------------------------------------------------

TEST_F(ModelDatabaseTest, FailureInAnyStageLeavesDatabaseUnchanged) {
    const fs::path path = dir_ / "models.db";
    const ModelRecord keep = make_record("keep", 2, 1, 2);
    ModelDatabase db(path);
    db.insert(keep);
    const auto before_names = names(db.list());
    const auto before_counts = table_counts(path);

    for (const std::string stage :
         {"model", "mesh", "points", "detail", "stack"}) {
        SCOPED_TRACE(stage);
        InsertOptions options{.on_stage = [&](std::string_view s) {
            if (s == stage) throw StageFailure("injected at " + stage);
        }};
        EXPECT_THROW(db.insert(make_record("victim", 2, 3, 2), options),
                     StageFailure);
        EXPECT_EQ(names(db.list()), before_names);
        EXPECT_EQ(table_counts(path), before_counts);
        EXPECT_TRUE(db.check().ok);

        // A failed replace keeps the old model: delete and insert are one
        // transaction.
        options.replace = true;
        EXPECT_THROW(db.insert(make_record("keep", 1, 3, 1), options),
                     StageFailure);
        expect_same_record(db.load("keep"), keep);
        EXPECT_EQ(table_counts(path), before_counts);
    }
    // The connection is still usable.
    db.insert(make_record("victim", 2, 2, 2));
    EXPECT_EQ(names(db.list()), (std::vector<std::string>{"keep", "victim"}));
}

TEST_F(ModelDatabaseTest, KillDuringInsertLeavesNoPartialModel) {
    const fs::path path = dir_ / "models.db";
    const ModelRecord keep = make_record("keep", 2, 1, 2);
    { ModelDatabase(path).insert(keep); }  // closed before fork()

    const pid_t pid = fork_child([&] {
        ModelDatabase db(path);
        db.insert(make_record("victim", 3, 2, 2),
                  {.on_stage = [](std::string_view s) {
                      if (s == "stack") std::raise(SIGKILL);
                  }});
        std::_Exit(3);  // not reached
    });
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status))
        << "child exited normally with " << WEXITSTATUS(status);
    ASSERT_EQ(WTERMSIG(status), SIGKILL);

    ModelDatabase db(path);
    EXPECT_FALSE(db.find("victim").has_value());
    EXPECT_EQ(names(db.list()), std::vector<std::string>{"keep"});
    const CheckReport report = db.check();
    EXPECT_TRUE(report.ok) << (report.problems.empty()
                                   ? ""
                                   : report.problems.front());
    EXPECT_EQ(table_counts(path), (std::array<std::int64_t, 5>{1, 1, 1, 2, 1}));
    expect_same_record(db.load("keep"), keep);

    const ModelRecord victim = make_record("victim", 3, 2, 2);
    db.insert(victim);
    expect_same_record(db.load("victim"), victim);
}

/// "p<c>_m<k>": model k of child c (snprintf: g++ 12 warns falsely on chained
/// string +).
std::string child_model_name(int c, int k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "p%d_m%d", c, k);
    return buf;
}

// ---- concurrency
// ----------------------------------------------------------------------------

TEST_F(ModelDatabaseTest,
       ConcurrentProcessesCreateAndFillOneFileLosingNothing) {
    const fs::path path =
        dir_ / "shared.db";  // does not exist yet: creation races too
    constexpr int kChildren = 4, kModelsEach = 5;
    int gate[2];
    ASSERT_EQ(pipe(gate), 0);
    std::vector<pid_t> children;
    for (int c = 0; c < kChildren; ++c) {
        children.push_back(fork_child([&, c] {
            close(gate[1]);
            char byte;
            while (read(gate[0], &byte, 1) > 0) {
            }  // EOF once the parent closes its end: all children start
               // together
            ModelDatabase db(path);
            for (int k = 0; k < kModelsEach; ++k)
                db.insert(
                    make_record(child_model_name(c, k), 2,
                                static_cast<std::uint64_t>(10 * c + k + 1), 2));
        }));
    }
    close(gate[0]);
    close(gate[1]);  // opens the gate
    for (pid_t pid : children) {
        int status = 0;
        ASSERT_EQ(waitpid(pid, &status, 0), pid);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
            << "child " << pid << " failed";
    }

    ModelDatabase db(path);
    std::vector<std::string> expected;
    for (int c = 0; c < kChildren; ++c)
        for (int k = 0; k < kModelsEach; ++k)
            expected.push_back(child_model_name(c, k));
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names(db.list()), expected);
    const CheckReport report = db.check();
    EXPECT_TRUE(report.ok) << (report.problems.empty()
                                   ? ""
                                   : report.problems.front());
    EXPECT_EQ(report.models, kChildren * kModelsEach);
    EXPECT_EQ(report.stacks, 2 * kChildren * kModelsEach);
    expect_same_record(db.load("p3_m4"), make_record("p3_m4", 2, 35, 2));
}

TEST_F(ModelDatabaseTest, WriterWaitsForBusyTimeoutThenFailsNamingTheFile) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path, {.busy_timeout_ms = 300});
    RawDb other(path);
    other.exec("BEGIN IMMEDIATE");  // another writer holds the lock
    const auto start = std::chrono::steady_clock::now();
    expect_error<DatabaseError>([&] { db.insert(make_record("m")); },
                                {path.string(), "database is locked"});
    EXPECT_GE(std::chrono::steady_clock::now() - start,
              std::chrono::milliseconds(250));
    other.exec("ROLLBACK");
    db.insert(make_record("m"));  // the lock is free again
    EXPECT_TRUE(db.find("m").has_value());
}

// ---- files that are not (usable) artisan databases
// -----------------------------------------

TEST_F(ModelDatabaseTest, TextFileIsNotAnSqliteDatabase) {
    const fs::path path = dir_ / "notes.txt";
    const std::string text = "this is a text file, not a database\n";
    write_file(path, text);
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path); },
        {path.string() + ": is not an SQLite database"});
    EXPECT_EQ(read_file(path), text);  // untouched
}

TEST_F(ModelDatabaseTest, RandomBytesAreNotAnSqliteDatabase) {
    const fs::path path = dir_ / "noise.bin";
    std::mt19937_64 rng(7);
    std::string bytes(8192, '\0');
    for (char& b : bytes) b = static_cast<char>(rng() & 0xff);
    write_file(path, bytes);
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path); },
        {path.string() + ": is not an SQLite database"});
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path, {.read_only = true}); },
        {path.string() + ": is not an SQLite database"});
    EXPECT_EQ(read_file(path), bytes);
}

TEST_F(ModelDatabaseTest, ForeignSqliteDatabaseIsRefusedAndLeftUntouched) {
    const fs::path path = dir_ / "foreign.db";
    {
        RawDb raw(path);
        raw.exec("CREATE TABLE invoices (id INTEGER PRIMARY KEY, total REAL)");
    }
    const std::string message =
        path.string() +
        ": is an SQLite database but not an Artisan model database";
    expect_error<DatabaseError>([&] { ModelDatabase db(path); }, {message});
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path, {.read_only = true}); }, {message});
    RawDb raw(path);
    EXPECT_EQ(raw.text("PRAGMA journal_mode"),
              "delete");  // not switched to WAL
    EXPECT_EQ(raw.integer("SELECT count(*) FROM sqlite_schema"), 1);
    EXPECT_EQ(raw.integer("PRAGMA user_version"), 0);
}

TEST_F(ModelDatabaseTest, OtherApplicationIdIsRefused) {
    const fs::path path = dir_ / "other.db";
    { RawDb(path).exec("PRAGMA application_id = 1234"); }
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path); },
        {path.string() +
         ": is an SQLite database but not an Artisan model database"});
}

TEST_F(ModelDatabaseTest, NewerSchemaVersionIsRefused) {
    const fs::path path = dir_ / "future.db";
    { ModelDatabase(path).insert(make_record("m")); }
    { RawDb(path).exec("PRAGMA user_version = 99"); }
    const std::string message =
        path.string() +
        ": schema version 99 is newer than this build supports (" +
        std::to_string(kSchemaVersion) +
        "); "
        "upgrade artisan";
    expect_error<DatabaseError>([&] { ModelDatabase db(path); }, {message});
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path, {.read_only = true}); }, {message});
    EXPECT_EQ(RawDb(path).integer("PRAGMA user_version"), 99);
}

TEST_F(ModelDatabaseTest, MissingFileIsNotCreatedWhenReadOnlyOrCreateIsOff) {
    const fs::path path = dir_ / "missing.db";
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path, {.read_only = true}); },
        {path.string(), "does not exist"});
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(path, {.create = false}); },
        {path.string(), "does not exist"});
    EXPECT_FALSE(fs::exists(path));
    expect_error<DatabaseError>(
        [&] { ModelDatabase db(dir_ / "no_such_dir" / "x.db"); },
        {(dir_ / "no_such_dir" / "x.db").string()});
}

TEST_F(ModelDatabaseTest, ReadOnlyConnectionReadsButRefusesWrites) {
    const fs::path path = dir_ / "models.db";
    const ModelRecord m = make_record("m", 2, 1, 1);
    { ModelDatabase(path).insert(m); }
    ModelDatabase db(path, {.read_only = true});
    expect_same_record(db.load("m"), m);
    EXPECT_TRUE(db.check().ok);
    expect_error<DatabaseError>([&] { db.insert(make_record("n")); },
                                {path.string(), "read-only"});
    expect_error<DatabaseError>([&] { db.remove("m"); },
                                {path.string(), "read-only"});
    expect_error<DatabaseError>([&] { db.put_stack("m", m.stacks[0]); },
                                {path.string(), "read-only"});
    EXPECT_EQ(names(db.list()), std::vector<std::string>{"m"});
}

TEST_F(ModelDatabaseTest, InconsistentRecordsAreRejectedWithoutWriting) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path);
    auto rejects = [&](const ModelRecord& r, const std::string& part) {
        expect_error<InputError>([&] { db.insert(r); }, {part});
    };
    {
        ModelRecord r = make_record("bad");
        r.points.points.conservativeResize(r.points.points.rows() - 1, 3);
        r.points.normals.conservativeResize(r.points.normals.rows() - 1, 3);
        rejects(r,
                "model 'bad': OrientedPoints has 161 points but the mesh has "
                "162 vertices");
    }
    {
        ModelRecord r = make_record("bad");
        r.points.normals.conservativeResize(10, 3);
        rejects(r, "162 points but 10 normals");
    }
    {
        ModelRecord r = make_record("bad");
        r.stacks.clear();
        rejects(r, "no spin stack");
    }
    {
        ModelRecord r = make_record("bad");
        r.stacks[1].images = random_stack(100, kParamsB.image_width_bins, 5);
        rejects(r, "stack 1 (" + params_key(kParamsB) +
                       ") has 100 rows, expected 162");
    }
    {
        ModelRecord r = make_record("bad");
        r.stacks[0].images = SpinStack::Zero(162, 63);
        rejects(r, "has 63 columns, expected 64");
    }
    {
        ModelRecord r = make_record("bad");
        r.stacks[0].params.bin_size_m = 0;  // unresolved
        rejects(r, "bin_size_m");
    }
    {
        ModelRecord r = make_record("bad");
        r.stacks[1] = r.stacks[0];
        rejects(r, "stacks 0 and 1 have the same parameters");
    }
    {
        ModelRecord r = make_record("");
        rejects(r, "ModelInfo.name must not be empty");
    }
    {
        ModelRecord r = make_record("bad");
        r.info.hausdorff_m = std::numeric_limits<double>::quiet_NaN();
        rejects(r, "ModelInfo.hausdorff_m must be finite");
    }
    EXPECT_TRUE(db.list().empty());
    EXPECT_EQ(table_counts(path), (std::array<std::int64_t, 5>{0, 0, 0, 0, 0}));
}

// ---- migration
// ------------------------------------------------------------------------------

TEST_F(ModelDatabaseTest, VersionZeroArtisanFileIsMigrated) {
    const fs::path path = dir_ / "v0.db";
    {
        RawDb(path).exec("PRAGMA application_id = " +
                         std::to_string(kArtisanApplicationId));
    }
    ASSERT_EQ(RawDb(path).integer("PRAGMA user_version"), 0);
    {
        ModelDatabase db(path);
        EXPECT_EQ(db.schema_version(), kSchemaVersion);
        db.insert(make_record("m"));
    }
    RawDb raw(path);
    EXPECT_EQ(raw.integer("PRAGMA user_version"), kSchemaVersion);
    EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");
    EXPECT_EQ(raw.integer("SELECT count(*) FROM model"), 1);
}

TEST_F(ModelDatabaseTest, FailedMigrationRollsBackAndNamesFileAndSqliteError) {
    const fs::path path = dir_ / "broken_v0.db";
    {
        RawDb raw(path);
        raw.exec("PRAGMA application_id = " +
                 std::to_string(kArtisanApplicationId));
        raw.exec("CREATE TABLE model (x)");  // collides with 001_initial.sql
    }
    expect_error<DatabaseError>([&] { ModelDatabase db(path); },
                                {path.string(), "migration 001_initial.sql",
                                 "table model already exists"});
    RawDb raw(path);
    EXPECT_EQ(raw.integer("PRAGMA user_version"), 0);
    EXPECT_EQ(
        raw.integer("SELECT count(*) FROM sqlite_schema WHERE name = 'mesh'"),
        0);
}

// ---- remove, put_stack, check
// --------------------------------------------------------------

TEST_F(ModelDatabaseTest, RemoveCascadesToEveryOwnedRow) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path);
    const std::int64_t a = db.insert(make_record("a", 2, 1, 2));
    const std::int64_t b = db.insert(make_record("b", 2, 2, 2));
    EXPECT_TRUE(db.remove("a"));
    EXPECT_FALSE(db.remove("a"));
    EXPECT_FALSE(db.remove("never"));
    {
        RawDb raw(path);
        for (const char* table : {"mesh", "oriented_points", "spin_stack"}) {
            const std::string count = std::string("SELECT count(*) FROM ") +
                                      table + " WHERE model_id = ";
            EXPECT_EQ(raw.integer(count + std::to_string(a)), 0) << table;
            EXPECT_GT(raw.integer(count + std::to_string(b)), 0) << table;
        }
        EXPECT_EQ(
            raw.integer("SELECT count(*) FROM spin_stack s WHERE NOT EXISTS "
                        "(SELECT 1 FROM model m WHERE m.id = s.model_id)"),
            0);
    }
    EXPECT_EQ(names(db.list()), std::vector<std::string>{"b"});
    EXPECT_TRUE(db.check().ok);

    // Ids are never reused, not even the highest one after its model was
    // removed.
    ASSERT_TRUE(db.remove("b"));
    const std::int64_t c = db.insert(make_record("c", 2, 3, 1));
    EXPECT_GT(c, b);
}

TEST_F(ModelDatabaseTest, PutStackAddsAndReplacesOneStack) {
    ModelDatabase db(dir_ / "models.db");
    const ModelRecord m = make_record("m", 2, 1, 1);
    db.insert(m);
    const Eigen::Index n = m.points.size();
    const StackRecord added{kParamsB,
                            random_stack(n, kParamsB.image_width_bins, 11)};
    db.put_stack("m", added);
    EXPECT_EQ(
        db.find("m")->stack_keys,
        (std::vector<std::string>{params_key(kParamsA), params_key(kParamsB)}));
    EXPECT_TRUE(same_bytes(*db.load_stack("m", kParamsB), added.images));

    const StackRecord replaced{kParamsA,
                               random_stack(n, kParamsA.image_width_bins, 12)};
    db.put_stack("m", replaced);
    EXPECT_EQ(db.find("m")->stack_keys.size(), 2u);
    EXPECT_TRUE(same_bytes(*db.load_stack("m", kParamsA), replaced.images));
    EXPECT_FALSE(same_bytes(*db.load_stack("m", kParamsA), m.stacks[0].images));
    EXPECT_TRUE(db.check().ok);

    expect_error<InputError>([&] { db.put_stack("nope", added); },
                             {"model 'nope' is not in"});
    expect_error<InputError>(
        [&] {
            db.put_stack("m", {kParamsMissing, random_stack(n - 1, 10, 13)});
        },
        {"rows, expected " + std::to_string(n)});
    expect_error<InputError>(
        [&] {
            db.put_stack("m", {SpinImageParams{.bin_size_m = -1},
                               random_stack(n, 15, 14)});
        },
        {"bin_size_m"});
    EXPECT_EQ(db.find("m")->stack_keys.size(), 2u);
}

TEST_F(ModelDatabaseTest, CheckReportsMissingRowsBadSizesAndDanglingKeys) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path);
    const std::int64_t a = db.insert(make_record("a", 2, 1, 2));
    const std::int64_t b = db.insert(make_record("b", 2, 2, 1));
    ASSERT_TRUE(db.check().ok);
    {
        RawDb raw(path);  // foreign_keys is off on this connection
        raw.exec("PRAGMA ignore_check_constraints = ON");
        raw.exec("DELETE FROM oriented_points WHERE model_id = " +
                 std::to_string(b));
        raw.exec(
            "UPDATE spin_stack SET row_count = row_count + 1 WHERE model_id "
            "= " +
            std::to_string(a) + " AND image_width_bins = 5");
        raw.exec(
            "INSERT INTO spin_stack (model_id, params_key, bin_size_m, "
            "image_width_bins, "
            "support_angle_deg, row_count, col_count, images, created_utc) "
            "VALUES (999, 'k', 0.1, 2, 60, 0, 4, x'', 'now')");
    }
    const CheckReport report = db.check();
    EXPECT_FALSE(report.ok);
    auto has = [&](const std::string& part) {
        for (const auto& p : report.problems)
            if (p.find(part) != std::string::npos) return true;
        return false;
    };
    EXPECT_TRUE(has("model 'b' has no oriented points"))
        << ::testing::PrintToString(report.problems);
    EXPECT_TRUE(
        has("model 'a': stack '" + params_key(kParamsB) + "': images has"))
        << ::testing::PrintToString(report.problems);
    EXPECT_TRUE(has("163 rows but the model has 162 oriented points"))
        << ::testing::PrintToString(report.problems);
    EXPECT_TRUE(has("foreign_key_check: row"))
        << ::testing::PrintToString(report.problems);
    EXPECT_EQ(report.models, 2);
    EXPECT_EQ(report.stacks, 4);
    expect_error<DatabaseError>([&] { db.load("b"); },
                                {path.string(), "no oriented_points row"});
    expect_error<DatabaseError>([&] { db.load_stack("a", kParamsB); },
                                {path.string(), "bytes, expected"});
}

// ---- sha256_file
// ----------------------------------------------------------------------------

// ---- library index and near-symmetries
// --------------------------------------------------------

/// The stored kParamsA stacks of `names`, for build_library_index().
struct StoredStacks : StackSource {
    const ModelDatabase& db;
    std::vector<std::string> names;
    StoredStacks(const ModelDatabase& d, std::vector<std::string> n) : db(d), names(std::move(n)) {}
    int models() const override { return int(names.size()); }
    SpinStack stack(int k) const override { return *db.load_stack(names[std::size_t(k)], kParamsA); }
};

/// The record of an index over every model of `db`, at its revision now.
LibraryIndexRecord index_record(const ModelDatabase& db) {
    LibraryIndexRecord r;
    r.built_at_revision = db.library_revision();
    for (const auto& m : db.list()) r.models.push_back(m.name);
    IndexBuildReport report;
    const LibraryIndex index =
        build_library_index(StoredStacks(db, r.models), {.duplicate_distance = 0}, &report);
    r.params = kParamsA;
    r.pca = index.pca();
    r.projections = index.projections();
    for (const auto& e : index.entries()) r.entry_points.push_back(e.point);
    for (const auto& m : report.per_model) r.model_rows.push_back(m.representatives);
    r.member_offsets = index.members_offset();
    r.members = index.members();
    r.forest = index.serialize_forest();
    return r;
}

TEST_F(ModelDatabaseTest, LibraryIndexRoundTripsExactlyAndGoesStaleWithTheLibrary) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path);
    db.insert(make_record("b", 2, 1, 2));
    db.insert(make_record("a", 1, 2, 1));
    db.insert(make_record("c", 2, 3, 1));
    const std::int64_t rev = db.library_revision();
    const LibraryIndexRecord rec = index_record(db);
    EXPECT_EQ(rec.models, (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_EQ(rec.built_at_revision, rev);
    db.put_index(rec);
    EXPECT_EQ(db.library_revision(), rev);  // storing the index is no model change
    bool stale = true;
    const auto got = db.load_index(std::nullopt, &stale);
    ASSERT_TRUE(got);
    EXPECT_FALSE(stale);
    EXPECT_EQ(params_key(got->params), params_key(kParamsA));
    EXPECT_TRUE(same_bytes(got->projections, rec.projections));
    EXPECT_TRUE(same_bytes(Eigen::MatrixXf(got->pca.basis), Eigen::MatrixXf(rec.pca.basis)));
    EXPECT_TRUE(same_bytes(Eigen::VectorXf(got->pca.mean), Eigen::VectorXf(rec.pca.mean)));
    EXPECT_EQ(got->pca.energy, rec.pca.energy);
    EXPECT_EQ(got->models, rec.models);
    EXPECT_EQ(got->model_rows, rec.model_rows);
    EXPECT_EQ(got->entry_points, rec.entry_points);
    EXPECT_EQ(got->member_offsets, rec.member_offsets);
    EXPECT_EQ(got->members, rec.members);
    EXPECT_EQ(got->forest, rec.forest);
    std::vector<IndexEntry> entries;
    for (std::size_t k = 0; k < got->models.size(); ++k)
        for (std::int64_t i = 0; i < got->model_rows[k]; ++i)
            entries.push_back({int(k), got->entry_points[entries.size()]});
    const LibraryIndex index(got->pca, got->projections, entries, got->member_offsets,
                             got->members, 3, got->forest);
    // A row of model b's own stack finds model b (index order a, b, c).
    const auto found = index.match(db.load_stack("b", kParamsA)->topRows(5));
    for (const auto& list : found) {
        ASSERT_FALSE(list.empty());
        EXPECT_EQ(list.front().model, 1);
    }
    ASSERT_EQ(db.list_indexes().size(), 1u);
    EXPECT_FALSE(db.list_indexes()[0].stale);
    EXPECT_EQ(db.list_indexes()[0].models, 3);
    EXPECT_TRUE(db.check().ok);

    // Any change to a model makes it stale, and an index built before the
    // change is refused.
    db.insert(make_record("d", 1, 4, 1));
    EXPECT_GT(db.library_revision(), rev);
    db.load_index(std::nullopt, &stale);
    EXPECT_TRUE(stale);
    EXPECT_TRUE(db.list_indexes()[0].stale);
    expect_error<DatabaseError>([&] { db.put_index(rec); }, {path.string(), "changed"});
    const LibraryIndexRecord again = index_record(db);
    db.put_index(again);
    db.load_index(std::nullopt, &stale);
    EXPECT_FALSE(stale);
    EXPECT_EQ(db.list_indexes().size(), 1u);  // replaced, one per parameter set
    const std::int64_t before = db.library_revision();
    db.remove("a");
    EXPECT_GT(db.library_revision(), before);
    db.load_index(std::nullopt, &stale);
    EXPECT_TRUE(stale);
    db.put_stack("b", {kParamsB, random_stack(db.load("b").points.size(),
                                             kParamsB.image_width_bins, 9)});
    EXPECT_TRUE(db.drop_index(kParamsA));
    EXPECT_FALSE(db.drop_index(kParamsA));
    EXPECT_FALSE(db.load_index(std::nullopt));
    db.put_index(index_record(db));
    EXPECT_EQ(db.drop_all_indexes(), 1);
    EXPECT_EQ(db.drop_all_indexes(), 0);
    EXPECT_TRUE(db.check().ok);
}

TEST_F(ModelDatabaseTest, InconsistentLibraryIndexIsRefused) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path);
    db.insert(make_record("a", 1, 2, 1));
    LibraryIndexRecord rec = index_record(db);
    LibraryIndexRecord unknown = rec;
    unknown.models = {"nobody"};
    expect_error<InputError>([&] { db.put_index(unknown); }, {"nobody"});
    LibraryIndexRecord short_rows = rec;
    short_rows.model_rows[0] -= 1;
    expect_error<InputError>([&] { db.put_index(short_rows); }, {"rows"});
    EXPECT_FALSE(db.load_index(std::nullopt));
}

TEST_F(ModelDatabaseTest, NearSymmetriesRoundTripAndGoWithTheirModel) {
    const fs::path path = dir_ / "models.db";
    ModelDatabase db(path);
    db.insert(make_record("a", 1, 2, 1));
    const std::int64_t rev = db.library_revision();
    const std::string text = R"([{"angle_deg":120.0,"exact":false}])";
    db.put_near_symmetries("a", "key1", text);
    EXPECT_EQ(db.library_revision(), rev);  // no model change
    EXPECT_EQ(db.load_near_symmetries("a", "key1"), text);
    EXPECT_FALSE(db.load_near_symmetries("a", "key2"));
    db.put_near_symmetries("a", "key1", "[]");
    EXPECT_EQ(db.load_near_symmetries("a", "key1"), "[]");
    expect_error<InputError>([&] { db.put_near_symmetries("b", "key1", "[]"); }, {"'b'"});
    db.insert(make_record("a", 1, 3, 1), {.replace = true});
    EXPECT_FALSE(db.load_near_symmetries("a", "key1"));
}

TEST_F(ModelDatabaseTest, SchemaVersion3IsMigratedToTheIndexAndRevision) {
    const fs::path path = dir_ / "v3.db";
    {
        ModelDatabase db(path);
        db.insert(make_record("old", 2, 2));
    }
    {
        RawDb raw(path);
        undo_migration_4(raw);
        raw.exec("PRAGMA user_version = 3");
    }
    ModelDatabase db(path);
    EXPECT_EQ(db.schema_version_found(), 3);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    EXPECT_EQ(db.library_revision(), 0);
    db.put_index(index_record(db));
    bool stale = true;
    ASSERT_TRUE(db.load_index(std::nullopt, &stale));
    EXPECT_FALSE(stale);
    EXPECT_TRUE(db.check().ok);
}

TEST_F(ModelDatabaseTest, Sha256OfKnownFiles) {
    write_file(dir_ / "abc.txt", "abc");
    EXPECT_EQ(
        sha256_file(dir_ / "abc.txt"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    write_file(dir_ / "empty.txt", "");
    EXPECT_EQ(
        sha256_file(dir_ / "empty.txt"),
        "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    write_file(dir_ / "million_a.txt",
               std::string(1000000, 'a'));  // spans several reads
    EXPECT_EQ(
        sha256_file(dir_ / "million_a.txt"),
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    expect_error<FormatError>([&] { sha256_file(dir_ / "missing.stl"); },
                              {(dir_ / "missing.stl").string(), "cannot open"});
    expect_error<FormatError>([&] { sha256_file(dir_ / ""); },
                              {"is a directory"});
}

}  // namespace
}  // namespace artisan::modeldb
