#include "artisan/match/correspondences.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace artisan {

Eigen::Vector2d spin_map(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                         const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = x - p;
    const double beta = n.dot(d);
    const double alpha =
        std::sqrt(std::max(0.0, d.squaredNorm() - beta * beta));
    return {alpha, beta};
}

double consistency_distance(const OrientedPoints& scene, int s1, int s2,
                            const OrientedPoints& model, int m1, int m2,
                            double* mean_length) {
    const Eigen::Vector2d sm = spin_map(model.points.row(m2).transpose(),
                                        model.normals.row(m2).transpose(),
                                        model.points.row(m1).transpose());
    const Eigen::Vector2d ss = spin_map(scene.points.row(s2).transpose(),
                                        scene.normals.row(s2).transpose(),
                                        scene.points.row(s1).transpose());
    const double L = 0.5 * (sm.norm() + ss.norm());
    if (mean_length) *mean_length = L;
    if (!(L > 0)) return std::numeric_limits<double>::infinity();
    return (sm - ss).norm() / L;
}

double outlier_threshold(std::vector<float>& values, const CorrespondenceParams& params) {
    const auto end = std::remove_if(values.begin(), values.end(),
                                    [](float v) { return !std::isfinite(v); });
    const auto n = std::size_t(end - values.begin());
    if (n < 8) return std::numeric_limits<double>::infinity();
    // Fourths, boxplot style, taken as the order statistics at n/4 and 3n/4.
    auto at = [&](std::size_t k) {
        std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), end);
        return double(values[k]);
    };
    const double upper = at((3 * n) / 4), lower = at(n / 4);
    return upper + params.outlier_fourth_spreads * (upper - lower);
}

std::vector<int> similarity_outliers(const std::vector<float>& values,
                                     const CorrespondenceParams& params) {
    std::vector<float> finite = values;
    std::vector<int> out;
    const double threshold = outlier_threshold(finite, params);
    if (!std::isfinite(threshold)) return out;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (std::isfinite(values[i]) && values[i] > threshold)
            out.push_back(int(i));
    std::stable_sort(out.begin(), out.end(), [&](int a, int b) {
        return values[std::size_t(a)] > values[std::size_t(b)];
    });
    if (int(out.size()) > params.max_per_scene_point)
        out.resize(std::size_t(std::max(0, params.max_per_scene_point)));
    return out;
}

std::vector<PointCorrespondence> filter_by_consistency(
    const std::vector<PointCorrespondence>& list,
    const CorrespondenceParams& params,
    const std::function<bool(const PointCorrespondence&,
                             const PointCorrespondence&)>& consistent) {
    if (list.empty()) return {};
    float best = -std::numeric_limits<float>::infinity();
    for (const auto& c : list) best = std::max(best, c.similarity);
    std::vector<PointCorrespondence> strong;
    for (const auto& c : list)
        if (!(params.min_relative_similarity > 0 && best > 0) ||
            c.similarity >= params.min_relative_similarity * best)
            strong.push_back(c);
    const std::size_t n = strong.size();
    std::vector<int> count(n, 0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            if (strong[i].scene == strong[j].scene ||
                !consistent(strong[i], strong[j]))
                continue;
            ++count[i];
            ++count[j];
        }
    std::vector<PointCorrespondence> out;
    const double need = params.min_consistent_fraction * double(n - 1);
    for (std::size_t i = 0; i < n; ++i)
        if (n >= 2 && count[i] >= need &&
            count[i] >= std::max(1, params.min_consistent))
            out.push_back(strong[i]);
    return out;
}

std::vector<PointCorrespondence> filter_correspondences(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, const CorrespondenceParams& params) {
    const double T = params.consistency_threshold;
    return filter_by_consistency(
        list, params,
        [&](const PointCorrespondence& a, const PointCorrespondence& b) {
            return a.model_point != b.model_point &&
                   consistency_distance(scene, a.scene, b.scene, model,
                                        a.model_point, b.model_point) < T &&
                   consistency_distance(scene, b.scene, a.scene, model,
                                        b.model_point, a.model_point) < T;
        });
}

}  // namespace artisan
