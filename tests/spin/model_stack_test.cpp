// Mirrors artisan/spin/model_stack.h (and sample_oriented_surface() of
// artisan/mesh/sample_surface.h, which it fills the images from).
#include "artisan/spin/model_stack.h"

#include <gtest/gtest.h>

#include <cmath>

#include "artisan/core/error.h"
#include "artisan/match/spin_similarity.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/edge_length_stats.h"
#include "artisan/mesh/sample_surface.h"
#include "artisan/spin/compute_spin_images.h"
#include "fixtures/shapes.h"

namespace artisan {
namespace {

TEST(SampleOrientedSurface, SamplesLieOnTheSurfaceWithItsNormals) {
    const Mesh m = fixtures::sphere(0.1, 3);
    const OrientedPoints v = make_oriented_points(m);
    const Faces3 f = mesh_faces(m);
    const OrientedPoints s = sample_oriented_surface(v, f, 0.004, 5);
    // About area / spacing^2 points (4 pi r^2 / 16e-6 = 7854; the
    // icosphere's flat faces have a little less area than the sphere).
    EXPECT_GT(s.size(), 7000);
    EXPECT_LT(s.size(), 8200);
    // The same points as sample_surface() for the same seed.
    const Points3 p = sample_surface(v.points, f, 0.004, 5);
    ASSERT_EQ(p.rows(), s.size());
    EXPECT_LT((p - s.points).cwiseAbs().maxCoeff(), 1e-12);
    for (Eigen::Index i = 0; i < s.size(); ++i) {
        const Eigen::Vector3d x = s.points.row(i).transpose(), n = s.normals.row(i).transpose();
        ASSERT_NEAR(n.norm(), 1.0, 1e-9);
        // Within the chordal sag of a 642-vertex icosphere, facing outwards.
        ASSERT_NEAR(x.norm(), 0.1, 0.002);
        ASSERT_GT(n.dot(x.normalized()), std::cos(3.0 * M_PI / 180.0));
    }
    OrientedPoints bad = v;
    bad.normals.conservativeResize(3, 3);
    EXPECT_THROW(sample_oriented_surface(bad, f, 0.004), InputError);
    EXPECT_THROW(sample_oriented_surface(v, f, 0.0), InputError);
}

/// Mean correlation, row by row, of two stacks of the same points.
double mean_correlation(const SpinStack& a, const SpinStack& b) {
    double sum = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i)
        sum += spin_similarity(a.row(i).data(), b.row(i).data(), int(a.cols()), {}).correlation;
    return sum / double(a.rows());
}

TEST(ModelStack, ADenseSampleGivesImagesCloserToTheSurfacesAreaDensity) {
    // A torus's images differ from point to point, so the comparison is
    // not that of one repeated image.
    const Mesh m = fixtures::torus(0.2, 0.06, 96, 32);
    const OrientedPoints v = make_oriented_points(m);
    const Faces3 f = mesh_faces(m);
    SpinImageParams sp;
    sp.bin_size_m = edge_length_stats(m).median_m;
    // The reference: the area density from a very fine sample.
    const SpinStack fine = compute_model_stack(v, f, sp, {.surface_density = 8.0});
    const SpinStack vertices = compute_model_stack(v, f, sp, {.surface_density = 0.0});
    const SpinStack dense = compute_model_stack(v, f, sp);  // density 3
    ASSERT_EQ(dense.rows(), v.size());
    // Density 0 is exactly the images from the vertices.
    EXPECT_EQ((vertices - compute_spin_images(v, v, sp)).cwiseAbs().maxCoeff(), 0.0f);
    const double r_vertices = mean_correlation(vertices, fine),
                 r_dense = mean_correlation(dense, fine);
    // On this regular grid the vertices' images already correlate at about
    // 0.993 with the area density; the dense sample's miss it by at most
    // half as much.
    EXPECT_LT(1.0 - r_dense, 0.5 * (1.0 - r_vertices)) << r_vertices << " " << r_dense;
    EXPECT_THROW(compute_model_stack(v, f, sp, {.surface_density = -1.0}), InputError);
}

}  // namespace
}  // namespace artisan
