// refit_normals(): normals refitted at a coarser scale.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "artisan/core/error.h"
#include "artisan/spin/refit_normals.h"

namespace artisan {
namespace {

/// A 2 mm grid over 20 cm of the plane z = 0 with range noise along z
/// (sigma 1 mm) and normals off +z by up to 40 degrees, as a noisy scan's
/// one-ring gives them; an isolated point 1 m away.
OrientedPoints noisy_plane(double sign = 1.0) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 0.001);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int n = 100;
    OrientedPoints p;
    p.points.resize(n * n + 1, 3);
    p.normals.resize(n * n + 1, 3);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const int r = i * n + j;
            p.points.row(r) << 0.002 * i, 0.002 * j, noise(rng);
            const Eigen::Vector3d m =
                Eigen::Vector3d(0.6 * u(rng), 0.6 * u(rng), 1.0).normalized() * sign;
            p.normals.row(r) = m.transpose();
        }
    p.points.row(n * n) << 1.0, 1.0, 1.0;
    p.normals.row(n * n) << 0.0, 1.0, 0.0;
    return p;
}

double mean_angle_deg(const OrientedPoints& p, const Eigen::Vector3d& truth, int count) {
    double sum = 0;
    for (int v = 0; v < count; ++v)
        sum += std::acos(std::clamp(p.normals.row(v).dot(truth.transpose()), -1.0, 1.0));
    return sum / count * 180.0 / M_PI;
}

TEST(RefitNormals, NormalsAtTheCoarserScaleFollowThePlaneNotTheNoise) {
    const OrientedPoints given = noisy_plane();
    const int grid = int(given.size()) - 1;
    EXPECT_GT(mean_angle_deg(given, Eigen::Vector3d::UnitZ(), grid), 15.0);
    const OrientedPoints out = refit_normals(given, {.radius_m = 0.012});
    // About 110 points within 12 mm: the fitted plane's tilt is about
    // atan(1 mm / 12 mm) / sqrt(110), under a degree, at the edges a few.
    EXPECT_LT(mean_angle_deg(out, Eigen::Vector3d::UnitZ(), grid), 2.0);
    for (int v = 0; v < grid; ++v) ASSERT_GT(out.normals(v, 2), 0.0) << v;
    // Points stay where they were; the isolated point keeps its normal.
    EXPECT_EQ(out.points, given.points);
    EXPECT_EQ(out.normals.row(grid), given.normals.row(grid));
}

TEST(RefitNormals, KeepsTheSideOfTheGivenNormals) {
    const OrientedPoints given = noisy_plane(-1.0);
    const OrientedPoints out = refit_normals(given, {.radius_m = 0.012});
    for (int v = 0; v + 1 < int(given.size()); ++v) ASSERT_LT(out.normals(v, 2), 0.0) << v;
}

TEST(RefitNormals, SameOnAnyThreadCountAndClearErrors) {
    const OrientedPoints given = noisy_plane();
    const OrientedPoints a = refit_normals(given, {.radius_m = 0.008, .threads = 1});
    const OrientedPoints b = refit_normals(given, {.radius_m = 0.008, .threads = 2});
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_THROW(refit_normals(given, {.radius_m = 0.0}), InputError);
    OrientedPoints bad = given;
    bad.normals.conservativeResize(3, 3);
    EXPECT_THROW(refit_normals(bad, {.radius_m = 0.01}), InputError);
}

}  // namespace
}  // namespace artisan
