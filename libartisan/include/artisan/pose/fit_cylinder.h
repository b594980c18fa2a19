#pragma once
/// \file
/// Least-squares fit of a finite right circular cylinder to scene points,
/// starting from a recognized pose: the recognizer places a pipe model, and
/// this refines the pipe's axis and finds its radius and length from the
/// points it actually covers (scale-parameterized models). Works from a
/// partial view (a scanner sees some 120-180 degrees of a pipe), where the
/// radius is weakly conditioned, by Levenberg-Marquardt damping.
#include <Eigen/Core>

#include "artisan/core/types.h"

namespace artisan {

/// A finite right circular cylinder.
struct Cylinder {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< axis midpoint, m
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit direction
    double radius_m = 0;                               ///< radius, m
    double length_m = 0;  ///< length of the axis segment, m
};

/// Parameters of fit_cylinder().
struct CylinderFitParams {
    /// Scene points whose distance to the initial cylinder's surface is within
    /// band_fraction * initial radius, and whose axial position (from the
    /// initial centre, along the initial axis) is within half the initial
    /// length extended by that same band at each end, are considered; no
    /// other point takes part in the fit. Must be > 0.
    double band_fraction = 0.5;
    /// Levenberg-Marquardt iterations (accepted or not), at most; >= 1.
    int max_iterations = 50;
    /// Converged when an accepted step moves the surface (over the considered
    /// points' axial extent) by less than this, m; >= 0.
    double converged_m = 1e-9;
    /// Robust weights: Tukey's biweight w = (1 - (e / c)^2)^2 for |e| < c and
    /// 0 beyond, e = residual - median residual, c = robust_k * 1.4826 * MAD
    /// of the residuals (MAD about the median; c is at least converged_m),
    /// recomputed each iteration. So a point more than robust_k robust
    /// standard deviations off the surface gets zero weight. 0 = no robust
    /// weights (every considered point weighs 1). Must be >= 0.
    double robust_k = 2.5;
    /// Fewer considered points than this -> CylinderFitStatus::
    /// insufficient_points and the initial cylinder returned; >= 5.
    int min_points = 20;
    /// Length = spread of the inliers' axial coordinates between this
    /// quantile and 1 - it, divided by (1 - 2 * length_quantile): the extent
    /// of points spread evenly along the axis with that spread. Robust to a
    /// few stray points beyond the ends. In [0, 0.5).
    double length_quantile = 0.005;
};

/// How fit_cylinder() ended.
enum class CylinderFitStatus {
    /// A step moved the surface less than converged_m, or no damped step
    /// lowers the weighted cost any more (a numerical minimum).
    converged,
    max_iterations,      ///< stopped after max_iterations
    insufficient_points  ///< fewer than min_points considered; no fit
};

/// Result of fit_cylinder().
struct CylinderFit {
    /// The fitted cylinder; its centre is re-centred on the inliers' axial
    /// extent and its axis points the way the initial axis does. The initial
    /// cylinder (axis normalized) when status is insufficient_points.
    Cylinder cylinder;
    CylinderFitStatus status = CylinderFitStatus::insufficient_points;
    double rms_m = 0;    ///< RMS radial residual of the inliers, m
    int inliers = 0;     ///< considered points with nonzero weight at the end
    int considered = 0;  ///< points inside the initial band
    int iterations = 0;  ///< Levenberg-Marquardt iterations run
};

/// Fits a cylinder to the scene points near `initial` by robust
/// Levenberg-Marquardt on the radial residuals (distance to the axis minus
/// the radius). Five parameters: a point on the axis (2 DOF in the plane
/// orthogonal to the current axis), the direction (2 DOF, rotations about
/// two vectors orthogonal to it) and the radius; the frame is
/// re-orthogonalized around the new axis after each step, and the axis point
/// re-centred on the weighted points. The length and the axial position of
/// the centre come last, from the inliers' axial coordinates
/// (CylinderFitParams::length_quantile).
///
/// The points considered are chosen once, by the initial cylinder
/// (CylinderFitParams::band_fraction), so a fitted length cannot exceed the
/// initial length plus twice the band: start from a length at least as long
/// as the pipe's when it is unknown.
///
/// Deterministic: no randomness, sums in point order on the calling thread.
/// \param points  #P by 3 scene points, m, one row per point (rows with a
///                non-finite coordinate are never considered)
/// \param initial the cylinder to start from, e.g. a recognized pipe model's
///                pose and nominal size; a non-unit axis is normalized
/// \throws InputError if `initial` has a non-finite value, a radius or
///         length <= 0 or a zero axis, or a field of `params` is out of range
CylinderFit fit_cylinder(const Points3& points, const Cylinder& initial,
                         const CylinderFitParams& params = {});

}  // namespace artisan
