#include "artisan/pose/flat_continuation.h"

#include <cmath>
#include <string>

#include "artisan/core/error.h"
#include "artisan/mesh/thinnest_spread.h"

namespace artisan {

FlatContinuation flat_continuation(
    const Points3& model_points, const std::vector<int>& matched,
    const KdTree& model_tree, const OrientedPoints& scene,
    const KdTree& scene_tree, const Eigen::Isometry3d& model_to_scene,
    const Eigen::Vector3d& centre, const FlatContinuationParams& params) {
    const char* who = "flat_continuation: ";
    for (int v : matched)
        if (v < 0 || v >= model_points.rows())
            throw InputError(who + std::string("matched vertex ") +
                             std::to_string(v) + " is not a row of the " +
                             std::to_string(model_points.rows()) +
                             " model points");
    if (scene.normals.rows() != scene.points.rows())
        throw InputError(who + std::string("the scene has ") +
                         std::to_string(scene.points.rows()) + " points but " +
                         std::to_string(scene.normals.rows()) + " normals");
    if (scene_tree.size() != scene.points.rows() ||
        model_tree.size() != model_points.rows())
        throw InputError(who +
                         std::string("a tree does not index its points "
                                     "(scene tree ") +
                         std::to_string(scene_tree.size()) + " of " +
                         std::to_string(scene.points.rows()) + ", model tree " +
                         std::to_string(model_tree.size()) + " of " +
                         std::to_string(model_points.rows()) + ")");
    FlatContinuation c;
    if (matched.size() < 3) return c;
    // The plane of the matched vertices, model frame, and a basis in it.
    const PrincipalFrame frame = principal_frame(model_points, matched);
    const Eigen::Vector3d& mean = frame.mean;
    const Eigen::Matrix3d& E = frame.axes;
    const Eigen::Vector3d normal = E.col(0);
    std::vector<Eigen::Vector2d> flat;  // matched vertices in the plane
    flat.reserve(matched.size());
    for (int v : matched) {
        const Eigen::Vector3d e = model_points.row(v).transpose() - mean;
        flat.emplace_back(e.dot(E.col(1)), e.dot(E.col(2)));
    }
    const Eigen::Isometry3d to_model = model_to_scene.inverse();
    const Eigen::Vector3d scene_normal = model_to_scene.linear() * normal;
    const double min_cos = std::cos(params.normal_deg * M_PI / 180.0);
    const double r2 = params.radius_m * params.radius_m;
    for (const Neighbor& n :
         scene_tree.radius(model_to_scene * centre, params.radius_m)) {
        const Eigen::Index i = n.index;
        const Eigen::Vector3d q = to_model * scene.points.row(i).transpose();
        if (std::abs(normal.dot(q - mean)) > params.plane_tolerance_m) continue;
        if (std::abs(scene_normal.dot(scene.normals.row(i).transpose())) <
            min_cos)
            continue;
        const Neighbor m =
            model_tree.nearest_within(q, params.surface_distance_m);
        if (m.index >= 0) {
            ++c.on_model;
            continue;
        }
        ++c.off_model;
        const Eigen::Vector2d p((q - mean).dot(E.col(1)),
                                (q - mean).dot(E.col(2)));
        int sides = 0;
        for (const Eigen::Vector2d& w : flat) {
            const Eigen::Vector2d d = w - p;
            if (d.squaredNorm() > r2) continue;
            sides |= 1 << (int(d.x() >= 0) + 2 * int(d.y() >= 0));
            if (sides == 15) break;
        }
        c.enclosed += sides == 15;
    }
    return c;
}

}  // namespace artisan
