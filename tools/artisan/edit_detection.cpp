// Refining a detection's pose and fitting its dimensions (edit_detection.h).
#include "artisan/edit_detection.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>

#include "artisan/core/error.h"
#include "artisan/core/median.h"
#include "artisan/mesh/vertex_adjacency.h"
#include "artisan/pose/cylinder_extent.h"
#include "artisan/pose/verify_pose.h"
#include "artisan/search/kd_tree.h"

namespace artisan::tools {

Eigen::Matrix4d nudged(const Eigen::Matrix4d& pose, const Eigen::Vector3d& t,
                       const Eigen::Vector3d& deg) {
    const Eigen::Vector3d r = deg * M_PI / 180;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    Eigen::Matrix4d out = pose;
    const Eigen::Quaterniond q(Eigen::Matrix3d(R * pose.topLeftCorner<3, 3>()));
    out.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
    out.topRightCorner<3, 1>() = pose.topRightCorner<3, 1>() + t;
    return out;
}

RefinedPose refine_pose(const modeldb::ModelRecord& model, const Eigen::Matrix4d& initial,
                        const ProcessedScene& scene) {
    if (scene.points.points.rows() == 0)
        throw InputError("refine: the scene has no points");
    const VertexAdjacency adjacency =
        vertex_adjacency(mesh_faces(model.mesh), model.points.points.rows());
    const KdTree tree(scene.points.points);
    std::vector<int> seeds(std::size_t(model.points.points.rows()));
    std::iota(seeds.begin(), seeds.end(), 0);
    Eigen::Isometry3d T(initial);
    const VerifiedPose v = verify_pose(model.points, adjacency, scene.points, tree, T, seeds,
                                       std::max(model.info.resolution_m, scene.resolution_m));
    return {v.model_to_scene.matrix(), v.matched_fraction, v.rms_m, v.iterations};
}

Cylinder model_cylinder(const modeldb::ModelRecord& model) {
    const Points3& P = model.points.points;
    if (P.rows() < 3) throw InputError(model.info.name + ": too few points for a cylinder");
    const Eigen::RowVector3d mean = P.colwise().mean();
    const Eigen::MatrixXd C = (P.rowwise() - mean).transpose() * (P.rowwise() - mean);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Eigen::Matrix3d(C / double(P.rows())));
    const Eigen::Vector3d axis = es.eigenvectors().col(2);  // the largest variance
    std::vector<double> radial(std::size_t(P.rows()));
    double lo = INFINITY, hi = -INFINITY;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const Eigen::Vector3d d = (P.row(i) - mean).transpose();
        const double t = d.dot(axis);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
        radial[std::size_t(i)] = (d - t * axis).norm();
    }
    return {mean.transpose() + 0.5 * (lo + hi) * axis, axis, median(radial), hi - lo};
}

nlohmann::json fit_cylinder_dimensions(const modeldb::ModelRecord& model,
                                       const Eigen::Matrix4d& pose, const ProcessedScene& scene) {
    const Cylinder own = model_cylinder(model);
    const Eigen::Isometry3d T(pose);
    Cylinder c{T * own.centre, (T.linear() * own.axis).normalized(), own.radius_m, own.length_m};
    // 1. Radius and axis from the points near the posed model's cylinder.
    CylinderFit fit = fit_cylinder(scene.points.points, c);
    int rounds = 1;
    // 2. The run of the surface seen along that axis (cylinder_extent.h:
    //    slices seen over a wide arc, so not the floor beside a lying pipe),
    //    then the fit again over that run, and its run again.
    CylinderExtent extent;
    for (; fit.status != CylinderFitStatus::insufficient_points && rounds < 3; ++rounds) {
        extent = cylinder_extent(scene.points.points, fit.cylinder, 0.0, fit.rms_m);
        if (extent.slices == 0) break;
        Cylinder run = fit.cylinder;
        run.centre += 0.5 * (extent.from_m + extent.to_m) * run.axis;
        run.length_m = extent.length_m();
        // A narrow band: the floor strip along the run stays out of the fit.
        fit = fit_cylinder(scene.points.points, run, {.band_fraction = 0.2});
    }
    if (fit.status != CylinderFitStatus::insufficient_points) {
        extent = cylinder_extent(scene.points.points, fit.cylinder, 0.0, fit.rms_m);
        if (extent.slices > 0) {
            fit.cylinder.centre += 0.5 * (extent.from_m + extent.to_m) * fit.cylinder.axis;
            fit.cylinder.length_m = extent.length_m();
        }
    }
    const char* status = fit.status == CylinderFitStatus::converged        ? "converged"
                         : fit.status == CylinderFitStatus::max_iterations ? "max_iterations"
                                                                           : "insufficient_points";
    const Cylinder& r = fit.cylinder;
    return {{"kind", "cylinder"},
            {"frame", "scan"},
            {"centre_m", {r.centre.x(), r.centre.y(), r.centre.z()}},
            {"axis", {r.axis.x(), r.axis.y(), r.axis.z()}},
            {"radius_m", r.radius_m},
            {"length_m", r.length_m},
            {"rms_m", fit.rms_m},
            {"inliers", fit.inliers},
            {"considered", fit.considered},
            {"status", status},
            {"rounds", rounds},
            {"model_radius_m", own.radius_m},
            {"model_length_m", own.length_m}};
}

}  // namespace artisan::tools
