// Mirrors artisan/pose/fit_cylinder.h.
#include "artisan/pose/fit_cylinder.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Unit vectors u, v with (u, v, axis) right-handed and orthonormal.
void perpendiculars(const Eigen::Vector3d& axis, Eigen::Vector3d& u,
                    Eigen::Vector3d& v) {
    u = axis.unitOrthogonal();
    v = axis.cross(u);
}

/// Angle between two axes, ignoring their sign, degrees.
double axis_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d an = a.normalized(), bn = b.normalized();
    return std::atan2(an.cross(bn).norm(), std::abs(an.dot(bn))) * 180.0 / kPi;
}

/// A point of `c` at axial offset t (m, from the centre), angle phi (rad,
/// from u about the axis) and distance rho (m) from the axis.
Eigen::RowVector3d on_cylinder(const Cylinder& c, const Eigen::Vector3d& u,
                               const Eigen::Vector3d& v, double t, double phi,
                               double rho) {
    return (c.centre + t * c.axis +
            rho * (std::cos(phi) * u + std::sin(phi) * v))
        .transpose();
}

/// `truth` moved the way a recognized pose of a nominal pipe model is off:
/// radius times radius_factor, axis turned by tilt_deg (about a fixed
/// perpendicular), centre moved by offset_m (fixed direction), length times
/// length_factor.
Cylinder perturbed(const Cylinder& truth, double radius_factor, double tilt_deg,
                   double offset_m, double length_factor) {
    Eigen::Vector3d u, v;
    perpendiculars(truth.axis, u, v);
    const Eigen::Vector3d turn_about = (u + 0.7 * v).normalized();
    Cylinder c;
    c.axis = Eigen::AngleAxisd(tilt_deg * kPi / 180.0, turn_about) * truth.axis;
    c.centre = truth.centre + offset_m * Eigen::Vector3d(1, 2, -1).normalized();
    c.radius_m = truth.radius_m * radius_factor;
    c.length_m = truth.length_m * length_factor;
    return c;
}

struct PartialScene {
    Cylinder truth;
    Points3 points;  ///< 4500 on the arc, 250 of a wall, 250 clutter
};

/// A scanner's view of a pipe r = 0.05 m, 0.6 m long, from the +u side: a
/// 150-degree arc with Gaussian radial noise of 0.5 mm, plus 10 % outliers:
/// the visible strips of a wall 1 cm behind the pipe, and clutter spread
/// uniformly through the band 0.5 r around the surface.
PartialScene partial_scene(unsigned seed) {
    PartialScene s;
    s.truth.axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    s.truth.centre = Eigen::Vector3d(0.4, -0.2, 1.5);
    s.truth.radius_m = 0.05;
    s.truth.length_m = 0.6;
    Eigen::Vector3d u, v;
    perpendiculars(s.truth.axis, u, v);

    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> along(-0.3, 0.3);
    std::uniform_real_distribution<double> arc(-75.0 * kPi / 180.0,
                                               75.0 * kPi / 180.0);
    std::normal_distribution<double> noise(0.0, 0.0005);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int n_surface = 4500, n_wall = 250, n_clutter = 250;
    s.points.resize(n_surface + n_wall + n_clutter, 3);
    int k = 0;
    for (int i = 0; i < n_surface; ++i)
        s.points.row(k++) =
            on_cylinder(s.truth, u, v, along(rng), arc(rng), 0.05 + noise(rng));
    for (int i = 0; i < n_wall; ++i) {  // beside the pipe's silhouette
        const double side = unit(rng) < 0.5 ? -1.0 : 1.0;
        const double lateral = side * (0.05 + 0.1 * unit(rng));
        const double t = -0.35 + 0.7 * unit(rng);
        s.points.row(k++) =
            (s.truth.centre + t * s.truth.axis - 0.06 * u + lateral * v)
                .transpose();
    }
    for (int i = 0; i < n_clutter; ++i) {  // uniform in the annulus' volume
        const double r_in = 0.025, r_out = 0.075;
        const double rho =
            std::sqrt(r_in * r_in + unit(rng) * (r_out * r_out - r_in * r_in));
        s.points.row(k++) = on_cylinder(s.truth, u, v, -0.33 + 0.66 * unit(rng),
                                        2 * kPi * unit(rng), rho);
    }
    return s;
}

void expect_partial_view_fit(const PartialScene& s, const Cylinder& initial) {
    const CylinderFit fit = fit_cylinder(s.points, initial);
    ASSERT_EQ(fit.status, CylinderFitStatus::converged);
    const double radius_err_m = std::abs(fit.cylinder.radius_m - 0.05);
    const double axis_err_deg = axis_angle_deg(fit.cylinder.axis, s.truth.axis);
    const double length_err = std::abs(fit.cylinder.length_m - 0.6) / 0.6;
    const double centre_err_m = (fit.cylinder.centre - s.truth.centre).norm();
    EXPECT_LT(radius_err_m, 0.0005);  // 1 %
    EXPECT_LT(axis_err_deg, 0.5);
    EXPECT_LT(length_err, 0.02);
    // Along the axis the centre follows the ends of the arc (2 % of length).
    EXPECT_LT(centre_err_m, 0.005);
    EXPECT_LT(fit.rms_m, 0.001);
    EXPECT_NEAR(fit.cylinder.axis.norm(), 1.0, 1e-12);
    // Most of the 4500 arc points, little of the clutter, survive.
    EXPECT_GT(fit.inliers, 4000);
    EXPECT_LT(fit.inliers, fit.considered);
}

TEST(FitCylinder, PartialViewWithOutliersFromALargeGuess) {
    const PartialScene s = partial_scene(1);
    expect_partial_view_fit(s, perturbed(s.truth, 1.15, 5.0, 0.01, 1.2));
}

TEST(FitCylinder, PartialViewWithOutliersFromASmallGuess) {
    const PartialScene s = partial_scene(2);
    expect_partial_view_fit(s, perturbed(s.truth, 0.85, -5.0, 0.01, 1.2));
}

TEST(FitCylinder, NoiseFreeFullCylinderIsExact) {
    Cylinder truth;
    truth.axis = Eigen::Vector3d(-0.6, 0.2, 0.4).normalized();
    truth.centre = Eigen::Vector3d(-0.1, 0.3, 0.9);
    truth.radius_m = 0.08;
    truth.length_m = 0.5;
    Eigen::Vector3d u, v;
    perpendiculars(truth.axis, u, v);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> along(-0.25, 0.25);
    std::uniform_real_distribution<double> angle(0.0, 2 * kPi);
    Points3 points(3000, 3);
    for (Eigen::Index i = 0; i < points.rows(); ++i)
        points.row(i) =
            on_cylinder(truth, u, v, along(rng), angle(rng), truth.radius_m);

    Cylinder initial = perturbed(truth, 1.15, 5.0, 0.01, 1.2);
    initial.axis *= 2.5;  // normalized by the fit
    const CylinderFit fit = fit_cylinder(points, initial);
    EXPECT_EQ(fit.status, CylinderFitStatus::converged);
    EXPECT_LT(std::abs(fit.cylinder.radius_m - truth.radius_m) / truth.radius_m,
              1e-6);
    EXPECT_LT(axis_angle_deg(fit.cylinder.axis, truth.axis), 1e-4);
    EXPECT_NEAR(fit.cylinder.axis.norm(), 1.0, 1e-12);
    EXPECT_GT(fit.cylinder.axis.dot(truth.axis), 0);  // the initial's sign
    EXPECT_LT(fit.rms_m, 1e-9);
    EXPECT_EQ(fit.considered, 3000);
    EXPECT_EQ(fit.inliers, 3000);
    // Length from the sampled extent: within the spacing of 3000 points.
    EXPECT_NEAR(fit.cylinder.length_m, truth.length_m, 0.005);
    EXPECT_LT((fit.cylinder.centre - truth.centre).norm(), 0.003);
}

TEST(FitCylinder, TooFewPointsInTheBandReturnsTheInitialCylinder) {
    Cylinder initial;
    initial.axis = Eigen::Vector3d::UnitY();
    initial.centre = Eigen::Vector3d(1, 2, 3);
    initial.radius_m = 0.1;
    initial.length_m = 1.0;
    Points3 points(105, 3);
    for (int i = 0; i < 5; ++i)  // on the surface
        points.row(i) =
            (initial.centre + Eigen::Vector3d(0.1 * std::cos(i), 0.1 * i - 0.2,
                                              0.1 * std::sin(i)))
                .transpose();
    for (int i = 5; i < 105; ++i)  // 1 m away
        points.row(i) =
            (initial.centre + Eigen::Vector3d(1.0, 0.005 * i - 0.25, 0.0))
                .transpose();
    const CylinderFit fit = fit_cylinder(points, initial);
    EXPECT_EQ(fit.status, CylinderFitStatus::insufficient_points);
    EXPECT_EQ(fit.considered, 5);
    EXPECT_EQ(fit.inliers, 0);
    EXPECT_EQ(fit.iterations, 0);
    EXPECT_EQ(fit.cylinder.centre, initial.centre);
    EXPECT_EQ(fit.cylinder.axis, initial.axis);
    EXPECT_EQ(fit.cylinder.radius_m, initial.radius_m);
    EXPECT_EQ(fit.cylinder.length_m, initial.length_m);
}

TEST(FitCylinder, InvalidInitialCylinderOrParamsThrow) {
    const PartialScene s = partial_scene(4);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Cylinder c = s.truth;
    c.radius_m = 0;
    EXPECT_THROW(fit_cylinder(s.points, c), InputError);
    c = s.truth;
    c.radius_m = -0.05;
    EXPECT_THROW(fit_cylinder(s.points, c), InputError);
    c = s.truth;
    c.centre.y() = nan;
    EXPECT_THROW(fit_cylinder(s.points, c), InputError);
    c = s.truth;
    c.axis.setZero();
    EXPECT_THROW(fit_cylinder(s.points, c), InputError);
    c = s.truth;
    c.axis.x() = std::numeric_limits<double>::infinity();
    EXPECT_THROW(fit_cylinder(s.points, c), InputError);
    c = s.truth;
    c.length_m = 0;
    EXPECT_THROW(fit_cylinder(s.points, c), InputError);
    c = s.truth;
    c.length_m = nan;
    EXPECT_THROW(fit_cylinder(s.points, c), InputError);
    EXPECT_THROW(fit_cylinder(s.points, s.truth, {.min_points = 4}),
                 InputError);
    EXPECT_THROW(fit_cylinder(s.points, s.truth, {.length_quantile = 0.5}),
                 InputError);
    EXPECT_THROW(fit_cylinder(s.points, s.truth, {.band_fraction = 0}),
                 InputError);
    EXPECT_NO_THROW(fit_cylinder(s.points, s.truth));
}

TEST(FitCylinder, SameInputGivesBitIdenticalOutput) {
    const PartialScene s = partial_scene(5);
    const Cylinder initial = perturbed(s.truth, 1.15, 5.0, 0.01, 1.2);
    const CylinderFit a = fit_cylinder(s.points, initial);
    const CylinderFit b = fit_cylinder(s.points, initial);
    EXPECT_EQ(a.status, b.status);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(a.cylinder.centre[i], b.cylinder.centre[i]);
        EXPECT_EQ(a.cylinder.axis[i], b.cylinder.axis[i]);
    }
    EXPECT_EQ(a.cylinder.radius_m, b.cylinder.radius_m);
    EXPECT_EQ(a.cylinder.length_m, b.cylinder.length_m);
    EXPECT_EQ(a.rms_m, b.rms_m);
    EXPECT_EQ(a.inliers, b.inliers);
    EXPECT_EQ(a.considered, b.considered);
    EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace artisan
