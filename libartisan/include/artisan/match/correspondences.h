#pragma once
/// \file
/// Point correspondences from spin-image similarity (Johnson and Hebert, PAMI
/// 1999, section 4.1-4.2): for each scene point, the model points whose
/// similarity is an upper outlier of that scene point's similarity histogram;
/// then the weak and the geometrically inconsistent ones are dropped.
#include <functional>
#include <vector>

#include "artisan/core/types.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// A scene point matched to a point of one model.
struct PointCorrespondence {
    int scene = 0;         ///< row of the scene's oriented points
    int model = 0;         ///< index of the model
    int model_point = 0;   ///< row of that model's oriented points
    float similarity = 0;  ///< C of the two spin images
};

/// Parameters of select_correspondences() and filter_correspondences().
struct CorrespondenceParams {
    /// A similarity is an outlier when it exceeds the upper fourth of the
    /// scene point's distribution by this many fourth spreads (3 = "extreme
    /// outliers" of the boxplot rule Johnson and Hebert use).
    double outlier_fourth_spreads = 3.0;
    /// At most this many correspondences per scene point (the most similar).
    /// Many, because a model with a symmetry of revolution (flange, pipe,
    /// vessel) has a ring of model points with equally similar images: with
    /// few per scene point, the right one is rarely among them. On the
    /// recognition evaluation's scenes 50-99, 5, 10 and 15 recognized 55, 59
    /// and 60 percent, with 0.34, 0.14 and 0.10 false positives per scene
    /// (under the acceptance rules of recognition/recognize.h).
    int max_per_scene_point = 15;
    /// Drop correspondences whose similarity is below this fraction of the
    /// best similarity of the same model (0 = off; also off when the best is
    /// not positive).
    double min_relative_similarity = 0.0;
    /// Two correspondences are geometrically consistent when the spin-map
    /// coordinates of each in the other's basis agree to this relative
    /// distance, d_gc (dimensionless).
    double consistency_threshold = 0.25;
    /// Keep a correspondence only if it is consistent with at least this
    /// fraction of the other correspondences of its model (Johnson and Hebert
    /// use 1/4 with one model; here every model's list also holds the
    /// scene's other objects and clutter, so the bar is lower) ...
    double min_consistent_fraction = 0.0;
    /// ... and with at least this many.
    int min_consistent = 3;
};

/// Spin-map coordinates (alpha, beta) of point x in the basis (p, n), m.
Eigen::Vector2d spin_map(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                         const Eigen::Vector3d& x);

/// Relative consistency distance d_gc of correspondences (s1, m1), (s2, m2):
/// |S_m2(m1) - S_s2(s1)| / ((|S_m2(m1)| + |S_s2(s1)|) / 2), and the mean
/// spin-map length (|S_m2(m1)| + |S_s2(s1)|) / 2 (m) through `mean_length`.
double consistency_distance(const OrientedPoints& scene, int s1, int s2,
                            const OrientedPoints& model, int m1, int m2,
                            double* mean_length = nullptr);

/// The boxplot bar of the outlier rule: the upper fourth of `values` plus
/// outlier_fourth_spreads fourth spreads (the fourths are the order
/// statistics at n/4 and 3n/4 of the finite values); +infinity when fewer
/// than 8 values are finite. Reorders `values`.
double outlier_threshold(std::vector<float>& values, const CorrespondenceParams& params);

/// Outlier selection for one scene point: `values` holds its similarity to
/// every candidate model point (-inf = none). Returns the indices of the
/// outliers, most similar first, at most max_per_scene_point.
std::vector<int> similarity_outliers(const std::vector<float>& values,
                                     const CorrespondenceParams& params);

/// Filters the correspondences of one model (all with the same `model`): the
/// weak ones, then those consistent with too few others (both directions of
/// d_gc below the threshold). Keeps the input order.
std::vector<PointCorrespondence> filter_correspondences(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, const CorrespondenceParams& params);

/// The filter of filter_correspondences() with any pairwise test:
/// `consistent(a, b)` is asked once for each pair of correspondences of
/// different scene points (a before b in the list).
std::vector<PointCorrespondence> filter_by_consistency(
    const std::vector<PointCorrespondence>& list,
    const CorrespondenceParams& params,
    const std::function<bool(const PointCorrespondence&,
                             const PointCorrespondence&)>& consistent);

}  // namespace artisan
