#include "artisan/sensor/range_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "artisan/core/error.h"

namespace artisan {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

RangeImage random_image(const SensorModel& s, bool with_intensity) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<float> r(1.0f, 3.0f);
    RangeImage im = RangeImage::empty(s);
    for (std::size_t i = 0; i < im.range_m.size(); ++i)
        im.range_m[i] = i % 7 == 3 ? kNaN : r(rng);
    if (with_intensity)
        for (std::size_t i = 0; i < im.range_m.size(); ++i)
            im.intensity.push_back(float(i));
    im.sensor_to_world.translate(Eigen::Vector3d(0.5, -1, 2));
    return im;
}

TEST(RangeImage, EmptyHasNoReturns) {
    const auto im = RangeImage::empty(
        SensorModel::pinhole({.width_px = 4, .height_px = 3}));
    EXPECT_EQ(im.range_m.size(), 12u);
    for (int v = 0; v < 3; ++v)
        for (int u = 0; u < 4; ++u) EXPECT_FALSE(im.valid(u, v));
    EXPECT_TRUE(im.intensity.empty());
}

TEST(RangeImage, RowMajorIndexingAndBounds) {
    auto im = RangeImage::empty(
        SensorModel::laser_scanner({.width_px = 4, .height_px = 3}));
    im.range_m[2 * 4 + 1] = 2.5f;
    EXPECT_TRUE(im.valid(1, 2));
    EXPECT_EQ(im.range(1, 2), 2.5f);
    EXPECT_FALSE(im.valid(2, 1));
    EXPECT_FALSE(im.valid(-1, 0));
    EXPECT_FALSE(im.valid(4, 0));
    EXPECT_FALSE(im.valid(0, 3));
}

TEST(RangeImage, OrganizedCloudPointsLieOnRays) {
    for (const SensorModel& s :
         {SensorModel::laser_scanner({.width_px = 20, .height_px = 10}),
          SensorModel::pinhole({.width_px = 16,
          .height_px = 12,
          .fx_px = 20,
          .fy_px = 20,
          .cx_px = 7.5,
          .cy_px = 5.5})}) {
        const RangeImage im = random_image(s, true);
        const OrganizedCloud c = to_organized_cloud(im);
        EXPECT_EQ(c.width, s.width());
        EXPECT_EQ(c.height, s.height());
        EXPECT_EQ(c.intensity, im.intensity);
        EXPECT_TRUE(c.sensor_to_world.isApprox(im.sensor_to_world));
        Eigen::Index valid = 0;
        for (int v = 0; v < s.height(); ++v)
            for (int u = 0; u < s.width(); ++u) {
                const Eigen::Index i = Eigen::Index(v) * s.width() + u;
                ASSERT_EQ(c.valid(u, v), im.valid(u, v));
                if (!im.valid(u, v)) {
                    EXPECT_TRUE(c.points.row(i).array().isNaN().all());
                    continue;
                }
                ++valid;
                const Eigen::Vector3d p = c.points.row(i).transpose();
                EXPECT_NEAR(p.norm(), im.range(u, v), 1e-6);
                const auto px = s.project(p);
                ASSERT_TRUE(px.has_value());
                EXPECT_NEAR(px->x(), u, 1e-9);
                EXPECT_NEAR(px->y(), v, 1e-9);
            }
        EXPECT_EQ(c.valid_count(), valid);
        EXPECT_LT(valid, Eigen::Index(s.width()) * s.height());

        // And back: the same ranges (float) and NaNs.
        const RangeImage back = to_range_image(c, s);
        ASSERT_EQ(back.range_m.size(), im.range_m.size());
        for (std::size_t i = 0; i < im.range_m.size(); ++i) {
            if (std::isnan(im.range_m[i]))
                EXPECT_TRUE(std::isnan(back.range_m[i]));
            else
                EXPECT_NEAR(back.range_m[i], im.range_m[i], 1e-6);
        }
        EXPECT_EQ(back.intensity, im.intensity);
        EXPECT_TRUE(back.sensor_to_world.isApprox(im.sensor_to_world));
    }
}

TEST(RangeImage, ToRangeImageChecksSize) {
    const auto s = SensorModel::laser_scanner({.width_px = 4, .height_px = 3});
    OrganizedCloud c = to_organized_cloud(random_image(s, false));
    EXPECT_THROW(to_range_image(c, SensorModel::laser_scanner(
                                       {.width_px = 3, .height_px = 4})),
                 InputError);
    c.points.conservativeResize(5, 3);
    EXPECT_THROW(to_range_image(c, s), InputError);
}

}  // namespace
}  // namespace artisan
