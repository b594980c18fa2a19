#pragma once
/// \file
/// The turns of a model that (nearly) map its surface onto itself: a fan's
/// blade pitch, a flange's or a pipe's any turn about its axis, an elbow's
/// half turn. Spin images cannot tell such poses apart; their small
/// distinguishing parts (a fan's struts, a flange's bolt holes) can, when the
/// poses are compared against the detailed surface (pose/surface_fit.h).
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/match/ring_correspondences.h"
#include "artisan/search/kd_tree.h"

namespace artisan {

/// Parameters of near_symmetries(). Distances in model resolutions.
struct NearSymmetryParams {
    double step_deg = 3.0;  ///< turns tried about each axis: step, 2 step, ...
    /// A turned surface point lands on the surface when it is within this
    /// distance of it ...
    double tolerance_resolutions = 0.5;
    /// ... and a turn is a near-symmetry when at least this share lands.
    double min_share = 0.9;
    int probe_points = 1000;  ///< surface points tested per turn (spread)
    /// Turns smaller than this (either way) are not tried: every shape
    /// passes them.
    double min_turn_deg = 10.0;
    /// A near-symmetry whose share is at least this is exact (the valve's
    /// half turn about its stem): the turned model is the same shape, so no
    /// evidence can, or need, tell the two poses apart.
    double exact_share = 0.99;
};

/// One near-symmetry of a model.
struct NearSymmetry {
    Eigen::Isometry3d transform;  ///< model frame -> model frame
    Eigen::Vector3d axis;         ///< unit axis (through `centre`)
    Eigen::Vector3d centre;       ///< area centroid of the surface, m
    double angle_deg = 0;         ///< turn about the axis, (0, 360)
    double share = 0;             ///< share of turned points that landed
    bool exact = false;           ///< share >= NearSymmetryParams::exact_share
};

/// Tries turns about the three principal axes of the surface samples (through
/// their centroid) and returns those under which at least `min_share` of the
/// turned samples land on the surface, best first. `surface` is `samples`'
/// kd-tree (sample_surface() points of the model, model frame);
/// `resolution_m` its mesh resolution.
/// \throws InputError if samples has fewer than 3 rows or resolution <= 0
std::vector<NearSymmetry> near_symmetries(
    const Points3& samples, const KdTree& surface, double resolution_m,
    const NearSymmetryParams& params = {});

/// The turns near_symmetries() tries about each axis, degrees in (0, 360).
std::vector<double> turns_tried(const NearSymmetryParams& params);

/// The axis of revolution of a model whose near-symmetries about one axis
/// include at least `min_share` of the turns tried about it (a flange, a
/// pipe), through that axis's centre; nullopt when there is none.
std::optional<RevolutionAxis> revolution_axis(
    const std::vector<NearSymmetry>& symmetries,
    const NearSymmetryParams& params, double min_share);

}  // namespace artisan
