// The seen run of a pipe: its surface's slices seen over a wide arc, not the
// floor it lies on, with small gaps bridged and large ones not.
#include "artisan/pose/cylinder_extent.h"

#include "artisan/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace artisan;

namespace {

constexpr double kR = 0.05;

/// A pipe of radius kR along x from x0 to x1 (axis at height kR over the
/// floor z = 0), seen from above over 160 degrees, 1 point per 2 mm, noise
/// 0.5 mm; plus, optionally, the floor from x = -1 to 1.5 m, y in +-0.3 m,
/// and gaps (x ranges left out of the pipe).
Points3 scene(double x0, double x1, bool floor,
              const std::vector<std::pair<double, double>>& gaps = {}) {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0, 0.0005);
    std::vector<Eigen::Vector3d> p;
    for (double x = x0; x <= x1; x += 0.002) {
        bool hidden = false;
        for (auto [a, b] : gaps) hidden |= x >= a && x <= b;
        if (hidden) continue;
        for (double a = -80; a <= 80; a += 2.3) {
            const double t = a * M_PI / 180, rr = kR + noise(rng);
            p.emplace_back(x, rr * std::sin(t), kR + rr * std::cos(t));
        }
    }
    if (floor)
        for (double x = -1; x <= 1.5; x += 0.004)
            for (double y = -0.3; y <= 0.3; y += 0.004) p.emplace_back(x, y, noise(rng));
    Points3 P(Eigen::Index(p.size()), 3);
    for (std::size_t i = 0; i < p.size(); ++i) P.row(Eigen::Index(i)) = p[i].transpose();
    return P;
}

/// The fitted cylinder: a 0.4 m model placed at x = 0.2 on the pipe.
Cylinder fitted() { return {{0.2, 0, kR}, {1, 0, 0}, kR, 0.4}; }

}  // namespace

TEST(CylinderExtent, APipeOnTheFloorEndsWhereItEnds) {
    const Points3 P = scene(0.0, 0.8, true);
    const CylinderExtent e = cylinder_extent(P, fitted(), 0.0, 0.0005);
    // From x = 0 to 0.8: axial -0.2 to 0.6, within a slice's points' spacing.
    EXPECT_NEAR(e.from_m, -0.2, 0.005);
    EXPECT_NEAR(e.to_m, 0.6, 0.005);
    EXPECT_EQ(e.covered, e.slices);
}

TEST(CylinderExtent, TheFloorAloneIsNoPipe) {
    // Floor only near the axis line, no pipe: the floor strip spans far less
    // than 60 degrees.
    const Points3 P = scene(0.0, -1.0, true);
    const CylinderExtent e = cylinder_extent(P, fitted(), 0.0, 0.0005);
    EXPECT_EQ(e.slices, 0);
    EXPECT_EQ(e.length_m(), 0.0);
}

TEST(CylinderExtent, SmallGapsAreBridgedLargeOnesEndTheRun) {
    // A 4 cm support hides the pipe (under two slices of 2.5 cm): bridged.
    CylinderExtent e = cylinder_extent(scene(0.0, 1.2, true, {{0.5, 0.54}}), fitted(), 0.0, 0.0005);
    EXPECT_NEAR(e.to_m, 1.0, 0.005);
    EXPECT_LT(e.covered, e.slices);
    // A 20 cm gap: the run seen from the model's place stops before it.
    e = cylinder_extent(scene(0.0, 1.2, true, {{0.5, 0.7}}), fitted(), 0.0, 0.0005);
    EXPECT_NEAR(e.to_m, 0.3, 0.005);
    EXPECT_NEAR(e.from_m, -0.2, 0.005);
}

TEST(CylinderExtent, RefusesBadInput) {
    Cylinder c = fitted();
    c.radius_m = 0;
    EXPECT_THROW(cylinder_extent(Points3(0, 3), c, 0, 0), InputError);
    EXPECT_THROW(cylinder_extent(Points3(0, 3), fitted(), 0, 0, {.min_points = 0}), InputError);
    EXPECT_EQ(cylinder_extent(Points3(0, 3), fitted(), 0, 0).slices, 0);
}
