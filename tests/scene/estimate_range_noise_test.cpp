// Mirrors artisan/scene/estimate_range_noise.h.
#include "artisan/scene/estimate_range_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "artisan/core/error.h"
#include "scene/scene_fixtures.h"

namespace artisan {
namespace {

using scene_fixtures::cloud_from;
using scene_fixtures::plane_range;

/// A 200 x 150 pinhole (f = 500 px: 2 mm spacing at 1 m) looking at a plane
/// 1 m away tilted by `tilt_deg` about the y axis, with Gaussian range noise
/// sigma_m along each ray (fixed seed).
OrganizedCloud noisy_plane(double sigma_m, double tilt_deg, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma_m);
    const double t = tilt_deg * M_PI / 180.0;
    const Eigen::Vector3d n(std::sin(t), 0.0, std::cos(t));
    return cloud_from(200, 150, 500.0, [&](const Eigen::Vector3d& d, int, int) {
        return plane_range(d, n, 1.0) + (sigma_m > 0 ? noise(rng) : 0.0);
    });
}

TEST(EstimateRangeNoise, MeasuresGaussianRangeNoiseInUnitsOfTheSpacing) {
    for (double sigma : {0.0005, 0.002, 0.006}) {
        const RangeNoise r = estimate_range_noise(noisy_plane(sigma, 0.0));
        EXPECT_GT(r.triples, 50000);
        EXPECT_NEAR(r.spacing_m, 0.002, 0.0001) << sigma;
        EXPECT_NEAR(r.sigma_m, sigma, 0.08 * sigma) << sigma;
        EXPECT_NEAR(r.ratio, sigma / 0.002, 0.08 * sigma / 0.002) << sigma;
    }
}

TEST(EstimateRangeNoise, ANoiseFreeTiltedPlaneOrSphereIsQuiet) {
    EXPECT_LT(estimate_range_noise(noisy_plane(0.0, 50.0)).ratio, 0.01);
    // A sphere of radius 0.1 m 1 m away: its curvature over two pixels is
    // under a tenth of a millimetre.
    const OrganizedCloud ball = cloud_from(200, 150, 500.0, [](const Eigen::Vector3d& d, int, int) {
        const Eigen::Vector3d c(0, 0, 1.0);
        const double b = d.dot(c), disc = b * b - (c.squaredNorm() - 0.01);
        return disc > 0 ? b - std::sqrt(disc) : std::numeric_limits<double>::quiet_NaN();
    });
    const RangeNoise r = estimate_range_noise(ball);
    EXPECT_GT(r.triples, 10000);
    EXPECT_LT(r.ratio, 0.05);
}

TEST(EstimateRangeNoise, DepthEdgesAndTheRegionDoNotChangeTheMeasure) {
    // Left half at 1 m, right half at 1.5 m, both with 2 mm noise: the step
    // is a minority of the triples, and its triples fail the edge test.
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.002);
    const OrganizedCloud step = cloud_from(200, 150, 500.0, [&](const Eigen::Vector3d& d, int u, int) {
        return plane_range(d, {0, 0, 1}, u < 100 ? 1.0 : 1.5) + noise(rng);
    });
    const RangeNoise left = estimate_range_noise(step, {.roi = {0, 0, 100, 0}});
    EXPECT_NEAR(left.ratio, 1.0, 0.08);
    const RangeNoise all = estimate_range_noise(step);
    // On the right, the same noise is 2/3 of a 3 mm spacing.
    EXPECT_GT(all.ratio, 0.6);
    EXPECT_LT(all.ratio, 1.05);
    EXPECT_THROW(estimate_range_noise(step, {.roi = {0, 0, 201, 0}}), InputError);
    EXPECT_THROW(estimate_range_noise(step, {.max_edge_ratio = 0}), InputError);
}

TEST(EstimateRangeNoise, ACloudWithoutNeighbouringReturnsMeasuresNothing) {
    OrganizedCloud c = noisy_plane(0.001, 0.0);
    for (Eigen::Index i = 0; i < c.points.rows(); ++i)
        if ((i % c.width + i / c.width) % 2) c.points.row(i).setConstant(std::nan(""));
    const RangeNoise r = estimate_range_noise(c);
    EXPECT_EQ(r.triples, 0);
    EXPECT_EQ(r.ratio, 0.0);
}

}  // namespace
}  // namespace artisan
