#include "artisan/mesh/remesh_isotropic.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/import/import_mesh.h"
#include "fixtures/shapes.h"

namespace artisan {
namespace {

std::filesystem::path source_dir() {
    const char* s = std::getenv("ARTISAN_SOURCE_DIR");
    return s ? s : ".";
}

TEST(RemeshIsotropic, BoxOfLongThinTrianglesBecomesUniformAndKeepsItsCorners) {
    // 12 triangles, edges 0.1 .. 0.37 m, as a CAD exporter writes a box.
    Mesh box = fixtures::box({0.1, 0.2, 0.3}, 1);
    const double L = 0.01;
    RemeshResult r = remesh_isotropic(box, {.target_edge_m = L});
    EXPECT_EQ(r.target_edge_m, L);
    EXPECT_EQ(r.sharp_edges,
              12u);  // the 12 box edges (face diagonals are flat)
    EXPECT_EQ(r.corner_vertices, 8u);
    EXPECT_GT(r.before.relative_stddev(), 0.3);
    EXPECT_LT(r.after.relative_stddev(), 0.25);
    EXPECT_NEAR(r.after.mean_m, L, 0.2 * L);
    // Area 0.22 m^2 at 1 cm edges: about 2*A/(sqrt(3) L^2) = 2540 vertices.
    EXPECT_GT(r.mesh.n_vertices(), 2000u);
    EXPECT_LT(r.mesh.n_vertices(), 3200u);
    // Sharp features kept: the bounding box and every corner are exact.
    Box3 bb = bounding_box(r.mesh);
    EXPECT_NEAR(bb.min.x(), -0.05, 1e-12);
    EXPECT_NEAR(bb.max.z(), 0.15, 1e-12);
    int corners = 0;
    for (auto vh : r.mesh.vertices()) {
        const auto& p = r.mesh.point(vh);
        if (std::abs(std::abs(p[0]) - 0.05) < 1e-12 &&
            std::abs(std::abs(p[1]) - 0.1) < 1e-12 &&
            std::abs(std::abs(p[2]) - 0.15) < 1e-12)
            ++corners;
    }
    EXPECT_EQ(corners, 8);
    EXPECT_NEAR(surface_area(r.mesh), surface_area(box),
                1e-9);  // planar faces stay planar
    const double hd = hausdorff_distance(box, r.mesh, L / 4);
    EXPECT_LT(hd, 1e-9);
}

TEST(RemeshIsotropic, SphereHausdorffBelowHalfTheEdge) {
    Mesh s = fixtures::sphere(0.1, 4);
    RemeshResult r = remesh_isotropic(s, {.target_edge_m = 0.012});
    EXPECT_EQ(r.sharp_edges, 0u);
    EXPECT_LT(r.after.relative_stddev(), 0.25);
    EXPECT_LT(hausdorff_distance(s, r.mesh, 0.003), 0.006);
}

TEST(RemeshIsotropic, DefaultTargetGivesAFewThousandVertices) {
    Mesh s = fixtures::sphere(0.2, 2);
    const double L = default_target_edge_length(s, 3000);
    RemeshResult r = remesh_isotropic(s);
    EXPECT_EQ(r.refinements, 0);  // a smooth sphere needs no refinement
    EXPECT_DOUBLE_EQ(r.target_edge_m, L);
    EXPECT_GT(r.mesh.n_vertices(), 2400u);
    EXPECT_LT(r.mesh.n_vertices(), 3600u);
}

TEST(RemeshIsotropic, RejectsBadInput) {
    EXPECT_THROW(remesh_isotropic(Mesh()), InputError);
    Mesh s = fixtures::sphere(0.1, 1);
    EXPECT_THROW(remesh_isotropic(s, {.target_edge_m = -1}), InputError);
    EXPECT_THROW(remesh_isotropic(s, {.target_edge_m = 1e-6}),
                 InputError);  // ~1e10 vertices
    EXPECT_THROW(remesh_isotropic(s, {.iterations = 0}), InputError);
    EXPECT_THROW(hausdorff_distance(s, s, 0), InputError);
}

/// The targets on every sample model: sd/mean < 0.25, Hausdorff < L/2.
TEST(RemeshIsotropic, SampleModelsMeetTheTargets) {
    const auto dir = source_dir() / "samples" / "models";
    std::ifstream is(dir / "models.json");
    ASSERT_TRUE(is) << "missing " << (dir / "models.json");
    nlohmann::json models = nlohmann::json::parse(is);
    ASSERT_GE(models.size(), 6u);
    for (const auto& m : models) {
        SCOPED_TRACE(m["file"].get<std::string>());
        import::ImportResult imp =
            import::import_mesh(dir / m["file"].get<std::string>(),
                                {.unit = m["unit"].get<std::string>()});
        RemeshResult r = remesh_isotropic(imp.mesh);
        const double L = r.target_edge_m;
        EXPECT_LT(r.after.relative_stddev(), 0.25);
        EXPECT_GT(r.mesh.n_vertices(), 1500u);
        EXPECT_LT(r.mesh.n_vertices(), 6000u);
        const double hd = hausdorff_distance(imp.mesh, r.mesh, L / 4);
        EXPECT_LT(hd, 0.5 * L) << "target edge " << L;
        EXPECT_NEAR(r.hausdorff_m, hd,
                    1e-9);  // what remesh_isotropic reports is what we measure
        RecordProperty(m["name"].get<std::string>() + "_sd_over_mean",
                       std::to_string(r.after.relative_stddev()));
        std::cout << m["name"].get<std::string>() << ": " << r.mesh.n_vertices()
                  << " vertices, L = " << L * 1e3 << " mm, sd/mean "
                  << r.before.relative_stddev() << " -> "
                  << r.after.relative_stddev() << ", Hausdorff " << hd * 1e3
                  << " mm = " << hd / L << " L, refinements " << r.refinements
                  << "\n";
    }
}

}  // namespace
}  // namespace artisan
