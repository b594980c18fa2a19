#include "artisan/pose/rigid_transform.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

std::optional<Eigen::Isometry3d> rigid_transform(const Points3& from,
                                                 const Points3& to) {
    if (from.rows() != to.rows())
        throw InputError("rigid_transform: " + std::to_string(from.rows()) +
                         " source points but " + std::to_string(to.rows()) +
                         " target points");
    const Eigen::Index n = from.rows();
    if (n < 3) return std::nullopt;
    const Eigen::RowVector3d cf = from.colwise().mean(),
                             ct = to.colwise().mean();
    const Eigen::MatrixXd F = from.rowwise() - cf, T = to.rowwise() - ct;
    const Eigen::JacobiSVD<Eigen::MatrixXd> spread(F);
    const Eigen::Vector3d sv = spread.singularValues();
    if (!(sv(1) > 1e-6 * sv(0))) return std::nullopt;  // collinear
    // Horn / Umeyama: R = V diag(1, 1, det) U^T from the SVD of F^T T.
    const Eigen::Matrix3d H = F.transpose() * T;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
        H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0)
        S(2, 2) = -1;
    const Eigen::Matrix3d R = svd.matrixV() * S * svd.matrixU().transpose();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R;
    X.translation() = ct.transpose() - R * cf.transpose();
    return X;
}

std::optional<Eigen::Isometry3d> point_to_plane_step(const Points3& from,
                                                     const Points3& to,
                                                     const Normals3& normal) {
    const Eigen::Index n = from.rows();
    if (n < 6 || to.rows() != n || normal.rows() != n) return std::nullopt;
    // Linearise about the centroid so rotation and translation are balanced.
    const Eigen::Vector3d c = from.colwise().mean().transpose();
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::Vector3d p = from.row(i).transpose() - c,
                              q = to.row(i).transpose() - c,
                              nn = normal.row(i).transpose();
        Eigen::Matrix<double, 6, 1> J;
        J << p.cross(nn), nn;
        A += J * J.transpose();
        b += J * (nn.dot(q - p));
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(A);
    if (es.info() != Eigen::Success ||
        !(es.eigenvalues()(0) > 1e-6 * es.eigenvalues()(5)))
        return std::nullopt;
    const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
    const Eigen::Vector3d w = x.head<3>();
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    const double angle = w.norm();
    if (angle > 0) D.linear() = Eigen::AngleAxisd(angle, w / angle).matrix();
    // x(3..5) is the translation of the centred points: undo the centring.
    D.translation() = x.tail<3>() + c - D.linear() * c;
    return D;
}

}  // namespace artisan
