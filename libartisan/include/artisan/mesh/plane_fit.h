#pragma once
/// \file
/// Least-squares plane through a point and its neighbours: the normal of
/// Johnson and Hebert's oriented points, shared by model meshes and scene
/// meshes.
#include <Eigen/Core>
#include <optional>

namespace artisan {

/// Accumulates points in one pass (relative to `origin`, so there is no
/// cancellation far from the origin) and gives the normal of their
/// least-squares plane: the eigenvector of the smallest eigenvalue of their
/// scatter matrix. `origin` itself counts as one of the points.
class PlaneFit {
public:
    explicit PlaneFit(const Eigen::Vector3d& origin) : origin_(origin) {}
    void add(const Eigen::Vector3d& x) {
        const Eigen::Vector3d d = x - origin_;
        sum_ += d;
        sq_.noalias() += d * d.transpose();
        ++count_;
    }
    /// Unit normal, sign arbitrary; nullopt for fewer than 3 points or when
    /// they are collinear (the middle eigenvalue is not clearly above zero
    /// relative to the largest).
    std::optional<Eigen::Vector3d> normal() const;

private:
    Eigen::Vector3d origin_;
    Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sq_ = Eigen::Matrix3d::Zero();
    int count_ = 1;  // the origin
};

}  // namespace artisan
