#include "artisan/import/import_mesh.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"

namespace artisan::import {
namespace {

std::filesystem::path data(const std::string& name) {
    const char* d = std::getenv("ARTISAN_TEST_DATA");
    return std::filesystem::path(d ? d : "tests/data") / name;
}
std::filesystem::path source_dir() {
    const char* s = std::getenv("ARTISAN_SOURCE_DIR");
    return s ? s : ".";
}

void expect_box(const ImportResult& r, double scale_to_m) {
    // 100 x 200 x 300 mm with a corner at the origin, in the file's unit times
    // its scale.
    Box3 b = bounding_box(r.mesh);
    const double tol = 1e-6 * scale_to_m * 300;
    EXPECT_NEAR(b.min.x(), 0, tol);
    EXPECT_NEAR(b.min.y(), 0, tol);
    EXPECT_NEAR(b.min.z(), 0, tol);
    EXPECT_NEAR(b.max.x(), 0.1 * scale_to_m, tol);
    EXPECT_NEAR(b.max.y(), 0.2 * scale_to_m, tol);
    EXPECT_NEAR(b.max.z(), 0.3 * scale_to_m, tol);
    EXPECT_EQ(r.mesh.n_vertices(), 8u);
    EXPECT_EQ(r.mesh.n_faces(), 12u);
    for (auto vh : r.mesh.vertices()) EXPECT_FALSE(r.mesh.is_boundary(vh));
    // Closed and outward: the signed volume is +0.006 m^3 (times scale^3).
    double vol = 0;
    for (auto fh : r.mesh.faces()) {
        auto it = r.mesh.cfv_begin(fh);
        auto a = r.mesh.point(*it++), b2 = r.mesh.point(*it++),
             c = r.mesh.point(*it);
        vol += (a | (b2 % c)) / 6.0;
    }
    EXPECT_NEAR(vol, 0.006 * std::pow(scale_to_m, 3),
                1e-6 * 0.006 * std::pow(scale_to_m, 3));
}

struct FormatCase {
    const char* file;
    const char*
        unit;  // --unit given (mm for the files that do not declare one)
    const char* unit_source;  // "option" or "file"
};

class ImportEveryFormat : public ::testing::TestWithParam<FormatCase> {};

TEST_P(ImportEveryFormat, BoxInMetres) {
    const auto& c = GetParam();
    ImportResult r =
        import_mesh(data(c.file), {.unit = c.unit, .unit_is_explicit = true});
    EXPECT_EQ(r.unit_source, c.unit_source);
    expect_box(r, 1.0);
    EXPECT_FALSE(r.format.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Formats, ImportEveryFormat,
    ::testing::Values(
        FormatCase{"box_ascii.stl", "mm", "option"},
        FormatCase{"box_binary.stl", "mm", "option"},
        FormatCase{"box.obj", "mm", "option"},
        FormatCase{"box.ply", "mm", "option"},
        FormatCase{"box_binary.ply", "mm", "option"},
        FormatCase{"box.off", "mm", "option"},
        FormatCase{"box.gltf", "mm",
                   "file"},  // glTF is metres whatever --unit says
        FormatCase{"box_mm.dae", "m", "file"},  // Collada <unit meter="0.001">
        FormatCase{"box.3ds", "mm", "option"}),
    [](const auto& info) {
        std::string n = info.param.file;
        for (char& ch : n)
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
        return n;
    });

TEST(ImportMesh, UnitScaling) {
    expect_box(import_mesh(data("box_ascii.stl"), {.unit = "mm"}), 1.0);
    expect_box(import_mesh(data("box_ascii.stl"), {.unit = "cm"}), 10.0);
    expect_box(import_mesh(data("box_ascii.stl"), {.unit = "m"}), 1000.0);
    expect_box(import_mesh(data("box_ascii.stl"), {.unit = "in"}), 25.4);
    expect_box(import_mesh(data("box_ascii.stl"), {.unit = "ft"}), 304.8);
    ImportResult r = import_mesh(data("box_ascii.stl"), {.unit = "in"});
    EXPECT_EQ(r.metres_per_unit, 0.0254);
    EXPECT_EQ(r.unit, "in");
    EXPECT_THROW(import_mesh(data("box_ascii.stl"), {.unit = "furlong"}),
                 InputError);
}

TEST(ImportMesh, DeclaredUnitOverridesExplicitOptionWithAWarning) {
    ImportResult r =
        import_mesh(data("box.gltf"), {.unit = "mm", .unit_is_explicit = true});
    EXPECT_EQ(r.unit, "m");
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("declares"), std::string::npos);
    ImportResult d = import_mesh(data("box_mm.dae"));
    EXPECT_EQ(d.unit, "mm");
    EXPECT_EQ(d.metres_per_unit, 0.001);
    EXPECT_TRUE(d.warnings.empty());  // default unit, not explicit: no warning
}

TEST(ImportMesh, FlattensHierarchyWithNodeTransforms) {
    ImportResult r = import_mesh(data("hierarchy.gltf"));
    EXPECT_EQ(r.instances, 2u);
    EXPECT_EQ(r.mesh.n_vertices(), 16u);
    EXPECT_EQ(r.mesh.n_faces(), 24u);
    Box3 b = bounding_box(r.mesh);
    EXPECT_NEAR(b.min.x(), 0.0, 1e-6);
    EXPECT_NEAR(b.min.y(), 0.0, 1e-6);
    EXPECT_NEAR(b.min.z(), 1.0, 1e-6);
    EXPECT_NEAR(b.max.x(), 3.0, 1e-6);
    EXPECT_NEAR(b.max.y(), 3.5, 1e-6);
    EXPECT_NEAR(b.max.z(), 2.0, 1e-6);
}

TEST(ImportMesh, ReportsWhatWasCleaned) {
    ImportResult r = import_mesh(data("dirty.obj"), {.unit = "mm"});
    EXPECT_EQ(r.clean.duplicate_faces, 1u);
    EXPECT_EQ(r.clean.degenerate_faces, 2u);  // repeated index + zero area
    EXPECT_GE(r.clean.merged_vertices, 1u);
    EXPECT_EQ(r.mesh.n_faces(), 12u);
    EXPECT_EQ(r.mesh.n_vertices(), 8u);
}

void expect_rejected(const std::filesystem::path& p,
                     const std::string& reason_part = "") {
    try {
        import_mesh(p, {.unit = "mm"});
        ADD_FAILURE() << p << " was accepted";
    } catch (const FormatError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(p.string()), std::string::npos)
            << "message does not name the file: " << msg;
        if (!reason_part.empty()) {
            EXPECT_NE(msg.find(reason_part), std::string::npos) << msg;
        }
    }
}

TEST(ImportMesh, RejectsBadInputCleanly) {
    expect_rejected(data("empty.stl"), "empty");
    expect_rejected(data("truncated_binary.stl"));
    expect_rejected(data("nan.obj"), "non-finite");
    expect_rejected(data("inf.ply"), "non-finite");
    expect_rejected(data("no_triangles.obj"));
    expect_rejected(data("points_only.ply"));
    expect_rejected(data("unknown_format.xyzw"));
    expect_rejected(data("garbage.stl"));
    expect_rejected(data("does_not_exist.stl"), "no such file");
    expect_rejected(data(""), "directory");
}

TEST(ImportMesh, RejectsEveryAssimpInvalidTestModel) {
    const std::filesystem::path dir = "/usr/share/assimp/models/invalid";
    ASSERT_TRUE(std::filesystem::is_directory(dir))
        << "install assimp-testmodels";
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().filename() == "readme.txt") continue;
        SCOPED_TRACE(e.path().string());
        expect_rejected(e.path());
        ++n;
    }
    EXPECT_EQ(n, 14);  // assimp-testmodels 5.2.5
}

TEST(ImportMesh, EverySampleModelAtItsDocumentedSize) {
    const auto dir = source_dir() / "samples" / "models";
    std::ifstream is(dir / "models.json");
    ASSERT_TRUE(is);
    nlohmann::json models = nlohmann::json::parse(is);
    std::set<std::string> formats, units;
    for (const auto& m : models) {
        SCOPED_TRACE(m["file"].get<std::string>());
        ImportResult r = import_mesh(dir / m["file"].get<std::string>(),
                                     {.unit = m["unit"].get<std::string>()});
        Eigen::Vector3d size_m =
            bounding_box(r.mesh).max - bounding_box(r.mesh).min;
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(size_m[a] * 1e3, m["size_mm"][a].get<double>(), 0.5);
        const double largest_mm = size_m.maxCoeff() * 1e3;
        EXPECT_GE(largest_mm, 100.0);
        EXPECT_LE(largest_mm, 900.0);
        EXPECT_EQ(r.clean.non_manifold_faces, 0u);
        formats.insert(std::filesystem::path(m["file"].get<std::string>())
                           .extension()
                           .string());
        units.insert(m["unit"].get<std::string>());
    }
    EXPECT_GE(models.size(), 6u);
    EXPECT_GE(formats.size(), 3u);
    EXPECT_GE(units.size(), 2u);
}

}  // namespace
}  // namespace artisan::import
