#include "artisan/mesh/clean_triangle_soup.h"

#include <gtest/gtest.h>

#include <limits>

#include "artisan/core/error.h"
#include "fixtures/shapes.h"

namespace artisan {
namespace {

/// The box as an unwelded soup: 3 fresh vertices per triangle (as STL stores
/// it).
void soup_of(const Mesh& m, Points3& V, Faces3& F) {
    Points3 v = mesh_vertices(m);
    Faces3 f = mesh_faces(m);
    V.resize(f.rows() * 3, 3);
    F.resize(f.rows(), 3);
    for (Eigen::Index i = 0; i < f.rows(); ++i)
        for (int k = 0; k < 3; ++k) {
            V.row(3 * i + k) = v.row(f(i, k));
            F(i, k) = int(3 * i + k);
        }
}

TEST(CleanTriangleSoup, WeldsAStlStyleSoup) {
    Points3 V;
    Faces3 F;
    soup_of(fixtures::box({0.1, 0.2, 0.3}, 1), V, F);
    CleanResult r = clean_triangle_soup(V, F);
    EXPECT_EQ(r.report.input_vertices, 36u);
    EXPECT_EQ(r.report.merged_vertices, 28u);
    EXPECT_EQ(r.report.output_vertices, 8u);
    EXPECT_EQ(r.report.output_faces, 12u);
    EXPECT_EQ(r.report.degenerate_faces + r.report.duplicate_faces +
                  r.report.non_manifold_faces,
              0u);
    EXPECT_EQ(r.mesh.n_vertices(), 8u);
    for (auto vh : r.mesh.vertices())
        EXPECT_FALSE(r.mesh.is_boundary(vh));  // closed
}

TEST(CleanTriangleSoup, DropsDegenerateDuplicateAndNonManifoldFaces) {
    Mesh box = fixtures::box({0.1, 0.1, 0.1}, 1);
    Points3 V = mesh_vertices(box);
    Faces3 F = mesh_faces(box);
    const Eigen::Index nv = V.rows(), nf = F.rows();
    // Extra vertices: a midpoint of edge (0,1) of face 0 (collinear), a far
    // point, an unused point.
    V.conservativeResize(nv + 3, 3);
    V.row(nv) = 0.5 * (V.row(F(0, 0)) + V.row(F(0, 1)));
    V.row(nv + 1) << 1, 1, 1;
    V.row(nv + 2) << 5, 5, 5;
    F.conservativeResize(nf + 5, 3);
    F.row(nf) = F.row(3);                            // duplicate
    F.row(nf + 1) << F(4, 2), F(4, 1), F(4, 0);      // duplicate, other winding
    F.row(nf + 2) << F(0, 0), F(0, 0), F(0, 1);      // repeated index
    F.row(nf + 3) << F(0, 0), int(nv), F(0, 1);      // zero area (collinear)
    F.row(nf + 4) << F(0, 0), F(0, 1), int(nv + 1);  // third face on an edge
    CleanResult r = clean_triangle_soup(V, F);
    EXPECT_EQ(r.report.duplicate_faces, 2u);
    EXPECT_EQ(r.report.degenerate_faces, 2u);
    EXPECT_EQ(r.report.non_manifold_faces, 1u);
    EXPECT_EQ(r.report.output_faces, 12u);
    EXPECT_EQ(r.report.output_vertices, 8u);
    EXPECT_EQ(r.report.unreferenced_vertices,
              3u);  // midpoint, far point, unused point
}

TEST(CleanTriangleSoup, WeldTolerance) {
    Points3 V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1e-7, 0, 0;
    Faces3 F(2, 3);
    F << 0, 1, 2, 3, 2, 1;  // face 2 uses the near-copy of vertex 0: welded it
                            // folds onto face 1
    EXPECT_EQ(clean_triangle_soup(V, F).report.merged_vertices, 0u);
    CleanResult r = clean_triangle_soup(V, F, {.weld_tolerance_m = 1e-6});
    EXPECT_EQ(r.report.merged_vertices, 1u);
    EXPECT_EQ(r.report.duplicate_faces, 1u);
}

TEST(CleanTriangleSoup, RejectsNonFiniteAndBadIndices) {
    Points3 V(3, 3);
    V << 0, 0, 0, 1, 0, 0, 0, std::numeric_limits<double>::quiet_NaN(), 0;
    Faces3 F(1, 3);
    F << 0, 1, 2;
    EXPECT_THROW(clean_triangle_soup(V, F), InputError);
    V(2, 1) = 1;
    F << 0, 1, 3;
    EXPECT_THROW(clean_triangle_soup(V, F), InputError);
}

}  // namespace
}  // namespace artisan
