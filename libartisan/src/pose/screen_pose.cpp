#include "artisan/pose/screen_pose.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace artisan {

PoseScreen screen_pose(const OrientedPoints& model, const OrientedPoints& scene,
                       const KdTree& scene_tree,
                       const Eigen::Isometry3d& model_to_scene,
                       double distance_m, double normal_deg, int max_vertices) {
    const double min_cos = std::cos(normal_deg * M_PI / 180.0);
    const Eigen::Index n_v = model.size();
    const Eigen::Index step =
        max_vertices > 0
            ? std::max<Eigen::Index>(1, (n_v + max_vertices - 1) / max_vertices)
            : 1;
    std::vector<int> matched;
    for (Eigen::Index v = 0; v < n_v; v += step) {
        const Eigen::Vector3d p =
            model_to_scene * model.points.row(v).transpose();
        const Neighbor n = scene_tree.nearest_within(p, distance_m);
        if (n.index < 0) continue;
        const Eigen::Vector3d mn =
            model_to_scene.linear() * model.normals.row(v).transpose();
        if (mn.dot(scene.normals.row(n.index).transpose()) < min_cos) continue;
        matched.push_back(int(v));
    }
    return {int(matched.size()), thinnest_spread(model.points, matched)};
}

}  // namespace artisan
