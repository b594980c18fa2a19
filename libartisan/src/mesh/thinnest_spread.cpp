#include "artisan/mesh/thinnest_spread.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace artisan {

double thinnest_spread(const Points3& X, const std::vector<int>& rows) {
    if (rows.size() < 3) return 0;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int v : rows) mean += X.row(v).transpose();
    mean /= double(rows.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int v : rows) {
        const Eigen::Vector3d e = X.row(v).transpose() - mean;
        C += e * e.transpose();
    }
    C /= double(rows.size());
    return std::sqrt(std::max(
        0.0,
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues()(0)));
}

}  // namespace artisan
