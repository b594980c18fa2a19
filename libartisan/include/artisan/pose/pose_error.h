#pragma once
/// \file
/// The error of an estimated pose against the ground truth, aware of the
/// model's symmetries: a pose that differs from the truth by a rotation that
/// maps the model onto itself (a flange turned by one bolt pitch) is correct.
/// The symmetry is found from the surface itself: the model moved by the
/// relative transform is registered back onto itself by ICP; if it lands on
/// itself (RMS residual below a quarter of the resolution) the registered
/// transform is a symmetry, and the error is measured against truth o symmetry.
#include <Eigen/Geometry>

#include "artisan/core/types.h"

namespace artisan {

/// Rotation and translation error.
struct PoseError {
    double rotation_deg = 0;   ///< angle of the relative rotation
    double translation_m = 0;  ///< distance moved by the model's centroid
    bool symmetric = false;  ///< a non-trivial symmetry gave the smaller error
};

/// Error of `estimate` against `truth` (both model -> sensor) for a model with
/// vertices `model_points` (model frame) and mesh resolution `resolution_m`.
PoseError pose_error(const Eigen::Isometry3d& estimate,
                     const Eigen::Isometry3d& truth,
                     const Points3& model_points, double resolution_m);

}  // namespace artisan
