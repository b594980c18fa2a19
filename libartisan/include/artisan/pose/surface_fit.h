#pragma once
/// \file
/// How well a posed model surface explains scene points, measured against the
/// detailed surface (the CAD mesh it was remeshed from), and the choice among
/// a pose and its near-symmetric turns (pose/near_symmetries.h): the turn whose
/// detailed surface lies under the most scene points wins.
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/pose/near_symmetries.h"
#include "artisan/search/kd_tree.h"

namespace artisan {

/// Soft count of the scene points `which` (rows of `scene`, sensor frame)
/// that lie on the surface posed by `model_to_scene`: each adds
/// max(0, 1 - d^2 / tolerance^2), d its distance to the nearest point of
/// `surface` (dense samples of the model surface, model frame, kd-tree).
double surface_fit(const KdTree& surface, const Points3& scene,
                   const std::vector<int>& which,
                   const Eigen::Isometry3d& model_to_scene, double tolerance_m);

/// surface_fit()'s term for each of the points `which`, in order.
std::vector<double> surface_fit_terms(const KdTree& surface,
                                      const Points3& scene,
                                      const std::vector<int>& which,
                                      const Eigen::Isometry3d& model_to_scene,
                                      double tolerance_m);

/// Result of best_symmetric_turn().
struct SymmetricTurn {
    Eigen::Isometry3d model_to_scene;  ///< the winning pose
    int symmetry = -1;  ///< index into the symmetries; -1 = the pose itself
    double fit = 0;     ///< its surface_fit()
    double fit_of_pose = 0;  ///< surface_fit() of the pose as given
    double z = 0;            ///< paired z of the winner against the pose
};

/// Compares `model_to_scene` with `model_to_scene * S` for each near-symmetry
/// S by surface_fit() on the scene points `which`, at most `fit_points` of
/// them, evenly spread. With more than `finalists` turns, every turn is first
/// fitted on a fifth of those points and the best `finalists` go on.
///
/// A turn replaces the pose only when it fits better by a paired test over
/// the points: with d_i the difference of the two fits' terms at point i,
/// z = sum d_i / sqrt(sum d_i^2) must be at least `min_z` (points that both
/// fit alike do not count; a turn that only shuffles noise has z near 0, one
/// that puts the model's small distinguishing parts where the scene has them
/// has a large z). The finalists are chosen on points the test uses too, so
/// with many turns the best z is biased upwards. Of the turns that pass, the
/// best fit wins. Runs on the calling thread.
SymmetricTurn best_symmetric_turn(const KdTree& surface, const Points3& scene,
                                  const std::vector<int>& which,
                                  const Eigen::Isometry3d& model_to_scene,
                                  const std::vector<NearSymmetry>& symmetries,
                                  double tolerance_m, double min_z = 2.0,
                                  int fit_points = 1500, int finalists = 6);

}  // namespace artisan
