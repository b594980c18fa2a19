#include "artisan/mesh/thinnest_spread.h"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace artisan {

PrincipalFrame principal_frame(const Points3& X, const std::vector<int>& rows) {
    PrincipalFrame f;
    if (rows.empty()) return f;
    for (int v : rows) f.mean += X.row(v).transpose();
    f.mean /= double(rows.size());
    if (rows.size() < 3) return f;
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int v : rows) {
        const Eigen::Vector3d e = X.row(v).transpose() - f.mean;
        C += e * e.transpose();
    }
    C /= double(rows.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    f.axes = es.eigenvectors();  // ascending eigenvalues
    f.spread = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return f;
}

double thinnest_spread(const Points3& X, const std::vector<int>& rows) {
    return principal_frame(X, rows).spread(0);
}

}  // namespace artisan
