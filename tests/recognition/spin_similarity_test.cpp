// Similarity of spin images (match/spin_similarity.h), the kd-tree
// (search/kd_tree.h) and the least-squares pose (pose/rigid_transform.h) on
// values worked out by hand or by brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/match/correspondences.h"
#include "artisan/match/spin_similarity.h"
#include "artisan/pose/rigid_transform.h"
#include "artisan/search/kd_tree.h"

namespace artisan {
namespace {

TEST(SpinSimilarity, HandMadeImages) {
    // Overlap = bins 0..4 (both > 0); bin 5 only in a, bin 6 only in b.
    const std::vector<float> a = {1, 2, 3, 4, 5, 7, 0, 0, 0};
    const std::vector<float> b = {2, 4, 5, 9, 10, 0, 3, 0, 0};
    // By hand over the overlap: x = 1..5, y = 2,4,5,9,10.
    // mean x = 3, mean y = 6; sxy = (-2)(-4)+(-1)(-2)+0+1*3+2*4 = 21,
    // sxx = 10, syy = 16+4+1+9+16 = 46; R = 21 / sqrt(460).
    const double R = 21.0 / std::sqrt(460.0);
    SpinSimilarityParams p;
    p.min_overlap_bins = 5;
    p.lambda = 3.0;
    const SpinSimilarity s = spin_similarity(a.data(), b.data(), 9, p);
    EXPECT_EQ(s.overlap, 5);
    EXPECT_NEAR(s.correlation, R, 1e-12);
    EXPECT_NEAR(s.value, std::pow(std::atanh(R), 2) - 3.0 / 2.0, 1e-9);
    // lambda weighs the 1/(N-3) term only.
    p.lambda = 0.0;
    EXPECT_NEAR(spin_similarity(a.data(), b.data(), 9, p).value,
                std::pow(std::atanh(R), 2), 1e-9);
    // Too little overlap: no similarity.
    p.min_overlap_bins = 6;
    EXPECT_EQ(spin_similarity(a.data(), b.data(), 9, p).value,
              -std::numeric_limits<double>::infinity());
}

TEST(SpinSimilarity, ScaleInvariantAndAntiCorrelationIsNotLikeness) {
    std::vector<float> a(225, 0.0f), b(225, 0.0f), c(225, 0.0f);
    for (int k = 0; k < 60; ++k) {
        a[std::size_t(k * 3)] = float(1 + (k * 7) % 11);
        b[std::size_t(k * 3)] = 2.5f * a[std::size_t(k * 3)];  // scaled copy
        c[std::size_t(k * 3)] = float(13 - (k * 7) % 11);      // reversed
    }
    const auto same = spin_similarity(a.data(), b.data(), 225);
    EXPECT_NEAR(same.correlation, 1.0, 1e-6);
    EXPECT_EQ(same.overlap, 60);
    EXPECT_GT(same.value, 10.0);  // atanh(1 - 1e-7)^2 = 72
    const auto anti = spin_similarity(a.data(), c.data(), 225);
    EXPECT_NEAR(anti.correlation, -1.0, 1e-6);
    EXPECT_NEAR(anti.value, -3.0 / 57.0, 1e-9);  // atanh(max(R,0)) = 0
}

TEST(SpinSimilarity, MoreOverlapWinsAtEqualCorrelation) {
    // Same correlation pattern over 12 and over 48 bins: the penalty
    // lambda/(N-3) prefers the larger overlap.
    auto make = [](int n, std::vector<float>& x, std::vector<float>& y) {
        x.assign(225, 0.0f);
        y.assign(225, 0.0f);
        for (int k = 0; k < n; ++k) {
            x[std::size_t(k)] = float(1 + k % 4);
            y[std::size_t(k)] = float(1 + k % 4) + (k % 3 == 0 ? 1.0f : 0.0f);
        }
    };
    std::vector<float> a, b, c, d;
    make(12, a, b);
    make(48, c, d);
    const auto small = spin_similarity(a.data(), b.data(), 225);
    const auto large = spin_similarity(c.data(), d.data(), 225);
    ASSERT_NEAR(small.correlation, large.correlation, 0.05);
    EXPECT_GT(large.value, small.value + 0.2);
}

TEST(SpinSimilarity, MatrixEqualsPairwiseOnAnyThreadCount) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const int w = 15, K = w * w;
    SpinStack A(37, K), B(71, K);
    for (SpinStack* s : {&A, &B})
        for (Eigen::Index i = 0; i < s->rows(); ++i)
            for (int k = 0; k < K; ++k) {
                const float x = u(rng);
                (*s)(i, k) =
                    x < 0.55f ? 0.0f : 10.0f * x;  // sparse, like scans
            }
    const SimilarityMatrix C1 = similarity_matrix(A, B, {}, 1);
    const SimilarityMatrix C2 = similarity_matrix(A, B, {}, 2);
    const SimilarityMatrix C0 = similarity_matrix(A, B, {}, 0);
    ASSERT_EQ(C1.rows(), 37);
    ASSERT_EQ(C1.cols(), 71);
    int finite = 0;
    for (int i = 0; i < 37; ++i)
        for (int j = 0; j < 71; ++j) {
            const double ref =
                spin_similarity(A.row(i).data(), B.row(j).data(), K).value;
            EXPECT_EQ(C1(i, j), C2(i, j));
            EXPECT_EQ(C1(i, j), C0(i, j));
            if (std::isfinite(ref)) {
                ++finite;
                EXPECT_NEAR(C1(i, j), ref, 1e-4 * std::max(1.0, std::abs(ref)));
            } else {
                EXPECT_FALSE(std::isfinite(C1(i, j)));
            }
        }
    EXPECT_GT(finite, 37 * 71 / 2);
    SpinStack narrow(3, 100);
    narrow.setOnes();
    EXPECT_THROW(similarity_matrix(A, narrow), InputError);
}

TEST(SimilarityOutliers, PicksTheUpperExtremes) {
    std::vector<float> v;
    for (int i = 0; i < 1000; ++i) v.push_back(float(i % 10) * 0.1f);  // 0..0.9
    v.push_back(-std::numeric_limits<float>::infinity());
    v.push_back(5.0f);  // far above: fourths 0.2 / 0.7, spread 0.5, cut 2.2
    v.push_back(2.0f);  // below the cut
    v.push_back(3.0f);
    CorrespondenceParams p;
    const auto o = similarity_outliers(v, p);
    ASSERT_EQ(o.size(), 2u);
    EXPECT_EQ(o[0], 1001);  // most similar first
    EXPECT_EQ(o[1], 1003);
    p.max_per_scene_point = 1;
    EXPECT_EQ(similarity_outliers(v, p).size(), 1u);
}

TEST(GeometricConsistency, RigidMotionKeepsSpinMapCoordinates) {
    OrientedPoints model, scene;
    model.points.resize(2, 3);
    model.normals.resize(2, 3);
    model.points << 0, 0, 0, 0.3, 0.1, 0.2;
    model.normals << 0, 0, 1, 1, 0, 0;
    const Eigen::Isometry3d T =
        Eigen::Translation3d(1, 2, 3) *
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
    scene.points = (model.points * T.linear().transpose()).rowwise() +
                   T.translation().transpose();
    scene.normals = model.normals * T.linear().transpose();
    double L = 0;
    EXPECT_NEAR(consistency_distance(scene, 0, 1, model, 0, 1, &L), 0.0, 1e-12);
    EXPECT_GT(L, 0.2);
    // Move scene point 0 by 0.2 m along the normal of point 1: its spin-map
    // height in basis 1 changes by 0.2 m, alpha stays.
    const Eigen::Vector2d before = spin_map(scene.points.row(1).transpose(),
                                            scene.normals.row(1).transpose(),
                                            scene.points.row(0).transpose());
    scene.points.row(0) += 0.2 * scene.normals.row(1);
    const Eigen::Vector2d after = spin_map(scene.points.row(1).transpose(),
                                           scene.normals.row(1).transpose(),
                                           scene.points.row(0).transpose());
    EXPECT_NEAR(after.x(), before.x(), 1e-12);
    EXPECT_NEAR(after.y(), before.y() + 0.2, 1e-12);
    EXPECT_NEAR(consistency_distance(scene, 0, 1, model, 0, 1),
                0.2 / (0.5 * (before.norm() + after.norm())), 1e-12);
    EXPECT_GT(consistency_distance(scene, 0, 1, model, 0, 1), 0.25);
    const Eigen::Vector2d s = spin_map({0, 0, 0}, {0, 0, 1}, {3, 4, 2});
    EXPECT_DOUBLE_EQ(s.x(), 5.0);
    EXPECT_DOUBLE_EQ(s.y(), 2.0);
}

TEST(KdTree, MatchesBruteForce) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Points3 P(2000, 3);
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        P.row(i) << u(rng), u(rng), u(rng);
    const KdTree tree(P);
    EXPECT_EQ(tree.size(), 2000);
    for (int q = 0; q < 200; ++q) {
        const Eigen::Vector3d x(u(rng), u(rng), u(rng));
        std::vector<std::pair<double, Eigen::Index>> all;
        for (Eigen::Index i = 0; i < P.rows(); ++i)
            all.push_back({(P.row(i).transpose() - x).squaredNorm(), i});
        std::sort(all.begin(), all.end());
        const Neighbor nb = tree.nearest(x);
        EXPECT_EQ(nb.index, all[0].second);
        EXPECT_NEAR(nb.distance2, all[0].first, 1e-12);
        const auto k5 = tree.knn(x, 5);
        ASSERT_EQ(k5.size(), 5u);
        for (int k = 0; k < 5; ++k)
            EXPECT_EQ(k5[std::size_t(k)].index, all[std::size_t(k)].second);
        const double r = 0.2;
        const auto in = tree.radius(x, r);
        std::size_t expect = 0;
        while (expect < all.size() && all[expect].first <= r * r) ++expect;
        EXPECT_EQ(in.size(), expect);
        // Bounded: the nearest point when it is within the radius, else none.
        for (const double rr : {0.02, 0.05, 0.1, 1.0}) {
            const Neighbor w = tree.nearest_within(x, rr);
            if (all[0].first <= rr * rr) {
                EXPECT_EQ(w.index, all[0].second) << rr;
                // Exactly what nearest() gives, to the bit.
                EXPECT_EQ(w.index, nb.index);
                EXPECT_EQ(w.distance2, nb.distance2);
            } else {
                EXPECT_EQ(w.index, -1) << rr;
            }
        }
    }
    // Inclusive at the radius, as radius() is; none for a query beyond it or
    // a radius that is negative or not a number.
    {
        Points3 two(2, 3);
        two << 0, 0, 0, 0.5, 0, 0;
        const KdTree t2(two);
        const Eigen::Vector3d q(0.5, 0.3, 0);
        EXPECT_EQ(t2.nearest_within(q, 0.3).index, 1);
        EXPECT_EQ(t2.nearest_within(q, std::nextafter(0.3, 0.0)).index, -1);
        EXPECT_EQ(t2.nearest_within(q, -1.0).index, -1);
        EXPECT_EQ(t2.nearest_within(q, std::numeric_limits<double>::quiet_NaN())
                      .index,
                  -1);
        EXPECT_EQ(KdTree(Points3(0, 3)).nearest_within(q, 1.0).index, -1);
    }
    // The radius is inclusive (FLANN's own test is strict): a query on a
    // point finds it with radius 0, and a point exactly at r is found.
    const auto self = tree.radius(P.row(7).transpose(), 0.0);
    ASSERT_EQ(self.size(), 1u);
    EXPECT_EQ(self[0].index, 7);
    Points3 two(2, 3);
    two << 0, 0, 0, 0.5, 0, 0;
    EXPECT_EQ(KdTree(two).radius({0, 0, 0}, 0.5).size(), 2u);
    EXPECT_EQ(KdTree(Points3(0, 3)).nearest({0, 0, 0}).index, -1);
    Points3 bad = P.topRows(3);
    bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(KdTree{bad}, InputError);
}

TEST(RigidTransform, RecoversAKnownPoseAndRefusesCollinearPoints) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    Points3 from(50, 3);
    for (Eigen::Index i = 0; i < from.rows(); ++i)
        from.row(i) << u(rng), u(rng), u(rng);
    const Eigen::Isometry3d T =
        Eigen::Translation3d(0.3, -1.2, 2.0) *
        Eigen::AngleAxisd(2.5, Eigen::Vector3d(-1, 0.5, 2).normalized());
    const Points3 to =
        (from * T.linear().transpose()).rowwise() + T.translation().transpose();
    const auto X = rigid_transform(from, to);
    ASSERT_TRUE(X.has_value());
    EXPECT_LT((X->matrix() - T.matrix()).norm(), 1e-9);
    EXPECT_NEAR(X->linear().determinant(), 1.0, 1e-12);
    Points3 line(5, 3);
    for (int i = 0; i < 5; ++i) line.row(i) << i, 2 * i, 3 * i;
    EXPECT_FALSE(rigid_transform(line, line).has_value());
    EXPECT_FALSE(rigid_transform(from.topRows(2), to.topRows(2)).has_value());
    EXPECT_THROW(rigid_transform(from, to.topRows(10)), InputError);
    // Point-to-plane: a small motion is undone in one step to first order.
    Normals3 n(50, 3);
    for (Eigen::Index i = 0; i < 50; ++i)
        n.row(i) = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Isometry3d small =
        Eigen::Translation3d(0.002, -0.001, 0.003) *
        Eigen::AngleAxisd(0.01, Eigen::Vector3d(0, 1, 1).normalized());
    const Points3 moved = (from * small.linear().transpose()).rowwise() +
                          small.translation().transpose();
    const auto D = point_to_plane_step(from, moved, n);
    ASSERT_TRUE(D.has_value());
    EXPECT_LT((D->matrix() - small.matrix()).norm(), 1e-3);
}

}  // namespace
}  // namespace artisan
