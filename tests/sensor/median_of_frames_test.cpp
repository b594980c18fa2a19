#include "artisan/sensor/median_of_frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "artisan/core/error.h"

namespace artisan {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// A 3x1 laser image with the given ranges.
RangeImage frame(float a, float b, float c) {
    RangeImage im = RangeImage::empty(
        SensorModel::laser_scanner({.width_px = 3, .height_px = 1}));
    im.range_m = {a, b, c};
    return im;
}

TEST(MedianOfFrames, OddCount) {
    const auto m =
        median_of_frames({frame(1, 5, 2), frame(3, 4, 2), frame(2, 6, 9)});
    EXPECT_EQ(m.range_m[0], 2.0f);
    EXPECT_EQ(m.range_m[1], 5.0f);
    EXPECT_EQ(m.range_m[2], 2.0f);
    EXPECT_TRUE(m.intensity.empty());
}

TEST(MedianOfFrames, EvenCountIsMeanOfMiddleTwo) {
    const auto m = median_of_frames(
        {frame(1, 4, 1), frame(2, 3, 1), frame(10, 2, 1), frame(3, 1, 7)});
    EXPECT_EQ(m.range_m[0], 2.5f);
    EXPECT_EQ(m.range_m[1], 2.5f);
    EXPECT_EQ(m.range_m[2], 1.0f);
}

TEST(MedianOfFrames, InvalidPixelsAndDefaultMinValid) {
    // 4 frames: the default needs more than half, i.e. 3 returns.
    const auto m = median_of_frames({frame(1, kNaN, kNaN), frame(2, 7, kNaN),
                                     frame(kNaN, 8, kNaN), frame(4, kNaN, 5)});
    EXPECT_EQ(m.range_m[0], 2.0f);          // 3 returns: median of 1 2 4
    EXPECT_TRUE(std::isnan(m.range_m[1]));  // 2 returns only
    EXPECT_TRUE(std::isnan(m.range_m[2]));
    EXPECT_FALSE(m.valid(1, 0));
}

TEST(MedianOfFrames, ExplicitMinValid) {
    const std::vector<RangeImage> f = {frame(1, kNaN, kNaN), frame(2, 7, kNaN),
                                       frame(kNaN, 8, kNaN), frame(4, kNaN, 5)};
    const auto m1 = median_of_frames(f, 1);
    EXPECT_EQ(m1.range_m[0], 2.0f);
    EXPECT_EQ(m1.range_m[1], 7.5f);
    EXPECT_EQ(m1.range_m[2], 5.0f);
    const auto m4 = median_of_frames(f, 4);
    EXPECT_TRUE(std::isnan(m4.range_m[0]));
}

TEST(MedianOfFrames, IntensityWhenAllFramesHaveIt) {
    auto a = frame(1, 2, 3), b = frame(2, 2, kNaN), c = frame(3, 2, 3);
    a.intensity = {10, 20, 30};
    b.intensity = {30, 40, 99};
    c.intensity = {20, 60, 50};
    const auto m = median_of_frames({a, b, c}, 1);
    ASSERT_EQ(m.intensity.size(), 3u);
    EXPECT_EQ(m.intensity[0], 20.0f);
    EXPECT_EQ(m.intensity[1], 40.0f);
    EXPECT_EQ(m.intensity[2], 40.0f);  // frames with a return: 30 and 50
    c.intensity.clear();
    EXPECT_TRUE(median_of_frames({a, b, c}).intensity.empty());
}

TEST(MedianOfFrames, KeepsSensorAndPose) {
    auto a = frame(1, 2, 3);
    a.sensor_to_world.translation() = Eigen::Vector3d(1, 2, 3);
    const auto m = median_of_frames({a});
    EXPECT_EQ(m.width(), 3);
    EXPECT_EQ(m.sensor_to_world.translation(), Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(m.range_m, a.range_m);
}

TEST(MedianOfFrames, RejectsBadInput) {
    EXPECT_THROW(median_of_frames({}), InputError);
    RangeImage other = RangeImage::empty(
        SensorModel::laser_scanner({.width_px = 2, .height_px = 1}));
    EXPECT_THROW(median_of_frames({frame(1, 2, 3), other}), InputError);
    EXPECT_THROW(median_of_frames({frame(1, 2, 3)}, -1), InputError);
}

}  // namespace
}  // namespace artisan
