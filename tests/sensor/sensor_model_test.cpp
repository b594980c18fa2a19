#include "artisan/sensor/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "artisan/core/error.h"

namespace artisan {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// Many random pixels (inside the image and a margin around it) go to a ray
/// and back to the same pixel.
void expect_round_trip(const SensorModel& s) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> ud(-10, s.width() + 10),
        vd(-10, s.height() + 10);
    double worst = 0;
    for (int i = 0; i < 10000; ++i) {
        const double u = ud(rng), v = vd(rng);
        const Eigen::Vector3d r = s.ray(u, v);
        ASSERT_NEAR(r.norm(), 1.0, 1e-12);
        const auto px = s.project(2.5 * r);  // any positive range
        ASSERT_TRUE(px.has_value());
        worst = std::max(worst, (*px - Eigen::Vector2d(u, v)).norm());
    }
    EXPECT_LT(worst, 1e-9);
}

TEST(SensorModel, LaserDefaultsArePerceptron5000) {
    const SensorModel s = SensorModel::laser_scanner();
    EXPECT_EQ(s.kind(), SensorModel::Kind::laser_scanner);
    EXPECT_EQ(s.kind_name(), "laser_scanner");
    EXPECT_EQ(s.width(), 256);
    EXPECT_EQ(s.height(), 256);
    EXPECT_DOUBLE_EQ(s.max_range_m(), 10.0);
    EXPECT_DOUBLE_EQ(s.min_range_m(), 0.0);
    EXPECT_DOUBLE_EQ(s.range_step_m(), 10.0 / 4096);
    EXPECT_DOUBLE_EQ(s.laser_params().standoff_m, 1.5);
}

TEST(SensorModel, LaserRoundTrip) {
    expect_round_trip(SensorModel::laser_scanner());
    expect_round_trip(SensorModel::laser_scanner(
        {.width_px = 100, .height_px = 40, .fov_h_deg = 120, .fov_v_deg = 50}));
}

TEST(SensorModel, LaserCentreAndCorners) {
    const SensorModel s = SensorModel::laser_scanner();
    const Eigen::Vector3d c = s.ray(127.5, 127.5);
    EXPECT_NEAR((c - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
    // Pixel centres of the corner pixels lie half a pixel step inside the
    // +-15 degree edges.
    const double step_rad = 30.0 * kDeg / 256;
    for (int u : {0, 255})
        for (int v : {0, 255}) {
            const Eigen::Vector3d r = s.ray(u, v);
            const double theta = std::atan2(r.x(), r.z());
            const double phi = std::asin(r.y());
            const double su = u == 0 ? -1 : 1, sv = v == 0 ? -1 : 1;
            EXPECT_NEAR(theta, su * (15 * kDeg - step_rad / 2), 1e-12);
            EXPECT_NEAR(phi, sv * (15 * kDeg - step_rad / 2), 1e-12);
            // Image x grows with u, y with v.
            EXPECT_EQ(r.x() > 0, u > 0);
            EXPECT_EQ(r.y() > 0, v > 0);
        }
    // Pixel edges at -0.5 and W - 0.5 are exactly +-fov/2.
    EXPECT_NEAR(std::atan2(s.ray(-0.5, 127.5).x(), s.ray(-0.5, 127.5).z()),
                -15 * kDeg, 1e-12);
    EXPECT_NEAR(std::asin(s.ray(127.5, 255.5).y()), 15 * kDeg, 1e-12);
}

TEST(SensorModel, LaserBehindIsNullopt) {
    const SensorModel s = SensorModel::laser_scanner();
    EXPECT_FALSE(s.project({0, 0, -1}).has_value());
    EXPECT_FALSE(s.project({0.5, 0, -0.01}).has_value());
    EXPECT_FALSE(s.project({0, 0, 0}).has_value());
    EXPECT_TRUE(s.project({1, 0, 0.01}).has_value());
}

TEST(SensorModel, PinholeRayFormula) {
    const SensorModel s = SensorModel::pinhole(
        {.fx_px = 500, .fy_px = 520, .cx_px = 320, .cy_px = 240});
    const Eigen::Vector3d r = s.ray(420, 188);
    const Eigen::Vector3d expected =
        Eigen::Vector3d(100.0 / 500, -52.0 / 520, 1).normalized();
    EXPECT_NEAR((r - expected).norm(), 0, 1e-16);
    EXPECT_EQ(s.ray(320, 240), Eigen::Vector3d::UnitZ());
    EXPECT_DOUBLE_EQ(s.range_step_m(), 0);
    EXPECT_DOUBLE_EQ(s.min_range_m(), 0.4);
    EXPECT_DOUBLE_EQ(s.max_range_m(), 8.0);
    EXPECT_FALSE(s.project({1, 1, 0}).has_value());
    EXPECT_FALSE(s.project({1, 1, -2}).has_value());
    const auto px = s.project({0.2, 0.1, 2});
    ASSERT_TRUE(px.has_value());
    EXPECT_DOUBLE_EQ(px->x(), 500 * 0.1 + 320);
    EXPECT_DOUBLE_EQ(px->y(), 520 * 0.05 + 240);
}

TEST(SensorModel, PinholeRoundTrip) {
    expect_round_trip(SensorModel::pinhole(PinholeParams{}));
    expect_round_trip(SensorModel::pinhole({.width_px = 64,
                                            .height_px = 48,
                                            .fx_px = 40,
                                            .fy_px = 45,
                                            .cx_px = 30.2,
                                            .cy_px = 25.7}));
}

void expect_input_error(auto make, const std::string& field) {
    try {
        make();
        ADD_FAILURE() << "no InputError for " << field;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
            << e.what();
    }
}

TEST(SensorModel, ValidatesLaserParams) {
    using P = LaserScannerParams;
    auto make = [](P p) { return [p] { SensorModel::laser_scanner(p); }; };
    expect_input_error(make({.width_px = 0}), "LaserScannerParams.width_px");
    expect_input_error(make({.height_px = -3}), "LaserScannerParams.height_px");
    expect_input_error(make({.fov_h_deg = 0}), "LaserScannerParams.fov_h_deg");
    expect_input_error(make({.fov_v_deg = 190}),
                       "LaserScannerParams.fov_v_deg");
    expect_input_error(make({.range_bits = 0}),
                       "LaserScannerParams.range_bits");
    expect_input_error(make({.ambiguity_m = -1}),
                       "LaserScannerParams.ambiguity_m");
    expect_input_error(make({.standoff_m = -0.1}),
                       "LaserScannerParams.standoff_m");
}

TEST(SensorModel, ValidatesPinholeParams) {
    using P = PinholeParams;
    auto make = [](P p) { return [p] { SensorModel::pinhole(p); }; };
    expect_input_error(make({.width_px = 0}), "PinholeParams.width_px");
    expect_input_error(make({.height_px = 0}), "PinholeParams.height_px");
    expect_input_error(make({.fx_px = 0}), "PinholeParams.fx_px");
    expect_input_error(make({.fy_px = -5}), "PinholeParams.fy_px");
    expect_input_error(make({.cx_px = NAN}), "PinholeParams.cx_px");
    expect_input_error(make({.min_range_m = -1}), "PinholeParams.min_range_m");
    expect_input_error(make({.min_range_m = 3, .max_range_m = 3}),
                       "PinholeParams.max_range_m");
}

}  // namespace
}  // namespace artisan
