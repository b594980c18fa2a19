// Pose graph: starting poses from a spanning tree, then the loop closed.
#include "artisan/registration/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "artisan/core/error.h"

namespace {

using namespace artisan;

/// Views on a circle around the origin, each looking at it: view k's pose
/// into view 0's frame.
std::vector<Eigen::Isometry3d> ring(int n) {
    std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        const double a = 2 * std::numbers::pi * k / n;
        world[std::size_t(k)] = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                                Eigen::Translation3d(1.0, 0.0, 0.2);
    }
    std::vector<Eigen::Isometry3d> to0;
    for (const auto& w : world) to0.push_back(world[0].inverse() * w);
    return to0;
}

Eigen::Isometry3d noise(std::mt19937& rng, double rad, double m) {
    std::normal_distribution<double> g(0, 1);
    const Eigen::Vector3d w(rad * g(rng), rad * g(rng), rad * g(rng));
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(m * g(rng), m * g(rng), m * g(rng));
    return T;
}

double rot_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 /
           std::numbers::pi;
}

TEST(PoseGraph, ExactPairsGiveTheTruePoses) {
    const auto truth = ring(5);
    std::vector<PoseGraphEdge> edges;
    for (int k = 0; k < 5; ++k) {
        const int j = (k + 1) % 5;
        edges.push_back({.a = k, .b = j, .b_to_a = truth[std::size_t(k)].inverse() * truth[std::size_t(j)]});
    }
    const auto start = spanning_tree_poses(5, edges);
    std::vector<Eigen::Isometry3d> init;
    for (const auto& x : start) {
        ASSERT_TRUE(x.has_value());
        init.push_back(*x);
    }
    const PoseGraphResult r = optimize_pose_graph(5, edges, init);
    for (int k = 0; k < 5; ++k) {
        EXPECT_LT(rot_deg(r.to_first[std::size_t(k)], truth[std::size_t(k)]), 1e-6);
        EXPECT_LT((r.to_first[std::size_t(k)].translation() - truth[std::size_t(k)].translation()).norm(), 1e-9);
    }
    EXPECT_LT(r.cost_after, 1e-12);
}

TEST(PoseGraph, ClosingTheLoopSpreadsTheDrift) {
    // Twelve views around; each pair of neighbours measured with 0.3 degrees
    // and 1 mm of noise; the spanning tree accumulates it, the graph does not.
    const int n = 12;
    const auto truth = ring(n);
    std::mt19937 rng(7);
    std::vector<PoseGraphEdge> edges;
    for (int k = 0; k < n; ++k)
        for (int step : {1, 2}) {
            const int j = (k + step) % n;
            edges.push_back({.a = k,
                             .b = j,
                             .b_to_a = truth[std::size_t(k)].inverse() * truth[std::size_t(j)] *
                                       noise(rng, 0.3 * std::numbers::pi / 180, 1e-3),
                             .sigma_m = 1e-3,
                             .sigma_rad = 0.3 * std::numbers::pi / 180});
        }
    const auto start = spanning_tree_poses(n, edges);
    std::vector<Eigen::Isometry3d> init;
    double tree_worst = 0;
    for (int k = 0; k < n; ++k) {
        init.push_back(*start[std::size_t(k)]);
        tree_worst = std::max(tree_worst, (init.back().translation() - truth[std::size_t(k)].translation()).norm());
    }
    const PoseGraphResult r = optimize_pose_graph(n, edges, init);
    double worst = 0, worst_deg = 0;
    for (int k = 0; k < n; ++k) {
        worst = std::max(worst, (r.to_first[std::size_t(k)].translation() - truth[std::size_t(k)].translation()).norm());
        worst_deg = std::max(worst_deg, rot_deg(r.to_first[std::size_t(k)], truth[std::size_t(k)]));
    }
    EXPECT_LT(r.cost_after, r.cost_before);
    // With this seed: 29 mm worst after the tree, 16 mm after the graph.
    EXPECT_LT(worst, 0.7 * tree_worst) << "tree " << tree_worst << ", graph " << worst;
    EXPECT_LT(worst_deg, 1.0);
    ASSERT_EQ(r.edge_rotation_deg.size(), edges.size());
    // Every pair ends within 4 sigma of its measurement.
    for (double d : r.edge_rotation_deg) EXPECT_LT(d, 4 * 0.3 * std::sqrt(3.0));
}

TEST(PoseGraph, AnInformationMatrixWeighsEachMotionApart) {
    // Two measurements of view 1, disagreeing along x: one knows x well
    // (a wall across x), the other does not (a floor, free along x). The
    // result follows the first along x and both elsewhere.
    const Eigen::Isometry3d truth(Eigen::Translation3d(0.5, 0.0, 0.0));
    Eigen::Isometry3d wrong = truth;
    wrong.translation().x() += 0.05;
    Eigen::Matrix<double, 6, 6> strong = Eigen::Matrix<double, 6, 6>::Identity() * 1e6;
    Eigen::Matrix<double, 6, 6> weak_x = strong;
    weak_x(3, 3) = 1.0;  // translation along x
    const std::vector<PoseGraphEdge> edges = {
        {.a = 0, .b = 1, .b_to_a = truth, .information = strong},
        {.a = 0, .b = 1, .b_to_a = wrong, .information = weak_x}};
    const PoseGraphResult r = optimize_pose_graph(
        2, edges, {Eigen::Isometry3d::Identity(), wrong});
    EXPECT_NEAR(r.to_first[1].translation().x(), 0.5, 1e-4);
    // With equal scalar sigmas instead, it lands half-way.
    const PoseGraphResult h = optimize_pose_graph(
        2, {{.a = 0, .b = 1, .b_to_a = truth}, {.a = 0, .b = 1, .b_to_a = wrong}},
        {Eigen::Isometry3d::Identity(), wrong});
    EXPECT_NEAR(h.to_first[1].translation().x(), 0.525, 1e-4);
}

TEST(PoseGraph, UnreachedViewsAndBadEdgesAreNamed) {
    const std::vector<PoseGraphEdge> edges = {{.a = 0, .b = 1}};
    const auto x = spanning_tree_poses(3, edges);
    EXPECT_TRUE(x[1].has_value());
    EXPECT_FALSE(x[2].has_value());
    EXPECT_THROW(spanning_tree_poses(2, {{.a = 0, .b = 2}}), InputError);
    EXPECT_THROW(optimize_pose_graph(2, {{.a = 0, .b = 1, .sigma_m = 0}},
                                     {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()}),
                 InputError);
    EXPECT_THROW(optimize_pose_graph(2, edges, {Eigen::Isometry3d::Identity()}), InputError);
}

}  // namespace

namespace {

/// The exact edges of a ring of `n` views (each with its next) plus chords
/// k -> k + 2, and a check per edge at 2 degrees and 3 mm at the origin.
struct Ring {
    std::vector<Eigen::Isometry3d> truth;
    std::vector<PoseGraphEdge> edges;
    std::vector<EdgeCheck> checks;
};

Ring ring_with_chords(int n) {
    Ring r;
    r.truth = ring(n);
    for (int k = 0; k < n; ++k)
        for (int step : {1, 2}) {
            const int a = k, b = (k + step) % n;
            r.edges.push_back({.a = a, .b = b,
                               .b_to_a = r.truth[std::size_t(a)].inverse() * r.truth[std::size_t(b)],
                               .sigma_m = 1e-3, .sigma_rad = 1e-3});
            r.checks.push_back({});
        }
    return r;
}

}  // namespace

TEST(ConsistentPoseGraph, ADisagreeingEdgeIsDroppedAndThePosesComeBack) {
    Ring r = ring_with_chords(6);
    // Edge 4 (view 2 -> 3) measured turned by 30 degrees: a wrong match the
    // loops through the chords contradict. (The first solve spreads its
    // error so that chord 3 -> 5 looks worst and is dropped first; it is
    // restored once edge 4 is gone.)
    r.edges[4].b_to_a = r.edges[4].b_to_a * Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitY());
    ASSERT_EQ(r.edges[4].a, 2);
    ASSERT_EQ(r.edges[4].b, 3);
    const ConsistentPoseGraph g = solve_consistent_pose_graph(6, r.edges, r.checks);
    ASSERT_EQ(g.dropped.size(), 1u);
    EXPECT_EQ(g.dropped[0], 4);
    EXPECT_TRUE(g.unlinked.empty());
    ASSERT_EQ(g.to_first.size(), 6u);
    for (int k = 0; k < 6; ++k) {
        EXPECT_LT(rot_deg(g.to_first[std::size_t(k)], r.truth[std::size_t(k)]), 1e-6) << k;
        EXPECT_LT((g.to_first[std::size_t(k)].translation() - r.truth[std::size_t(k)].translation()).norm(),
                  1e-9)
            << k;
    }
    // The dropped edge's figures say by how much it disagreed.
    EXPECT_GT(g.rotation_deg[4], 10.0);
    for (std::size_t e = 0; e < r.edges.size(); ++e)
        if (e != 4) {
            EXPECT_LT(g.rotation_deg[e], 1e-6) << e;
        }
}

TEST(ConsistentPoseGraph, AgreeingEdgesAreAllKept) {
    Ring r = ring_with_chords(5);
    std::mt19937 rng(3);
    for (auto& e : r.edges) e.b_to_a = e.b_to_a * noise(rng, 1e-3, 1e-4);  // within the checks
    const ConsistentPoseGraph g = solve_consistent_pose_graph(5, r.edges, r.checks);
    EXPECT_TRUE(g.dropped.empty());
    EXPECT_TRUE(g.unlinked.empty());
    for (int k = 0; k < 5; ++k)
        EXPECT_LT(rot_deg(g.to_first[std::size_t(k)], r.truth[std::size_t(k)]), 0.2) << k;
}

TEST(ConsistentPoseGraph, AWrongLoopEdgeGoesAndAViewWithNoPathIsNamed) {
    // Views 0, 1, 2 in a loop; view 3 hangs on view 2 by one edge. The loop's
    // edge 1 -> 2 is wrong: it is dropped, and views 2 and 3 keep their path
    // through 0 -> 2.
    const std::vector<Eigen::Isometry3d> t = ring(4);
    auto edge = [&](int a, int b) {
        return PoseGraphEdge{.a = a, .b = b,
                             .b_to_a = t[std::size_t(a)].inverse() * t[std::size_t(b)],
                             .sigma_m = 1e-3, .sigma_rad = 1e-3};
    };
    std::vector<PoseGraphEdge> edges = {edge(0, 1), edge(1, 2), edge(0, 2), edge(2, 3)};
    edges[1].b_to_a = edges[1].b_to_a * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    const std::vector<EdgeCheck> checks(edges.size());
    const ConsistentPoseGraph ok = solve_consistent_pose_graph(4, edges, checks);
    ASSERT_EQ(ok.dropped.size(), 1u);
    EXPECT_EQ(ok.dropped[0], 1);
    EXPECT_TRUE(ok.unlinked.empty());
    // With edges 0 -> 1 and 2 -> 3 only, views 2 and 3 have no path to 0:
    // they are named, and no poses are given. (Dropping never cuts a view
    // off: only an edge on a loop can disagree with the poses.)
    const std::vector<PoseGraphEdge> two = {edge(0, 1), edge(2, 3)};
    const ConsistentPoseGraph cut = solve_consistent_pose_graph(4, two, std::vector<EdgeCheck>(2));
    EXPECT_EQ(cut.unlinked, (std::vector<int>{2, 3}));
    EXPECT_TRUE(cut.to_first.empty());
    EXPECT_THROW(solve_consistent_pose_graph(4, two, std::vector<EdgeCheck>(1)), InputError);
}
