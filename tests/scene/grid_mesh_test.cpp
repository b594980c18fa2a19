#include "artisan/scene/grid_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "artisan/core/error.h"
#include "scene/scene_fixtures.h"

namespace artisan {
namespace {

using scene_fixtures::cloud_from;
using scene_fixtures::plane_range;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(GridMesh, FullPlaneGivesTwoTrianglesPerQuadFacingTheSensor) {
    const int W = 40, H = 30;
    OrganizedCloud c =
        cloud_from(W, H, 100.0, [](const Eigen::Vector3d& d, int, int) {
            return plane_range(d, {0, 0, 1}, 1.0);
        });
    SceneSurface s = grid_mesh(c);
    EXPECT_EQ(s.vertex_count(), W * H);
    EXPECT_EQ(s.face_count(), 2 * (W - 1) * (H - 1));
    for (Eigen::Index f = 0; f < s.face_count(); ++f) {
        Eigen::Vector3d a = s.points.row(s.faces(f, 0)),
                        b = s.points.row(s.faces(f, 1)),
                        cc = s.points.row(s.faces(f, 2));
        EXPECT_LT((b - a).cross(cc - a).dot(a), 0.0)
            << "face " << f << " faces away";
    }
    EXPECT_EQ(s.pixel[0], 0);
    EXPECT_EQ(s.pixel.back(), W * H - 1);
}

TEST(GridMesh, RegionOfInterestAndSubsampling) {
    const int W = 40, H = 30;
    OrganizedCloud c =
        cloud_from(W, H, 100.0, [](const Eigen::Vector3d& d, int, int) {
            return plane_range(d, {0, 0, 1}, 1.0);
        });
    SceneSurface s = grid_mesh(c, {.roi = {10, 5, 20, 25}});
    EXPECT_EQ(s.vertex_count(), 10 * 20);
    EXPECT_EQ(s.face_count(), 2 * 9 * 19);
    EXPECT_EQ(s.pixel[0], 5 * W + 10);
    SceneSurface k2 = grid_mesh(c, {.roi = {10, 5, 20, 25}, .subsample = 2});
    EXPECT_EQ(k2.vertex_count(),
              5 * 10);  // columns 10,12,..,18 and rows 5,7,..,23
    EXPECT_EQ(k2.pixel[1], 5 * W + 12);
    EXPECT_THROW(grid_mesh(c, {.roi = {10, 5, 10, 25}}), InputError);  // empty
    EXPECT_THROW(grid_mesh(c, {.roi = {0, 0, 41, 30}}), InputError);  // outside
    EXPECT_THROW(grid_mesh(c, {.subsample = 0}), InputError);
}

TEST(GridMesh, NoTriangleAcrossARangeDiscontinuity) {
    // Left half at 1 m, right half at 1.5 m: a step edge.
    const int W = 40, H = 20;
    OrganizedCloud c =
        cloud_from(W, H, 100.0, [](const Eigen::Vector3d& d, int u, int) {
            return plane_range(d, {0, 0, 1}, u < 20 ? 1.0 : 1.5);
        });
    SceneSurface s = grid_mesh(c);
    for (Eigen::Index f = 0; f < s.face_count(); ++f) {
        const double z0 = s.points(s.faces(f, 0), 2),
                     z1 = s.points(s.faces(f, 1), 2),
                     z2 = s.points(s.faces(f, 2), 2);
        EXPECT_NEAR(z0, z1, 1e-9);
        EXPECT_NEAR(z0, z2, 1e-9);
    }
    EXPECT_EQ(s.face_count(), 2 * (19 * 19) * 2);  // each half on its own
}

TEST(GridMesh, InvalidPixelsLeaveHoles) {
    const int W = 10, H = 10;
    OrganizedCloud c =
        cloud_from(W, H, 50.0, [](const Eigen::Vector3d& d, int u, int v) {
            return (u == 5 && v == 5) ? kNaN : plane_range(d, {0, 0, 1}, 1.0);
        });
    SceneSurface s = grid_mesh(c);
    EXPECT_EQ(s.vertex_count(), 99);
    // The 4 quads around the hole lose one triangle each at least; the 81-4
    // others keep two.
    EXPECT_EQ(s.face_count(), 2 * 77 + 4);
}

}  // namespace
}  // namespace artisan
