#include "artisan/spin/spin_pca.h"

#include <Eigen/Eigenvalues>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

Eigen::VectorXd normalize_spin_image(const float* image, Eigen::Index bins) {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXf>(image, bins).cast<double>();
    x.array() -= x.mean();
    const double n = x.norm();
    if (n > 0) x /= n;
    return x;
}

SpinCovariance::SpinCovariance(Eigen::Index bins) : bins_(bins) {
    if (bins < 1) throw InputError("SpinCovariance: bins must be >= 1");
    sum_ = Eigen::VectorXd::Zero(bins);
    outer_ = Eigen::MatrixXd::Zero(bins, bins);
}

void SpinCovariance::add(const SpinStack& stack) {
    if (stack.rows() == 0) return;
    if (stack.cols() != bins_)
        throw InputError("SpinCovariance: a stack of " + std::to_string(stack.cols()) +
                         " bins added to an accumulator of " + std::to_string(bins_));
    // A block of normalized images at a time: one rank-k update per block.
    constexpr Eigen::Index kBlock = 256;
    Eigen::MatrixXd block(bins_, kBlock);
    for (Eigen::Index r0 = 0; r0 < stack.rows(); r0 += kBlock) {
        const Eigen::Index k = std::min(kBlock, stack.rows() - r0);
        for (Eigen::Index i = 0; i < k; ++i)
            block.col(i) = normalize_spin_image(stack.row(r0 + i).data(), bins_);
        sum_ += block.leftCols(k).rowwise().sum();
        outer_.selfadjointView<Eigen::Upper>().rankUpdate(block.leftCols(k));
        count_ += k;
    }
}

void SpinCovariance::merge(const SpinCovariance& other) {
    if (other.bins_ != bins_)
        throw InputError("SpinCovariance: merging accumulators of " + std::to_string(other.bins_) +
                         " and " + std::to_string(bins_) + " bins");
    sum_ += other.sum_;
    outer_ += other.outer_;
    count_ += other.count_;
}

Eigen::VectorXd SpinCovariance::mean() const {
    return count_ > 0 ? Eigen::VectorXd(sum_ / double(count_)) : Eigen::VectorXd::Zero(bins_);
}

Eigen::MatrixXd SpinCovariance::covariance() const {
    if (count_ == 0) throw InputError("SpinCovariance: no image was added");
    const Eigen::VectorXd m = mean();
    Eigen::MatrixXd c = outer_.selfadjointView<Eigen::Upper>();
    c /= double(count_);
    c -= m * m.transpose();
    return c;
}

SpinPca fit_spin_pca(const SpinCovariance& acc, const SpinPcaParams& P) {
    if (!(P.energy > 0 && P.energy <= 1))
        throw InputError("fit_spin_pca: energy must be in (0, 1], got " + std::to_string(P.energy));
    if (P.dims < 0 || P.dims > acc.bins())
        throw InputError("fit_spin_pca: dims must be in [0, " + std::to_string(acc.bins()) +
                         "], got " + std::to_string(P.dims));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(acc.covariance());
    if (eig.info() != Eigen::Success) throw NumericalError("fit_spin_pca: the eigensolver failed");
    const Eigen::Index D = acc.bins();
    SpinPca out;
    out.mean = acc.mean().cast<float>();
    // Eigen orders eigenvalues ascending; the components go largest first.
    double total = 0;
    for (Eigen::Index i = 0; i < D; ++i) {
        out.variances.push_back(std::max(0.0, eig.eigenvalues()(D - 1 - i)));
        total += out.variances.back();
    }
    int S = P.dims;
    if (S == 0) {
        double kept = 0;
        S = 0;
        while (S < D && (total <= 0 || kept < P.energy * total)) kept += out.variances[std::size_t(S++)];
        S = std::max(S, 1);
    }
    out.basis.resize(S, D);
    double kept = 0;
    for (int i = 0; i < S; ++i) {
        out.basis.row(i) = eig.eigenvectors().col(D - 1 - i).cast<float>().transpose();
        kept += out.variances[std::size_t(i)];
    }
    out.energy = total > 0 ? kept / total : 1.0;
    return out;
}

Eigen::MatrixXf SpinPca::project(const SpinStack& stack) const {
    if (stack.cols() != mean.size())
        throw InputError("SpinPca::project: a stack of " + std::to_string(stack.cols()) +
                         " bins for a basis of " + std::to_string(mean.size()));
    Eigen::MatrixXf out(stack.rows(), basis.rows());
    for (Eigen::Index r = 0; r < stack.rows(); ++r) out.row(r) = project(stack.row(r).data()).transpose();
    return out;
}

Eigen::VectorXf SpinPca::project(const float* image) const {
    const Eigen::VectorXf x = normalize_spin_image(image, mean.size()).cast<float>() - mean;
    return basis * x;
}

}  // namespace artisan
