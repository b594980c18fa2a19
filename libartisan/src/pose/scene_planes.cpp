#include "artisan/pose/scene_planes.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "artisan/core/error.h"
#include "artisan/mesh/thinnest_spread.h"

namespace artisan {

std::vector<ScenePlane> find_scene_planes(const OrientedPoints& scene,
                                          const ScenePlaneParams& params) {
    if (scene.normals.rows() != scene.points.rows())
        throw InputError(
            "find_scene_planes: " + std::to_string(scene.points.rows()) +
            " points but " + std::to_string(scene.normals.rows()) + " normals");
    std::vector<ScenePlane> planes;
    const Eigen::Index n = scene.points.rows();
    if (n < 3) return planes;
    const double cos_normal = std::cos(params.normal_deg * M_PI / 180.0);
    const auto min_inliers = std::max<std::size_t>(
        3, std::size_t(std::ceil(params.min_share * double(n))));
    std::vector<int> left(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < left.size(); ++i) left[i] = int(i);
    std::mt19937_64 rng(params.seed);
    auto on = [&](int i, const Eigen::Vector3d& nrm, double d) {
        const Eigen::Vector3d p = scene.points.row(i).transpose();
        return std::abs(nrm.dot(p) - d) <= params.tolerance_m &&
               std::abs(nrm.dot(scene.normals.row(i).transpose())) >=
                   cos_normal;
    };
    for (int k = 0; k < params.max_planes && left.size() >= min_inliers; ++k) {
        std::uniform_int_distribution<std::size_t> pick(0, left.size() - 1);
        const std::size_t stride = std::max<std::size_t>(1, left.size() / 2000);
        std::size_t best_count = 0;
        Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
        double best_d = 0;
        for (int it = 0; it < params.iterations; ++it) {
            const Eigen::Vector3d a = scene.points.row(left[pick(rng)]);
            const Eigen::Vector3d b = scene.points.row(left[pick(rng)]);
            const Eigen::Vector3d c = scene.points.row(left[pick(rng)]);
            Eigen::Vector3d nrm = (b - a).cross(c - a);
            const double len = nrm.norm();
            if (!(len > 1e-12)) continue;
            nrm /= len;
            const double d = nrm.dot(a);
            // Scored on every stride-th point left (about 2000).
            std::size_t count = 0;
            for (std::size_t j = 0; j < left.size(); j += stride)
                count += on(left[j], nrm, d);
            if (count > best_count) {
                best_count = count;
                best_n = nrm;
                best_d = d;
            }
        }
        if (best_count * stride < min_inliers / 2) break;
        // Refine on the inliers (least-squares plane), then take the
        // inliers of the refined plane.
        std::vector<int> in;
        for (int i : left)
            if (on(i, best_n, best_d)) in.push_back(i);
        const PrincipalFrame f = principal_frame(scene.points, in);
        Eigen::Vector3d nrm = f.axes.col(0).normalized();
        double d = nrm.dot(f.mean);
        if (d > 0) {  // face the sensor at the origin
            nrm = -nrm;
            d = -d;
        }
        ScenePlane plane;
        plane.normal = nrm;
        plane.offset = d;
        plane.tolerance_m = params.tolerance_m;
        std::vector<int> rest;
        for (int i : left) (on(i, nrm, d) ? plane.inliers : rest).push_back(i);
        if (plane.inliers.size() < min_inliers) break;
        left = std::move(rest);
        planes.push_back(std::move(plane));
    }
    return planes;
}

PlanePenetration plane_penetration(const ScenePlane& plane,
                                   const Points3& scene_points,
                                   const Points3& model,
                                   const Eigen::Isometry3d& T,
                                   double margin_m) {
    PlanePenetration p;
    p.vertices = int(model.rows());
    if (model.rows() == 0) return p;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (Eigen::Index v = 0; v < model.rows(); ++v)
        centre += T * model.row(v).transpose();
    centre /= double(model.rows());
    double radius = 0;
    for (Eigen::Index v = 0; v < model.rows(); ++v) {
        const Eigen::Vector3d q = T * model.row(v).transpose();
        radius = std::max(radius, (q - centre).norm());
        const double h = plane.distance(q);
        p.below += h < -margin_m;
        p.above += h > margin_m;
    }
    // Eight 45-degree sectors about the centre's foot on the plane, between
    // 1 and 2 model radii from it: which show the plane, and which show
    // surface behind it (the plane ends there: a box top's edge, with the
    // floor beyond it). Sectors showing neither are hidden (the model's own
    // shadow, an occluder).
    const Eigen::Vector3d e1 = plane.normal.unitOrthogonal();
    const Eigen::Vector3d e2 = plane.normal.cross(e1);
    const Eigen::Vector3d foot = centre - plane.distance(centre) * plane.normal;
    int on[8] = {0, 0, 0, 0, 0, 0, 0, 0}, behind[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    auto sector = [&](const Eigen::Vector3d& x) {
        const Eigen::Vector3d d = x - foot;
        const double u = d.dot(e1), w = d.dot(e2);
        const double r = std::hypot(u, w);
        if (r < radius || r > 2 * radius) return -1;
        return std::clamp(int((std::atan2(w, u) + M_PI) / (M_PI / 4)), 0, 7);
    };
    for (int i : plane.inliers) {
        if (i < 0 || i >= scene_points.rows())
            throw InputError("plane_penetration: inlier " + std::to_string(i) +
                             " of a scene of " +
                             std::to_string(scene_points.rows()) + " points");
        const int k = sector(scene_points.row(i).transpose());
        if (k >= 0) ++on[k];
    }
    for (Eigen::Index i = 0; i < scene_points.rows(); ++i) {
        const Eigen::Vector3d x = scene_points.row(i).transpose();
        if (plane.distance(x) >= -3 * plane.tolerance_m) continue;
        const int k = sector(x);
        if (k >= 0) ++behind[k];
    }
    int seen = 0, open = 0;
    for (int k = 0; k < 8; ++k) {
        seen += on[k] >= 3;
        open += behind[k] >= 3;
    }
    p.surrounds = seen >= 4 && open == 0;
    return p;
}

}  // namespace artisan
