#include "artisan/pose/hull_intrusion.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

RevolutionHull revolution_hull(const Points3& samples,
                               const RevolutionAxis& axis, double slice_m) {
    if (samples.rows() == 0)
        throw InputError("revolution_hull: no surface samples");
    if (!(slice_m > 0))
        throw InputError("revolution_hull: slice height must be > 0, got " +
                         std::to_string(slice_m));
    RevolutionHull h;
    h.axis = axis;
    h.axis.axis.normalize();
    h.slice_m = slice_m;
    const Eigen::Vector3d a = h.axis.axis;
    std::vector<double> z(std::size_t(samples.rows())),
        r(std::size_t(samples.rows()));
    for (Eigen::Index i = 0; i < samples.rows(); ++i) {
        const Eigen::Vector3d d = samples.row(i).transpose() - h.axis.centre;
        z[std::size_t(i)] = d.dot(a);
        r[std::size_t(i)] = (d - z[std::size_t(i)] * a).norm();
    }
    h.z_min = *std::min_element(z.begin(), z.end());
    h.z_max = *std::max_element(z.begin(), z.end());
    const int n = std::max(1, int(std::ceil((h.z_max - h.z_min) / slice_m)));
    std::vector<double> own(std::size_t(n), 0.0);
    for (std::size_t i = 0; i < z.size(); ++i) {
        const int k = std::clamp(int((z[i] - h.z_min) / slice_m), 0, n - 1);
        own[std::size_t(k)] = std::max(own[std::size_t(k)], r[i]);
    }
    // A slice's radius is the largest of it and its neighbours: a point near
    // a step (a flange's face meeting its hub) is judged by the larger side.
    h.r_max.assign(std::size_t(n), 0.0);
    for (int k = 0; k < n; ++k)
        for (int j = std::max(0, k - 1); j <= std::min(n - 1, k + 1); ++j)
            h.r_max[std::size_t(k)] =
                std::max(h.r_max[std::size_t(k)], own[std::size_t(j)]);
    return h;
}

HullIntrusion hull_intrusion(const RevolutionHull& hull, const KdTree& surface,
                             const Points3& scene, const KdTree& scene_tree,
                             const Eigen::Isometry3d& model_to_scene,
                             double margin_m, double surface_distance_m) {
    HullIntrusion out;
    if (hull.r_max.empty()) return out;
    if (!(hull.slice_m > 0))
        throw InputError(
            "hull_intrusion: the hull's slice height must be > 0, "
            "got " +
            std::to_string(hull.slice_m));
    const Eigen::Vector3d a = hull.axis.axis;
    const double z_mid = 0.5 * (hull.z_min + hull.z_max);
    const double half = 0.5 * (hull.z_max - hull.z_min);
    const double r_big =
        *std::max_element(hull.r_max.begin(), hull.r_max.end());
    const Eigen::Vector3d mid = hull.axis.centre + z_mid * a;
    const Eigen::Isometry3d to_model = model_to_scene.inverse();
    const int n = int(hull.r_max.size());
    for (const Neighbor& nb : scene_tree.radius(
             model_to_scene * mid, std::sqrt(half * half + r_big * r_big))) {
        const Eigen::Vector3d q = to_model * scene.row(nb.index).transpose();
        const Eigen::Vector3d d = q - hull.axis.centre;
        const double z = d.dot(a);
        if (z < hull.z_min + margin_m || z > hull.z_max - margin_m) continue;
        const int k =
            std::clamp(int((z - hull.z_min) / hull.slice_m), 0, n - 1);
        if ((d - z * a).norm() > hull.r_max[std::size_t(k)] - margin_m)
            continue;
        ++out.inside;
        if (surface.nearest_within(q, surface_distance_m).index < 0)
            ++out.intruding;
    }
    return out;
}

}  // namespace artisan
