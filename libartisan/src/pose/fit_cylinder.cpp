#include "artisan/pose/fit_cylinder.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/core/median.h"

namespace artisan {
namespace {

using Vector5d = Eigen::Matrix<double, 5, 1>;
using Matrix5d = Eigen::Matrix<double, 5, 5>;

/// MAD of normally distributed values times this is their standard deviation.
constexpr double kMadToSigma = 1.4826;
/// Levenberg-Marquardt damping: start, bounds and factor per try.
constexpr double kLambdaStart = 1e-3;
constexpr double kLambdaMin = 1e-12;
constexpr double kLambdaMax = 1e12;
constexpr double kLambdaFactor = 10.0;

std::string str(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

std::string str(const Eigen::Vector3d& x) {
    std::ostringstream s;
    s << "(" << x.x() << ", " << x.y() << ", " << x.z() << ")";
    return s.str();
}

void check_initial(const Cylinder& c) {
    if (!c.centre.allFinite())
        throw InputError("fit_cylinder: initial.centre must be finite, got " +
                         str(c.centre));
    if (!c.axis.allFinite())
        throw InputError("fit_cylinder: initial.axis must be finite, got " +
                         str(c.axis));
    if (!(c.axis.norm() > 0))
        throw InputError("fit_cylinder: initial.axis must not be zero");
    if (!std::isfinite(c.radius_m) || !(c.radius_m > 0))
        throw InputError(
            "fit_cylinder: initial.radius_m must be finite and > 0, got " +
            str(c.radius_m));
    if (!std::isfinite(c.length_m) || !(c.length_m > 0))
        throw InputError(
            "fit_cylinder: initial.length_m must be finite and > 0, got " +
            str(c.length_m));
}

void check_params(const CylinderFitParams& p) {
    if (!std::isfinite(p.band_fraction) || !(p.band_fraction > 0))
        throw InputError(
            "CylinderFitParams.band_fraction must be finite and > 0, got " +
            str(p.band_fraction));
    if (p.max_iterations < 1)
        throw InputError("CylinderFitParams.max_iterations must be >= 1, got " +
                         std::to_string(p.max_iterations));
    if (!std::isfinite(p.converged_m) || !(p.converged_m >= 0))
        throw InputError(
            "CylinderFitParams.converged_m must be finite and >= 0, got " +
            str(p.converged_m));
    if (!std::isfinite(p.robust_k) || !(p.robust_k >= 0))
        throw InputError(
            "CylinderFitParams.robust_k must be finite and >= 0, got " +
            str(p.robust_k));
    if (p.min_points < 5)
        throw InputError(
            "CylinderFitParams.min_points must be >= 5 (the fit has 5 "
            "parameters), got " +
            std::to_string(p.min_points));
    if (!(p.length_quantile >= 0 && p.length_quantile < 0.5))
        throw InputError(
            "CylinderFitParams.length_quantile must be in [0, 0.5), got " +
            str(p.length_quantile));
}

/// The current estimate: a point on the axis, the unit axis, two unit vectors
/// completing it to a right-handed frame (u x v = axis) and the radius.
struct AxisFrame {
    Eigen::Vector3d point;
    Eigen::Vector3d axis;
    Eigen::Vector3d u;
    Eigen::Vector3d v;
    double radius_m = 0;
};

/// Re-orthogonalizes: normalizes the axis and rebuilds u, v around it, from
/// the coordinate axis least aligned with it (deterministic).
void orthogonalize(AxisFrame& f) {
    f.axis.normalize();
    const Eigen::Vector3d a = f.axis.cwiseAbs();
    Eigen::Vector3d e = Eigen::Vector3d::UnitZ();
    if (a.x() <= a.y() && a.x() <= a.z())
        e = Eigen::Vector3d::UnitX();
    else if (a.y() <= a.z())
        e = Eigen::Vector3d::UnitY();
    f.u = f.axis.cross(e).normalized();
    f.v = f.axis.cross(f.u);
}

/// The frame moved by a step: axis point by (s0, s1) along (u, v), axis
/// turned by s2 about u then s3 about v (about the axis point), radius by s4.
AxisFrame apply_step(const AxisFrame& f, const Vector5d& s) {
    AxisFrame g = f;
    g.point = f.point + s[0] * f.u + s[1] * f.v;
    g.axis =
        Eigen::AngleAxisd(s[3], f.v) * (Eigen::AngleAxisd(s[2], f.u) * f.axis);
    g.radius_m = f.radius_m + s[4];
    orthogonalize(g);
    return g;
}

/// Radial residual of each row of `x` (#C by 3): distance to the axis minus
/// the radius, m.
Eigen::VectorXd residuals(const Points3& x, const AxisFrame& f) {
    Eigen::VectorXd r(x.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
        const Eigen::Vector3d w = x.row(i).transpose() - f.point;
        r[i] = (w - w.dot(f.axis) * f.axis).norm() - f.radius_m;
    }
    return r;
}

/// Tukey biweight of each residual (CylinderFitParams::robust_k), or 1 each
/// when robust_k is 0.
Eigen::VectorXd robust_weights(const Eigen::VectorXd& r, double robust_k,
                               double min_scale_m) {
    const Eigen::Index n = r.size();
    if (robust_k == 0) return Eigen::VectorXd::Ones(n);
    const std::vector<double> values(r.data(), r.data() + n);
    const double centre = median(values);
    std::vector<double> dev(values.size());
    for (std::size_t i = 0; i < dev.size(); ++i)
        dev[i] = std::abs(values[i] - centre);
    const double c =
        std::max(robust_k * kMadToSigma * median(dev), min_scale_m);
    // All residuals alike (MAD 0) with converged_m 0: nothing stands out.
    if (!(c > 0)) return Eigen::VectorXd::Ones(n);
    Eigen::VectorXd w(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const double e = (r[i] - centre) / c;
        w[i] = std::abs(e) < 1 ? (1 - e * e) * (1 - e * e) : 0.0;
    }
    return w;
}

/// Moves the axis point along the axis to the weighted mean of the points'
/// axial coordinates, so that turns of the axis about it do not move the
/// surface on average (decouples direction from position).
void recentre(const Points3& x, const Eigen::VectorXd& w, AxisFrame& f) {
    double sum_w = 0, sum_wt = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
        sum_w += w[i];
        sum_wt += w[i] * (x.row(i).transpose() - f.point).dot(f.axis);
    }
    if (sum_w > 0) f.point += (sum_wt / sum_w) * f.axis;
}

/// Half the axial extent of the points with nonzero weight around the axis
/// point, m: how far a turn of the axis moves the surface, per radian.
double axial_reach(const Points3& x, const Eigen::VectorXd& w,
                   const AxisFrame& f) {
    double reach = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i)
        if (w[i] > 0)
            reach = std::max(
                reach, std::abs((x.row(i).transpose() - f.point).dot(f.axis)));
    return reach;
}

/// Gauss-Newton normal equations J^T W J and J^T W r of the weighted radial
/// residuals with respect to the five step parameters (apply_step()).
void normal_equations(const Points3& x, const Eigen::VectorXd& w,
                      const AxisFrame& f, Matrix5d& jtj, Vector5d& jtr) {
    jtj.setZero();
    jtr.setZero();
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
        if (w[i] == 0) continue;
        const Eigen::Vector3d p = x.row(i).transpose() - f.point;
        const double t = p.dot(f.axis);
        const Eigen::Vector3d q = p - t * f.axis;
        const double d = q.norm();
        // On the axis the radial direction is undefined; any will do.
        const Eigen::Vector3d n = d > 0 ? Eigen::Vector3d(q / d) : f.u;
        const double nu = n.dot(f.u), nv = n.dot(f.v);
        Vector5d j;
        // d(distance)/d(point) = -n; d(distance)/d(axis) = -t n, and the
        // turns move the axis by u x axis = -v and v x axis = u.
        j << -nu, -nv, t * nv, -t * nu, -1.0;
        jtj.noalias() += w[i] * j * j.transpose();
        jtr.noalias() += (w[i] * (d - f.radius_m)) * j;
    }
}

double weighted_cost(const Eigen::VectorXd& r, const Eigen::VectorXd& w) {
    return w.dot(r.cwiseAbs2());
}

/// Value at quantile q of sorted values, interpolating linearly.
double quantile(const std::vector<double>& sorted, double q) {
    const double pos = q * double(sorted.size() - 1);
    const std::size_t i = std::size_t(std::floor(pos));
    if (i + 1 >= sorted.size()) return sorted.back();
    return sorted[i] + (pos - double(i)) * (sorted[i + 1] - sorted[i]);
}

}  // namespace

CylinderFit fit_cylinder(const Points3& points, const Cylinder& initial,
                         const CylinderFitParams& params) {
    check_initial(initial);
    check_params(params);

    CylinderFit fit;
    fit.cylinder = initial;
    fit.cylinder.axis = initial.axis.normalized();

    // The points within the band around the initial cylinder.
    const Eigen::Vector3d a0 = fit.cylinder.axis;
    const double band_m = params.band_fraction * initial.radius_m;
    const double half_window_m = 0.5 * initial.length_m + band_m;
    std::vector<Eigen::Index> chosen;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
        const Eigen::Vector3d p = points.row(i).transpose() - initial.centre;
        const double t = p.dot(a0);
        const double d = (p - t * a0).norm();
        if (std::abs(t) <= half_window_m &&
            std::abs(d - initial.radius_m) <= band_m)
            chosen.push_back(i);  // false for a non-finite point
    }
    fit.considered = int(chosen.size());
    if (fit.considered < params.min_points) {
        fit.status = CylinderFitStatus::insufficient_points;
        return fit;
    }
    Points3 x(chosen.size(), 3);
    for (std::size_t k = 0; k < chosen.size(); ++k)
        x.row(Eigen::Index(k)) = points.row(chosen[k]);

    AxisFrame f;
    f.point = initial.centre;
    f.axis = a0;
    f.radius_m = initial.radius_m;
    orthogonalize(f);

    // Levenberg-Marquardt on the robustly weighted radial residuals; the
    // weights are fixed within an iteration and recomputed at its start.
    fit.status = CylinderFitStatus::max_iterations;
    double lambda = kLambdaStart;
    Matrix5d jtj;
    Vector5d jtr;
    for (int it = 1; it <= params.max_iterations; ++it) {
        fit.iterations = it;
        const Eigen::VectorXd r = residuals(x, f);
        const Eigen::VectorXd w =
            robust_weights(r, params.robust_k, params.converged_m);
        recentre(x, w, f);
        const double reach_m = axial_reach(x, w, f);
        normal_equations(x, w, f, jtj, jtr);
        const double cost = weighted_cost(r, w);
        // Marquardt's scaling by the diagonal, kept off zero so that a
        // direction the points do not constrain stays put.
        const Vector5d diag =
            jtj.diagonal().cwiseMax(1e-12 * jtj.diagonal().maxCoeff());

        bool accepted = false;
        bool stalled = false;
        Vector5d step = Vector5d::Zero();
        while (!accepted) {
            Matrix5d damped = jtj;
            damped.diagonal() += lambda * diag;
            step = damped.ldlt().solve(-jtr);
            const AxisFrame g = apply_step(f, step);
            if (step.allFinite() && g.radius_m > 0 &&
                weighted_cost(residuals(x, g), w) <= cost) {
                f = g;
                accepted = true;
                lambda = std::max(lambda / kLambdaFactor, kLambdaMin);
            } else if (lambda >= kLambdaMax) {
                stalled = true;  // no step lowers the cost: at its minimum
                break;
            } else {
                lambda *= kLambdaFactor;
            }
        }
        const double moved_m = std::hypot(step[0], step[1]) +
                               std::hypot(step[2], step[3]) * reach_m +
                               std::abs(step[4]);
        if (stalled || moved_m < params.converged_m) {
            fit.status = CylinderFitStatus::converged;
            break;
        }
    }

    // Inliers, RMS, and the extent along the fitted axis.
    const Eigen::VectorXd r = residuals(x, f);
    const Eigen::VectorXd w =
        robust_weights(r, params.robust_k, params.converged_m);
    std::vector<double> along;
    double sum_sq = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
        if (w[i] == 0) continue;
        sum_sq += r[i] * r[i];
        along.push_back((x.row(i).transpose() - f.point).dot(f.axis));
    }
    fit.inliers = int(along.size());
    fit.cylinder.axis = f.axis;
    fit.cylinder.radius_m = f.radius_m;
    fit.cylinder.centre = f.point;
    if (!along.empty()) {
        fit.rms_m = std::sqrt(sum_sq / double(along.size()));
        std::sort(along.begin(), along.end());
        const double lo = quantile(along, params.length_quantile);
        const double hi = quantile(along, 1 - params.length_quantile);
        fit.cylinder.length_m = (hi - lo) / (1 - 2 * params.length_quantile);
        fit.cylinder.centre = f.point + 0.5 * (lo + hi) * f.axis;
    }
    return fit;
}

}  // namespace artisan
