#include "artisan/mesh/compute_vertex_normals.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures/shapes.h"

namespace artisan {
namespace {

using fixtures::angle_deg;

TEST(ComputeVertexNormals, SphereNormalsAreRadial) {
    Mesh s = fixtures::sphere(0.25, 3);
    Normals3 n = compute_vertex_normals(s);
    Points3 v = mesh_vertices(s);
    ASSERT_EQ(n.rows(), v.rows());
    double worst = 0, sum = 0;
    for (Eigen::Index i = 0; i < n.rows(); ++i) {
        EXPECT_NEAR(n.row(i).norm(), 1.0, 1e-12);
        const double a = angle_deg(n.row(i), v.row(i));
        worst = std::max(worst, a);
        sum += a;
    }
    // One-ring plane fit on a 642-vertex icosphere (10 deg between neighbours):
    // exact where the ring is symmetric, tilted by the uneven rings next to the
    // 12 valence-5 vertices.
    EXPECT_LT(sum / double(n.rows()), 0.5);
    EXPECT_LT(worst, 1.0);
}

TEST(ComputeVertexNormals, CubeFacesAxisNormalsEdgesOutward) {
    Mesh b = fixtures::box({0.2, 0.2, 0.2}, 4);
    Normals3 n = compute_vertex_normals(b);
    Points3 v = mesh_vertices(b);
    int interior = 0;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
        Eigen::Vector3d p = v.row(i);
        int on_faces = 0, axis = -1;
        for (int a = 0; a < 3; ++a)
            if (std::abs(std::abs(p[a]) - 0.1) < 1e-12) {
                ++on_faces;
                axis = a;
            }
        EXPECT_GT(n.row(i).dot(p), 0.0)
            << "vertex " << i << " normal points inward";
        if (on_faces == 1) {  // inside a face: exactly the face normal
            Eigen::Vector3d expect = Eigen::Vector3d::Zero();
            expect[axis] = p[axis] > 0 ? 1 : -1;
            EXPECT_LT(angle_deg(n.row(i), expect), 1e-6) << "vertex " << i;
            ++interior;
        }
    }
    EXPECT_EQ(interior, 6 * 9);  // 3x3 interior vertices per face
}

TEST(ComputeVertexNormals, OrientationFollowsWinding) {
    Mesh s = fixtures::sphere(0.1, 2);
    Points3 v = mesh_vertices(s);
    Faces3 f = mesh_faces(s);
    f.col(1).swap(f.col(2));  // reverse every face
    Mesh flipped = mesh_from_arrays(v, f);
    Normals3 a = compute_vertex_normals(s), b = compute_vertex_normals(flipped);
    EXPECT_LT((a + b).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ComputeVertexNormals, OrientedPointsPairPositionsAndNormals) {
    Mesh s = fixtures::sphere(0.1, 1);
    OrientedPoints op = make_oriented_points(s);
    EXPECT_EQ(op.size(), Eigen::Index(s.n_vertices()));
    EXPECT_TRUE(op.points.isApprox(mesh_vertices(s)));
}

}  // namespace
}  // namespace artisan
