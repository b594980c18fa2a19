#include "artisan/mesh/plane_fit.h"

#include <Eigen/Eigenvalues>

namespace artisan {

std::optional<Eigen::Vector3d> PlaneFit::normal() const {
    if (count_ < 3) return std::nullopt;
    const Eigen::Matrix3d scatter =
        sq_ - sum_ * sum_.transpose() / double(count_);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(scatter);
    const auto& ev = es.eigenvalues();  // ascending
    if (!(ev[2] > 0) || !(ev[1] > 1e-12 * ev[2])) return std::nullopt;
    return es.eigenvectors().col(0).normalized();
}

}  // namespace artisan
