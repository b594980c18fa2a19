#include "artisan/pose/pose_error.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "artisan/pose/rigid_transform.h"
#include "artisan/search/kd_tree.h"

namespace artisan {
namespace {

double rotation_angle_deg(const Eigen::Matrix3d& R) {
    const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
    return std::acos(c) * 180.0 / M_PI;
}

PoseError direct_error(const Eigen::Isometry3d& estimate,
                       const Eigen::Isometry3d& truth,
                       const Eigen::Vector3d& centroid) {
    PoseError e;
    e.rotation_deg =
        rotation_angle_deg(truth.linear().transpose() * estimate.linear());
    e.translation_m = (estimate * centroid - truth * centroid).norm();
    return e;
}

}  // namespace

PoseError pose_error(const Eigen::Isometry3d& estimate,
                     const Eigen::Isometry3d& truth,
                     const Points3& model_points, double resolution_m) {
    const Eigen::Vector3d c = model_points.colwise().mean().transpose();
    PoseError best = direct_error(estimate, truth, c);
    if (model_points.rows() < 10 || !(resolution_m > 0)) return best;
    if (best.rotation_deg < 0.5 && best.translation_m < 0.25 * resolution_m)
        return best;  // no symmetry can do better by much
    // Normals of the model points from their 8 nearest neighbours, so the
    // self-registration residual is point-to-plane (the vertices of a
    // symmetric mesh need not map onto each other, its surface does).
    const KdTree tree(model_points);
    const Eigen::Index n = model_points.rows();
    Normals3 normal(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
        const auto nb = tree.knn(model_points.row(i).transpose(), 8);
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        for (const auto& q : nb) m += model_points.row(q.index).transpose();
        m /= double(nb.size());
        Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
        for (const auto& q : nb) {
            const Eigen::Vector3d d = model_points.row(q.index).transpose() - m;
            C += d * d.transpose();
        }
        normal.row(i) = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C)
                            .eigenvectors()
                            .col(0)
                            .transpose();
    }
    // S maps the model (model frame) onto itself, starting from the relative
    // transform truth^-1 estimate.
    Eigen::Isometry3d S = truth.inverse() * estimate;
    const double gate = 3.0 * resolution_m;
    double rms = INFINITY;
    for (int it = 0; it < 40; ++it) {
        Points3 from(n, 3), to(n, 3);
        Normals3 nrm(n, 3);
        Eigen::Index k = 0;
        double sum2 = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
            const Eigen::Vector3d p = S * model_points.row(i).transpose();
            const Neighbor nb = tree.nearest_within(p, gate);
            if (nb.index < 0) continue;
            from.row(k) = p.transpose();
            to.row(k) = model_points.row(nb.index);
            nrm.row(k) = normal.row(nb.index);
            const double d = nrm.row(k).dot(to.row(k) - from.row(k));
            sum2 += d * d;
            ++k;
        }
        if (k < n / 2) return best;  // the surface does not land on itself
        rms = std::sqrt(sum2 / double(k));
        from.conservativeResize(k, 3);
        to.conservativeResize(k, 3);
        nrm.conservativeResize(k, 3);
        auto D = point_to_plane_step(from, to, nrm);
        if (!D) D = rigid_transform(from, to);
        if (!D) break;
        S = *D * S;
        if (D->translation().norm() < 1e-9 &&
            rotation_angle_deg(D->linear()) < 1e-5)
            break;
    }
    if (!(rms < 0.25 * resolution_m)) return best;
    // truth * S is an equivalent true pose.
    PoseError sym = direct_error(estimate, truth * S, c);
    if (sym.rotation_deg + 1e3 * sym.translation_m <
        best.rotation_deg + 1e3 * best.translation_m) {
        sym.symmetric = true;
        return sym;
    }
    return best;
}

}  // namespace artisan
