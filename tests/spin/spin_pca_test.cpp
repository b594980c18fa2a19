// Spin-image principal components: normalization, the streaming covariance,
// the basis and the projection, on images drawn from a known low-dimensional
// family.
#include "artisan/spin/spin_pca.h"

#include <gtest/gtest.h>

#include <random>

#include "artisan/core/error.h"

namespace {

using namespace artisan;

/// `n` images of `bins` bins: a common base plus `k` fixed patterns with
/// random weights, plus noise of `noise` (all >= 0, as histograms are).
SpinStack family(int n, int bins, int k, double noise, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> g(0, 1);
    std::mt19937 fixed(99);  // the same patterns for every call
    std::uniform_real_distribution<double> uf(0, 1);
    Eigen::MatrixXd patterns(k, bins);
    for (int i = 0; i < k; ++i)
        for (int b = 0; b < bins; ++b) patterns(i, b) = uf(fixed);
    SpinStack s(n, bins);
    for (int r = 0; r < n; ++r) {
        Eigen::VectorXd x = Eigen::VectorXd::Constant(bins, 0.5);
        for (int i = 0; i < k; ++i) x += 3 * u(rng) * patterns.row(i).transpose();
        for (int b = 0; b < bins; ++b) x(b) = std::max(0.0, x(b) + noise * g(rng));
        s.row(r) = x.cast<float>().transpose();
    }
    return s;
}

TEST(SpinPca, NormalizedDistanceIsTheCorrelation) {
    const SpinStack s = family(2, 25, 3, 0.1, 1);
    const Eigen::VectorXd a = normalize_spin_image(s.row(0).data(), 25),
                          b = normalize_spin_image(s.row(1).data(), 25);
    EXPECT_NEAR(a.mean(), 0, 1e-12);
    EXPECT_NEAR(a.norm(), 1, 1e-12);
    const Eigen::VectorXd x = s.row(0).cast<double>().transpose(), y = s.row(1).cast<double>().transpose();
    const Eigen::VectorXd xc = x.array() - x.mean(), yc = y.array() - y.mean();
    const double R = xc.dot(yc) / (xc.norm() * yc.norm());
    EXPECT_NEAR((a - b).squaredNorm(), 2 * (1 - R), 1e-9);
    const float flat[4] = {2, 2, 2, 2};
    EXPECT_EQ(normalize_spin_image(flat, 4).norm(), 0.0);
}

TEST(SpinPca, StreamingInPartsGivesTheSameCovariance) {
    const SpinStack s = family(1000, 36, 4, 0.05, 2);
    SpinCovariance all(36), first(36), second(36);
    all.add(s);
    first.add(s.topRows(377));
    second.add(s.bottomRows(623));
    first.merge(second);
    EXPECT_EQ(first.count(), 1000);
    EXPECT_LT((first.covariance() - all.covariance()).norm(), 1e-12);
    // ... and the textbook covariance of the normalized images.
    Eigen::MatrixXd X(1000, 36);
    for (int r = 0; r < 1000; ++r) X.row(r) = normalize_spin_image(s.row(r).data(), 36).transpose();
    const Eigen::MatrixXd C = X.rowwise() - X.colwise().mean();
    EXPECT_LT((all.covariance() - C.transpose() * C / 1000.0).norm(), 1e-12);
}

TEST(SpinPca, AFamilyOfKPatternsNeedsAboutKComponents) {
    const SpinStack s = family(3000, 49, 3, 0.01, 3);
    SpinCovariance acc(49);
    acc.add(s);
    const SpinPca pca = fit_spin_pca(acc, {.energy = 0.99});
    // Normalization bends the 3-pattern family a little: a few more
    // components than 3 hold 99 percent, far fewer than 49.
    EXPECT_GE(pca.dims(), 3);
    EXPECT_LE(pca.dims(), 6);
    EXPECT_GE(pca.energy, 0.99);
    for (std::size_t i = 1; i < pca.variances.size(); ++i)
        EXPECT_LE(pca.variances[i], pca.variances[i - 1]);
    // Orthonormal rows.
    EXPECT_LT((pca.basis * pca.basis.transpose() - Eigen::MatrixXf::Identity(pca.dims(), pca.dims())).norm(),
              1e-4);
    // Distances between projections are those between the normalized
    // images, to within the discarded variance.
    const SpinStack test = family(50, 49, 3, 0.01, 4);
    const Eigen::MatrixXf p = pca.project(test);
    ASSERT_EQ(p.cols(), pca.dims());
    double worst = 0;
    for (int i = 0; i + 1 < 50; ++i) {
        const Eigen::VectorXd a = normalize_spin_image(test.row(i).data(), 49),
                              b = normalize_spin_image(test.row(i + 1).data(), 49);
        worst = std::max(worst, std::abs((a - b).norm() - double((p.row(i) - p.row(i + 1)).norm())));
    }
    EXPECT_LT(worst, 0.02);
    // A fixed number of components when asked.
    EXPECT_EQ(fit_spin_pca(acc, {.dims = 10}).dims(), 10);
}

TEST(SpinPca, BadInputIsRefused) {
    SpinCovariance acc(9);
    EXPECT_THROW(acc.covariance(), InputError);
    EXPECT_THROW(acc.add(SpinStack::Zero(3, 8)), InputError);
    EXPECT_THROW(SpinCovariance(0), InputError);
    acc.add(family(20, 9, 2, 0.1, 5));
    EXPECT_THROW(fit_spin_pca(acc, {.energy = 0}), InputError);
    EXPECT_THROW(fit_spin_pca(acc, {.dims = 10}), InputError);
    EXPECT_THROW(fit_spin_pca(acc).project(SpinStack::Zero(2, 8)), InputError);
}

}  // namespace
