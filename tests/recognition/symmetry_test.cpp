// Near-symmetries (pose/near_symmetries.h), the detailed-surface fit that
// tells a pose from its turns (pose/surface_fit.h), surface sampling
// (mesh/sample_surface.h) and grouping along rings for models with a symmetry
// of revolution (match/ring_correspondences.h, pose/hypothesize_ring_poses.h,
// the seed order of pose/hypothesize_poses.h, pose/screen_pose.h), on shapes
// built in code.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/match/ring_correspondences.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/sample_surface.h"
#include "artisan/mesh/thinnest_spread.h"
#include "artisan/pose/hypothesize_poses.h"
#include "artisan/pose/hypothesize_ring_poses.h"
#include "artisan/pose/near_symmetries.h"
#include "artisan/pose/flat_continuation.h"
#include "artisan/pose/screen_pose.h"
#include "artisan/pose/surface_fit.h"
#include "artisan/search/kd_tree.h"
#include "fixtures/shapes.h"

namespace artisan {
namespace {

using fixtures::angle_deg;

// Appends mesh b's triangles to soup a (vertices offset).
void append(Points3& V, Faces3& F, const Mesh& b) {
    const Points3 bv = mesh_vertices(b);
    const Faces3 bf = mesh_faces(b);
    const Eigen::Index v0 = V.rows(), f0 = F.rows();
    V.conservativeResize(v0 + bv.rows(), 3);
    V.bottomRows(bv.rows()) = bv;
    F.conservativeResize(f0 + bf.rows(), 3);
    F.bottomRows(bf.rows()) = bf.array() + int(v0);
}

// A 0.3 x 0.2 x 0.1 m box with a 0.04 x 0.04 x 0.02 m block on its top face,
// off its centre: the half turn about x maps the box onto itself and moves
// the block to the opposite face.
void box_with_block(Points3& V, Faces3& F) {
    append(V, F, fixtures::box({0.3, 0.2, 0.1}, 6));
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
    at.translation() = Eigen::Vector3d(0.1, 0.05, 0.06);
    append(V, F,
           fixtures::transformed(fixtures::box({0.04, 0.04, 0.02}, 2), at));
}

TEST(SampleSurface, UniformOverTheAreaOnTheSurfaceAndSeeded) {
    const Mesh plane = fixtures::plane(1.0, 10);
    const Points3 V = mesh_vertices(plane);
    const Faces3 F = mesh_faces(plane);
    const Points3 S = sample_surface(V, F, 0.02, 7);
    // 1 m^2 / (0.02 m)^2 = 2500 expected; Poisson spread is about 50.
    EXPECT_NEAR(double(S.rows()), 2500.0, 200.0);
    EXPECT_LT(S.col(2).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE(S.col(0).cwiseAbs().maxCoeff(), 0.5 + 1e-12);
    // Each quarter of the plane holds about a quarter of the points.
    const auto quarter = (S.col(0).array() > 0 && S.col(1).array() > 0).count();
    EXPECT_NEAR(double(quarter) / double(S.rows()), 0.25, 0.04);
    EXPECT_TRUE(S.isApprox(sample_surface(V, F, 0.02, 7)));
    EXPECT_FALSE(S.rows() == sample_surface(V, F, 0.02, 8).rows() &&
                 S.isApprox(sample_surface(V, F, 0.02, 8)));
    EXPECT_THROW(sample_surface(V, F, 0.0), InputError);
    Faces3 bad = F;
    bad(0, 0) = int(V.rows());
    EXPECT_THROW(sample_surface(V, bad, 0.02), InputError);
}

TEST(NearSymmetries, BoxHasItsHalfTurnsTorusEveryTurn) {
    // A 0.1 x 0.2 x 0.3 m box: the half turns about its three axes map it
    // onto itself, quarter turns do not.
    const Mesh box = fixtures::box({0.1, 0.2, 0.3}, 6);
    const Points3 S =
        sample_surface(mesh_vertices(box), mesh_faces(box), 0.004);
    const KdTree tree(S);
    const auto sym = near_symmetries(S, tree, 0.0167);
    // (Turns within two steps of the half turn move points by less than the
    // tolerance, half a resolution, and pass too.)
    int half_turns = 0;
    for (const auto& s : sym) {
        EXPECT_NEAR(s.angle_deg, 180.0, 6.0 + 1e-9) << "turn " << s.angle_deg;
        half_turns += std::abs(s.angle_deg - 180.0) < 1e-9;
    }
    EXPECT_EQ(half_turns, 3);
    EXPECT_LE(sym.size(), 15u);
    // The exact half turns land every sample.
    for (const auto& s : sym)
        EXPECT_TRUE(std::abs(s.angle_deg - 180.0) > 1e-9 || s.exact)
            << "the half turn about (" << s.axis.transpose() << ")";
    // A torus about z: every turn tried about z passes, none about the
    // others but the half turns (which flip it onto itself).
    const Mesh torus = fixtures::torus(0.1, 0.03, 48, 16);
    const Points3 T =
        sample_surface(mesh_vertices(torus), mesh_faces(torus), 0.003);
    const KdTree ttree(T);
    int about_z = 0;
    for (const auto& s : near_symmetries(T, ttree, 0.013)) {
        if (angle_deg(s.axis, Eigen::Vector3d::UnitZ()) < 1 ||
            angle_deg(s.axis, -Eigen::Vector3d::UnitZ()) < 1)
            ++about_z;
        else
            EXPECT_NEAR(s.angle_deg, 180.0, 6.0 + 1e-9);
    }
    // Turns of 3 degrees, 12 to 348: 113 tried, and (nearly) all pass.
    EXPECT_GE(about_z, 108);
    EXPECT_THROW(near_symmetries(Points3(2, 3), tree, 0.01), InputError);
    EXPECT_THROW(near_symmetries(S, tree, 0.0), InputError);
}

TEST(SurfaceFit, TheDetailedSurfaceTellsAPoseFromItsHalfTurn) {
    // A box with a small block on one face: the half turn about x maps the
    // box onto itself and moves the block to the opposite face.
    Points3 V(0, 3);
    Faces3 F(0, 3);
    box_with_block(V, F);
    const Points3 S = sample_surface(V, F, 0.003);
    const KdTree surface(S);
    const auto sym = near_symmetries(S, surface, 0.0167);
    ASSERT_FALSE(sym.empty());
    // The scene: the shape under a random pose, sampled on its own.
    const Eigen::Isometry3d truth = fixtures::random_pose(3, 1.0);
    const Points3 scene_model = sample_surface(V, F, 0.008, 11);
    const Points3 scene = (scene_model * truth.linear().transpose()).rowwise() +
                          truth.translation().transpose();
    std::vector<int> all(static_cast<std::size_t>(scene.rows()));
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
    // From the truth no turn fits better; from each turn, a turn back wins
    // and gives the truth to within one step (3 degrees): the turns are
    // about the centroid, which the block moves off the box's axes, so a
    // neighbour of the exact turn back can fit as well.
    const SymmetricTurn stay =
        best_symmetric_turn(surface, scene, all, truth, sym, 0.004);
    EXPECT_EQ(stay.symmetry, -1);
    for (const auto& s : sym) {
        const Eigen::Isometry3d wrong = truth * s.transform;
        const SymmetricTurn back =
            best_symmetric_turn(surface, scene, all, wrong, sym, 0.004);
        ASSERT_GE(back.symmetry, 0) << "from the turn by " << s.angle_deg;
        EXPECT_GT(back.fit, 1.02 * back.fit_of_pose);
        EXPECT_GE(back.z, 3.0);
        const Eigen::Isometry3d d = truth.inverse() * back.model_to_scene;
        EXPECT_LT(d.translation().norm(), 0.005);
        EXPECT_LT(Eigen::AngleAxisd(d.linear()).angle(), 3.01 * M_PI / 180);
    }
}

// A box with a block on one face, seen whole: among poses of it found in
// other ways, the one the detailed surface fits best wins, not the first
// unless it is the best, and min_z keeps the first against a small gain.
TEST(SurfaceFit, TheBestFittingPoseOfAnObjectWins) {
    Points3 V(0, 3);
    Faces3 F(0, 3);
    box_with_block(V, F);
    const KdTree surface(sample_surface(V, F, 0.003));
    const Eigen::Isometry3d truth = fixtures::random_pose(9, 1.0);
    const Points3 scene =
        (sample_surface(V, F, 0.008, 11) * truth.linear().transpose())
            .rowwise() +
        truth.translation().transpose();
    std::vector<int> all(static_cast<std::size_t>(scene.rows()));
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
    // The half turn about x (the block on the far face), and the truth
    // turned by 4 degrees about y and moved by 3 mm.
    const Eigen::Isometry3d flipped =
        truth *
        Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    Eigen::Isometry3d off =
        truth * Eigen::Isometry3d(Eigen::AngleAxisd(4 * M_PI / 180,
                                                    Eigen::Vector3d::UnitY()));
    off.translation() += Eigen::Vector3d(0.003, 0, 0);
    const PoseChoice c = best_fitting_pose(
        surface, scene, all, {flipped, off, truth}, 0.004, 100000, 0.0);
    EXPECT_EQ(c.index, 2);
    ASSERT_EQ(c.fits.size(), 3u);
    // The flip moves the block alone (a small part of the surface); the
    // pose 4 degrees off misses most of it at a 4 mm tolerance.
    EXPECT_GT(c.fits[2], c.fits[0]);
    EXPECT_LT(c.fits[1], 0.6 * c.fits[2]);
    EXPECT_DOUBLE_EQ(c.fit, c.fits[2]);
    EXPECT_GE(c.z, 3.0);
    // It beats both others clearly; the flip kept by the bar below is beaten
    // by the truth; a single pose has no rival.
    EXPECT_GE(c.margin_z, 3.0);
    // The best of the others wins, not the last to beat the first: the
    // truth beats the flip, and so does the truth moved by 0.3 mm, but less.
    Eigen::Isometry3d near = truth;
    near.translation() += Eigen::Vector3d(0.0003, 0, 0);
    const PoseChoice order = best_fitting_pose(
        surface, scene, all, {flipped, truth, near}, 0.004, 100000, 0.0);
    EXPECT_EQ(order.index, 1);
    EXPECT_GT(order.fits[2], order.fits[0]);
    // The truth first: it stays. The flip first and the bar out of reach:
    // the flip stays.
    EXPECT_EQ(best_fitting_pose(surface, scene, all, {truth, flipped, off},
                                0.004, 100000, 0.0)
                  .index,
              0);
    const PoseChoice kept = best_fitting_pose(
        surface, scene, all, {flipped, truth}, 0.004, 100000, 1e9);
    EXPECT_EQ(kept.index, 0);
    EXPECT_DOUBLE_EQ(kept.z, 0.0);
    EXPECT_LE(kept.margin_z, -3.0);
    EXPECT_TRUE(std::isinf(
        best_fitting_pose(surface, scene, all, {truth}, 0.004, 100000, 0.0)
            .margin_z));
    // At most fit_points compared: the fits are over that many.
    const PoseChoice few =
        best_fitting_pose(surface, scene, all, {off, truth}, 0.004, 300, 0.0);
    EXPECT_EQ(few.index, 1);
    EXPECT_LE(few.fit, 300.0);
    EXPECT_THROW(best_fitting_pose(surface, scene, all, {}, 0.004, 100, 0.0),
                 InputError);
}

// A box with two blocks on its top face, at either end, and two on its
// bottom face, at either side: the half turn about z maps it onto itself
// (exact), the half turns about x and y move the blocks to where none are.
// With the blocks in the scene, the true pose beats those turns clearly
// (margin); with the blocks hidden, the turns cannot be told apart, and they
// are the pose's alternatives.
TEST(SurfaceFit, TheMarginSaysWhetherTheTurnsCanBeToldApart) {
    Points3 V(0, 3);
    Faces3 F(0, 3);
    append(V, F, fixtures::box({0.3, 0.2, 0.1}, 6));
    const Points3 box_only_v = V;
    const Faces3 box_only_f = F;
    for (const Eigen::Vector3d& c :
         {Eigen::Vector3d(0.1, 0, 0.06), Eigen::Vector3d(-0.1, 0, 0.06),
          Eigen::Vector3d(0, 0.05, -0.06), Eigen::Vector3d(0, -0.05, -0.06)}) {
        Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
        at.translation() = c;
        append(V, F,
               fixtures::transformed(fixtures::box({0.04, 0.04, 0.02}, 2), at));
    }
    const Points3 S = sample_surface(V, F, 0.003);
    const KdTree surface(S);
    const auto sym = near_symmetries(S, surface, 0.0167);
    int exact_half_turns = 0, other_half_turns = 0;
    for (const auto& s : sym) {
        if (std::abs(s.angle_deg - 180.0) > 1e-9) continue;
        const bool about_z = angle_deg(s.axis, Eigen::Vector3d::UnitZ()) < 1 ||
                             angle_deg(s.axis, -Eigen::Vector3d::UnitZ()) < 1;
        EXPECT_EQ(s.exact, about_z) << "axis " << s.axis.transpose();
        (about_z ? exact_half_turns : other_half_turns) += 1;
    }
    EXPECT_EQ(exact_half_turns, 1);
    ASSERT_EQ(other_half_turns, 2);
    const Eigen::Isometry3d truth = fixtures::random_pose(5, 1.0);
    auto posed = [&](const Points3& P) {
        return Points3((P * truth.linear().transpose()).rowwise() +
                       truth.translation().transpose());
    };
    auto all_of = [](const Points3& P) {
        std::vector<int> all(static_cast<std::size_t>(P.rows()));
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
        return all;
    };
    const Points3 seen = posed(sample_surface(V, F, 0.008, 11));
    const SymmetricTurn clear =
        best_symmetric_turn(surface, seen, all_of(seen), truth, sym, 0.004);
    EXPECT_EQ(clear.symmetry, -1);
    EXPECT_GE(clear.margin_z, 3.0);
    EXPECT_TRUE(clear.alternatives.empty());
    // The block hidden: the box alone is seen.
    const Points3 hidden =
        posed(sample_surface(box_only_v, box_only_f, 0.008, 11));
    const SymmetricTurn unclear =
        best_symmetric_turn(surface, hidden, all_of(hidden), truth, sym, 0.004);
    EXPECT_EQ(unclear.symmetry, -1);
    EXPECT_LT(unclear.margin_z, 2.0);
    EXPECT_GT(unclear.margin_z, -2.0);
    // The alternatives are the turns about x and y (those about z are the
    // exact half turn or within a step of it: the same pose).
    ASSERT_FALSE(unclear.alternatives.empty());
    for (const auto& a : unclear.alternatives) {
        const Eigen::AngleAxisd aa(a.linear());
        EXPECT_NEAR(aa.angle() * 180 / M_PI, 180.0, 3.0 + 1e-6);
        EXPECT_LT(std::abs(aa.axis().z()), 0.1) << aa.axis().transpose();
    }
    // With the best fit winning (min_z 0, the recognizer's default), the
    // winner beats every rival (margin >= 0), and the alternatives are still
    // the rivals it does not beat by alternative_z (2), not by min_z.
    SymmetricTurnParams best_fit;
    best_fit.min_z = 0;
    const SymmetricTurn tie = best_symmetric_turn(
        surface, hidden, all_of(hidden), truth, sym, 0.004, best_fit);
    EXPECT_GE(tie.margin_z, 0.0);
    EXPECT_LT(tie.margin_z, 2.0);
    EXPECT_FALSE(tie.alternatives.empty());
    best_fit.alternative_z = 0;
    EXPECT_TRUE(best_symmetric_turn(surface, hidden, all_of(hidden), truth, sym,
                                    0.004, best_fit)
                    .alternatives.empty());
    // Posed at a half turn about x with the blocks seen, a turn back wins:
    // it beats every rival clearly, and the pose as given is beaten.
    for (const auto& s : sym) {
        if (s.exact || std::abs(s.angle_deg - 180.0) > 1e-9) continue;
        const Eigen::Isometry3d wrong = truth * s.transform;
        const SymmetricTurn back =
            best_symmetric_turn(surface, seen, all_of(seen), wrong, sym, 0.004);
        ASSERT_GE(back.symmetry, 0);
        const Eigen::Isometry3d d = truth.inverse() * back.model_to_scene;
        EXPECT_LT(Eigen::AngleAxisd(d.linear()).angle(), 3.01 * M_PI / 180);
        EXPECT_GE(back.margin_z, 3.0);
        EXPECT_TRUE(back.alternatives.empty());
        EXPECT_LE(back.margin_z_of_pose, -3.0);
        EXPECT_FALSE(back.alternatives_of_pose.empty());
    }
    // Turns that are exact symmetries are the same pose, not rivals.
    auto exact = sym;
    for (auto& s : exact) s.exact = true;
    const SymmetricTurn same = best_symmetric_turn(
        surface, hidden, all_of(hidden), truth, exact, 0.004);
    EXPECT_TRUE(std::isinf(same.margin_z));
    EXPECT_TRUE(same.alternatives.empty());
    // Refuted turns (ruled out by other evidence) are not rivals: with the
    // turns about x and y refuted, the hidden blocks leave no alternative.
    std::vector<char> refute_xy(sym.size() + 1, 0);
    for (std::size_t k = 0; k < sym.size(); ++k) {
        const Eigen::Vector3d ax = sym[k].axis;
        refute_xy[k + 1] = std::abs(ax.z()) < 0.5;
    }
    const SymmetricTurn without_xy = best_symmetric_turn(
        surface, hidden, all_of(hidden), truth, sym, 0.004, {}, refute_xy);
    EXPECT_EQ(without_xy.symmetry, -1);
    EXPECT_TRUE(without_xy.alternatives.empty());
    EXPECT_TRUE(std::isinf(without_xy.margin_z));
    // A refuted pose gives way to the best turn left, even where the
    // surface cannot tell them apart (blocks hidden): posed at a half turn
    // about x, with the pose and every turn but the one back refuted.
    for (std::size_t k = 0; k < sym.size(); ++k) {
        if (sym[k].exact || std::abs(sym[k].angle_deg - 180.0) > 1e-9) continue;
        const Eigen::Isometry3d wrong = truth * sym[k].transform;
        std::vector<char> only_back(sym.size() + 1, 1);
        only_back[k + 1] = 0;
        const SymmetricTurn back = best_symmetric_turn(
            surface, hidden, all_of(hidden), wrong, sym, 0.004, {}, only_back);
        EXPECT_EQ(back.symmetry, int(k));
        const Eigen::Isometry3d d = truth.inverse() * back.model_to_scene;
        EXPECT_LT(Eigen::AngleAxisd(d.linear()).angle(), 1e-6);
        EXPECT_TRUE(back.alternatives.empty());
        // Without the flags, the pose as given stays (no turn beats it by
        // the z bar on the box alone).
        EXPECT_EQ(best_symmetric_turn(surface, hidden, all_of(hidden), wrong,
                                      sym, 0.004)
                      .symmetry,
                  -1);
    }
    // Everything refuted: the pose as given stays, with no rival.
    const Eigen::Isometry3d wrong = truth * sym[0].transform;
    const SymmetricTurn stays =
        best_symmetric_turn(surface, hidden, all_of(hidden), wrong, sym, 0.004,
                            {}, std::vector<char>(sym.size() + 1, 1));
    EXPECT_EQ(stays.symmetry, -1);
    EXPECT_TRUE(stays.model_to_scene.isApprox(wrong));
    EXPECT_TRUE(std::isinf(stays.margin_z));
    EXPECT_THROW(
        best_symmetric_turn(surface, hidden, all_of(hidden), truth, sym, 0.004,
                            {}, std::vector<char>(sym.size(), 0)),
        InputError);
}

TEST(SurfaceFit, RefutedTurnsNeedAClearlyBetterPoseThatIsNotTheSame) {
    // The pose, its exact half turn about z (the same shape) and a half
    // turn about x that is not exact.
    auto half_turn = [](const Eigen::Vector3d& axis, bool exact) {
        NearSymmetry s;
        s.transform = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, axis));
        s.axis = axis;
        s.centre = Eigen::Vector3d::Zero();
        s.angle_deg = 180;
        s.share = exact ? 1.0 : 0.95;
        s.exact = exact;
        return s;
    };
    const std::vector<NearSymmetry> sym{
        half_turn(Eigen::Vector3d::UnitZ(), true),
        half_turn(Eigen::Vector3d::UnitX(), false)};
    using V = std::vector<char>;
    // The exact twin conflicts less: the same pose, no refutation; the x
    // turn is refuted by both (0.05 > 2 * 0 + 0.004).
    EXPECT_EQ(refuted_turns({0.05, 0.0, 0.05}, sym, 10, 2, 0.004),
              (V{0, 0, 1}));
    // The x turn conflicts less: the pose and its twin are refuted.
    EXPECT_EQ(refuted_turns({0.05, 0.05, 0.0}, sym, 10, 2, 0.004),
              (V{1, 1, 0}));
    // Within the slack, or within the ratio, nothing is.
    EXPECT_EQ(refuted_turns({0.0035, 0.0035, 0.0}, sym, 10, 2, 0.004),
              (V{0, 0, 0}));
    EXPECT_EQ(refuted_turns({0.03, 0.03, 0.02}, sym, 10, 2, 0.004),
              (V{0, 0, 0}));
    // With the z turn not exact, it is a pose of its own.
    auto inexact = sym;
    inexact[0].exact = false;
    EXPECT_EQ(refuted_turns({0.05, 0.0, 0.05}, inexact, 10, 2, 0.004),
              (V{1, 0, 1}));
    EXPECT_THROW(refuted_turns({0.0, 0.0}, sym, 10, 2, 0.004), InputError);
}

// A torus (symmetric about z) posed at random, and each scene point's model
// point replaced by a random point of the same ring: what spin images give
// for a model of revolution.
struct RingScene {
    OrientedPoints model, scene;
    RevolutionAxis axis;
    Eigen::Isometry3d truth;
    std::vector<PointCorrespondence> list;
    static constexpr int n = 48, m = 16;
};

RingScene ring_scene(int wrong) {
    RingScene R;
    const Mesh torus = fixtures::torus(0.1, 0.03, R.n, R.m);
    R.model = make_oriented_points(torus);
    R.truth = fixtures::random_pose(5, 1.0);
    R.scene.points = (R.model.points * R.truth.linear().transpose()).rowwise() +
                     R.truth.translation().transpose();
    R.scene.normals = R.model.normals * R.truth.linear().transpose();
    std::mt19937_64 rng(9);
    std::uniform_int_distribution<int> major(0, R.n - 1), any(0, R.n * R.m - 1);
    // Torus vertex (i, j) is row i * m + j: ring j is j fixed.
    for (int s = 0; s < R.n * R.m; s += 7)
        R.list.push_back({s, 0, major(rng) * R.m + s % R.m, 1.0f});
    for (int k = 0; k < wrong; ++k)
        R.list.push_back({any(rng), 0, any(rng), 0.5f});
    return R;
}

TEST(RingConsistency, TrueCorrespondencesOnOtherAnglesOfTheirRingsAgree) {
    const RingScene R = ring_scene(0);
    const auto rings = ring_points(R.axis, R.model);
    auto consistency = [&](const PointCorrespondence& x,
                           const PointCorrespondence& y) {
        return ring_consistency(R.scene.points.row(x.scene).transpose(),
                                R.scene.normals.row(x.scene).transpose(),
                                R.scene.points.row(y.scene).transpose(),
                                R.scene.normals.row(y.scene).transpose(),
                                rings[std::size_t(x.model_point)],
                                rings[std::size_t(y.model_point)]);
    };
    int agree = 0, pairs = 0, plain = 0;
    for (std::size_t a = 0; a < R.list.size(); ++a)
        for (std::size_t b = a + 1; b < R.list.size(); ++b) {
            const auto &x = R.list[a], &y = R.list[b];
            const RingConsistency rc = consistency(x, y);
            ++pairs;
            agree += rc.distance < 0.05;
            plain += consistency_distance(R.scene, x.scene, y.scene, R.model,
                                          x.model_point, y.model_point) < 0.25;
        }
    // The turn found puts the second model point at the scene distance from
    // the first, and d_gc of the explicitly turned points is the one given.
    {
        const auto &x = R.list[0], &y = R.list[3];
        const RingConsistency rc = consistency(x, y);
        const Eigen::Isometry3d T = turn_about(R.axis, rc.turn_rad);
        const Eigen::Vector3d q1 =
            R.model.points.row(x.model_point).transpose();
        const Eigen::Vector3d q2 =
            T * R.model.points.row(y.model_point).transpose();
        EXPECT_NEAR(
            (q1 - q2).norm(),
            (R.scene.points.row(x.scene) - R.scene.points.row(y.scene)).norm(),
            1e-9);
        EXPECT_NEAR(
            consistency_distance(
                R.scene.points.row(x.scene).transpose(),
                R.scene.normals.row(x.scene).transpose(),
                R.scene.points.row(y.scene).transpose(),
                R.scene.normals.row(y.scene).transpose(), q1,
                R.model.normals.row(x.model_point).transpose(), q2,
                T.linear() * R.model.normals.row(y.model_point).transpose()),
            rc.distance, 1e-9);
        EXPECT_LT(rc.distance, 0.05);
    }
    // Turned along its ring, every pair agrees; without the turn few do.
    EXPECT_GT(agree, 0.99 * pairs);
    EXPECT_LT(plain, 0.3 * pairs);
    // A point of another ring (other height) does not agree.
    const auto& x = R.list[0];
    const int other = (x.model_point % R.m + R.m / 2) % R.m;
    const RingConsistency off = ring_consistency(
        R.scene.points.row(x.scene).transpose(),
        R.scene.normals.row(x.scene).transpose(),
        R.scene.points.row(R.list[5].scene).transpose(),
        R.scene.normals.row(R.list[5].scene).transpose(),
        rings[std::size_t(x.model_point)], rings[std::size_t(other)]);
    EXPECT_GT(off.distance, 0.25);
}

TEST(RingPoses, AxisAndCentreRecoveredFromRingCorrespondences) {
    // 110 true correspondences (each on a random angle of its ring) and 110
    // wrong ones.
    const RingScene R = ring_scene(110);
    const auto rings = ring_points(R.axis, R.model);
    const auto kept = filter_ring_correspondences(R.list, R.scene, rings, {});
    int true_kept = 0;
    for (const auto& c : kept) true_kept += c.similarity == 1.0f;
    // Every true one is kept (the ring test is looser than d_gc: one free
    // turn per pair lets many wrong ones through too; the triples sort them).
    EXPECT_EQ(true_kept, 110);
    const auto hyps = hypothesize_ring_poses(kept, R.scene, R.model, rings,
                                             R.axis, 0.012, 0.26, 1);
    ASSERT_FALSE(hyps.empty());
    const auto& h = hyps[0];
    // The pose is right up to a turn about the axis: the axis and the centre
    // land where the truth puts them.
    EXPECT_LT(angle_deg(h.model_to_scene.linear() * R.axis.axis,
                        R.truth.linear() * R.axis.axis),
              0.5);
    EXPECT_LT(
        (h.model_to_scene * R.axis.centre - R.truth * R.axis.centre).norm(),
        1e-3);
    EXPECT_GT(int(h.inliers.size()), 100);
    EXPECT_EQ(h.turned.rows(), Eigen::Index(h.inliers.size()));
    // Each true inlier's turned model point is the point of its ring that
    // the pose maps onto the scene point: within 2 mm (the inlier tolerance
    // is 24 mm; the few wrong inliers, which lie anywhere within it, move the
    // least-squares pose by well under 1 mm).
    int wrong_inliers = 0;
    for (std::size_t i = 0; i < h.inliers.size(); ++i) {
        const auto& c = kept[std::size_t(h.inliers[i])];
        if (c.similarity != 1.0f) {
            ++wrong_inliers;
            continue;
        }
        EXPECT_LT(
            (h.model_to_scene * h.turned.row(Eigen::Index(i)).transpose() -
             R.scene.points.row(c.scene).transpose())
                .norm(),
            0.002);
    }
    // Of the 110 wrong correspondences about 30 land within 24 mm of their
    // rings on this 30 mm tube (the ring test is loose); verification sorts
    // them out in the recognizer.
    EXPECT_LT(wrong_inliers, int(h.inliers.size()) / 3);
}

TEST(SeedOrder, SpreadTakesEveryScenePointsBestFirstThenTheSeconds) {
    // Scene point 0 has the five most similar correspondences; points 1 and 2
    // one each, less similar.
    std::vector<PointCorrespondence> list = {
        {0, 0, 10, 0.90f}, {1, 0, 11, 0.50f}, {0, 0, 12, 0.95f},
        {0, 0, 13, 0.92f}, {2, 0, 14, 0.60f}, {0, 0, 15, 0.91f},
        {0, 0, 16, 0.93f}};
    EXPECT_EQ(seed_order(list, false), (std::vector<int>{2, 6, 3, 5, 0, 4, 1}));
    // Each point's best (most similar first), then point 0's second, ...
    EXPECT_EQ(seed_order(list, true), (std::vector<int>{2, 4, 1, 6, 3, 5, 0}));
    EXPECT_TRUE(seed_order({}, true).empty());
}

TEST(ScreenPose, AFaceOnAPlaneIsFlatTheWholeBodyIsNot) {
    // A 0.2 x 0.2 x 0.1 m box, 8 x 8 quads a face: resolution 0.025 m or less.
    const OrientedPoints box =
        make_oriented_points(fixtures::box({0.2, 0.2, 0.1}, 8));
    const Eigen::Isometry3d at = fixtures::random_pose(3, 1.0);
    // Scene 1: the box itself, posed.
    OrientedPoints whole;
    whole.points = (box.points * at.linear().transpose()).rowwise() +
                   at.translation().transpose();
    whole.normals = box.normals * at.linear().transpose();
    const KdTree whole_tree(whole.points);
    const PoseScreen all = screen_pose(box, whole, whole_tree, at, 0.005, 45.0);
    EXPECT_EQ(all.matched, int(box.size()));
    // The thinnest spread of a box's surface along z (half height 0.05 m,
    // the top and bottom faces at +-0.05 hold a third of the vertices) is
    // well above 2 cm.
    EXPECT_GT(all.thickness_m, 0.02);
    // At most 96 vertices: every ceil(386 / 96) = 5th, 78 of them.
    ASSERT_EQ(box.size(), 386);
    const PoseScreen some =
        screen_pose(box, whole, whole_tree, at, 0.005, 45.0, 96);
    EXPECT_EQ(some.matched, 78);
    EXPECT_NEAR(some.thickness_m, all.thickness_m, 0.005);
    // Scene 2: a floor (z = 0, normal +z). The box sunk below it with its top
    // face (z = +0.05, normal +z) in the floor matches that face only: flat.
    const OrientedPoints floor = make_oriented_points(fixtures::plane(1.0, 80));
    const KdTree floor_tree(floor.points);
    const Eigen::Isometry3d sunk(Eigen::Translation3d(0.0, 0.0, -0.05));
    const PoseScreen face =
        screen_pose(box, floor, floor_tree, sunk, 0.005, 45.0);
    // The top face's 9 x 9 vertices at most; its 7 x 7 inner ones at least
    // (the rim's normals lean towards the sides).
    EXPECT_GE(face.matched, 49);
    EXPECT_LE(face.matched, 81);
    EXPECT_LT(face.thickness_m, 1e-9);
    // Standing on the floor instead, turned over so that the same face lies
    // on it facing down (against the floor's normal): nothing is matched.
    const Eigen::Isometry3d standing =
        Eigen::Translation3d(0.0, 0.0, 0.05) *
        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
    EXPECT_EQ(
        screen_pose(box, floor, floor_tree, standing, 0.005, 45.0).matched, 0);
}

TEST(PrincipalFrame, AGridHasNoSpreadAcrossItAndTheGridsSpreadAlongIt) {
    // 5 x 3 points in the plane z = 0.2, x in {0, 1, 2, 3, 4} cm, y in
    // {0, 1, 2} cm: spreads sqrt(2) cm along x, sqrt(2/3) cm along y, 0 along
    // z.
    Points3 X(15, 3);
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 3; ++j) X.row(3 * i + j) << 0.01 * i, 0.01 * j, 0.2;
    std::vector<int> all(15);
    for (int k = 0; k < 15; ++k) all[std::size_t(k)] = k;
    const PrincipalFrame f = principal_frame(X, all);
    EXPECT_NEAR((f.mean - Eigen::Vector3d(0.02, 0.01, 0.2)).norm(), 0, 1e-12);
    EXPECT_NEAR(f.spread(0), 0, 1e-9);
    EXPECT_NEAR(f.spread(1), 0.01 * std::sqrt(2.0 / 3.0), 1e-9);
    EXPECT_NEAR(f.spread(2), 0.01 * std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(std::abs(f.axes.col(0).z()), 1, 1e-9);
    EXPECT_NEAR(std::abs(f.axes.col(2).x()), 1, 1e-9);
    EXPECT_EQ(thinnest_spread(X, all), f.spread(0));
    // Two rows: no spread, the identity axes about their mean.
    const PrincipalFrame two = principal_frame(X, {0, 14});
    EXPECT_NEAR((two.mean - Eigen::Vector3d(0.02, 0.01, 0.2)).norm(), 0, 1e-12);
    EXPECT_EQ(two.spread, Eigen::Vector3d::Zero());
    EXPECT_EQ(thinnest_spread(X, {0, 14}), 0.0);
}

// `points` (and their normals) moved by T.
OrientedPoints moved(const OrientedPoints& points, const Eigen::Isometry3d& T) {
    OrientedPoints out;
    out.points = (points.points * T.linear().transpose()).rowwise() +
                 T.translation().transpose();
    out.normals = points.normals * T.linear().transpose();
    return out;
}

TEST(FlatContinuation, AFaceMatchedOnTheFloorGoesOnPastTheModel) {
    // The 0.2 x 0.2 x 0.1 m box (resolution 0.025 m), matched on its top
    // face (z = +0.05) alone.
    const OrientedPoints box =
        make_oriented_points(fixtures::box({0.2, 0.2, 0.1}, 8));
    const KdTree box_tree(box.points);
    std::vector<int> top;
    for (Eigen::Index v = 0; v < box.points.rows(); ++v)
        if (std::abs(box.points(v, 2) - 0.05) < 1e-9) top.push_back(int(v));
    ASSERT_EQ(top.size(), 81u);
    const Eigen::Vector3d centre = box.points.colwise().mean().transpose();
    // 1.5 half-diagonals (0.225 m) about the centre; plane within 0.0125 m,
    // surface within 0.0375 m (0.5 and 1.5 resolutions).
    const double radius = 1.5 * 0.5 * std::sqrt(0.2 * 0.2 + 0.2 * 0.2 + 0.01);
    auto share = [&](const OrientedPoints& scene, const Eigen::Isometry3d& pose,
                     const std::vector<int>& matched, double normal_deg = 30) {
        const KdTree tree(scene.points);
        return flat_continuation(box.points, matched, box_tree, scene, tree,
                                 pose, centre,
                                 {.radius_m = radius,
                                  .plane_tolerance_m = 0.0125,
                                  .normal_deg = normal_deg,
                                  .surface_distance_m = 0.0375});
    };
    // The floor z = 0 (1 m square, 1/80 m grid) with the box sunk below it,
    // top face in the floor: inside the sphere the floor is a disc of radius
    // sqrt(0.225^2 - 0.05^2) = 0.219 m (0.151 m^2), of which the face with
    // its 0.0375 m band covers 0.275^2 = 0.076 m^2 (less at the corners):
    // about half is off the model.
    const OrientedPoints floor = make_oriented_points(fixtures::plane(1.0, 80));
    const Eigen::Isometry3d sunk(Eigen::Translation3d(0.0, 0.0, -0.05));
    const FlatContinuation on_floor = share(floor, sunk, top);
    EXPECT_GT(on_floor.on_model, 300);
    EXPECT_GT(on_floor.share(), 0.45);
    EXPECT_LT(on_floor.share(), 0.65);
    // The face has no hole: the floor past its rim is not enclosed by it.
    EXPECT_EQ(on_floor.enclosed, 0);
    // The box standing 0.35 m above that floor, seen whole, under a random
    // turn of the whole scene: the top face's plane holds only the box's own
    // points (the floor is 0.4 m from it), all on the model: the face's
    // inner 7 x 7 vertices at least (the rim's normals lean towards the
    // sides).
    const Eigen::Isometry3d at = fixtures::random_pose(5, 1.0);
    const Eigen::Isometry3d raised(Eigen::Translation3d(0.0, 0.0, 0.35));
    OrientedPoints both;
    both.points.resize(floor.size() + box.size(), 3);
    both.normals.resize(floor.size() + box.size(), 3);
    both.points << floor.points,
        (box.points.rowwise() + Eigen::RowVector3d(0, 0, 0.35));
    both.normals << floor.normals, box.normals;
    const FlatContinuation alone = share(moved(both, at), at * raised, top);
    EXPECT_GE(alone.on_model, 49);
    EXPECT_EQ(alone.off_model, 0);
    EXPECT_EQ(alone.share(), 0.0);
    // A wall x = 0.16 m (normal +x) beside the box, all under another random
    // pose: its points near z = 0.05 lie in the top face's plane, 0.06 m
    // from the box, but face across the plane, so they are not counted; with
    // any normal allowed (180 degrees) they would be.
    const Eigen::Isometry3d across =
        Eigen::Translation3d(0.16, 0.0, 0.05) *
        Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());
    const Eigen::Isometry3d at2 = fixtures::random_pose(11, 1.0);
    const OrientedPoints wall = moved(floor, at2 * across);
    const FlatContinuation beside = share(wall, at2, top);
    EXPECT_EQ(beside.on_model + beside.off_model, 0);
    const FlatContinuation any = share(wall, at2, top, 180.0);
    EXPECT_GT(any.off_model, 20);
    EXPECT_EQ(any.on_model, 0);
    // Fewer than 3 matched vertices: nothing is counted.
    const FlatContinuation none = share(floor, sunk, {top[0], top[1]});
    EXPECT_EQ(none.on_model + none.off_model, 0);
    // A matched index that is not a model vertex is an error.
    EXPECT_THROW(share(floor, sunk, {top[0], top[1], int(box.size())}),
                 InputError);
}

TEST(FlatContinuation, AFloorFillingTheBoreIsEnclosedTheFloorPastTheRimIsNot) {
    // A flat annulus (a flange's face): radii 0.06-0.15 m, 1 cm grid, z = 0.
    std::vector<Eigen::RowVector3d> rows;
    for (int i = -15; i <= 15; ++i)
        for (int j = -15; j <= 15; ++j) {
            const double r = 0.01 * std::hypot(i, j);
            if (r >= 0.06 && r <= 0.15)
                rows.emplace_back(0.01 * i, 0.01 * j, 0);
        }
    Points3 ring(Eigen::Index(rows.size()), 3);
    for (std::size_t k = 0; k < rows.size(); ++k)
        ring.row(Eigen::Index(k)) = rows[k];
    std::vector<int> all(rows.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = int(k);
    const KdTree ring_tree(ring);
    // Everything under a random pose (the scene's frame is not the model's).
    const Eigen::Isometry3d at = fixtures::random_pose(7, 1.0);
    auto count = [&](const OrientedPoints& scene) {
        const KdTree tree(scene.points);
        // 0.3 m about the centre, plane within 5 mm, surface within 2 cm.
        return flat_continuation(ring, all, ring_tree, scene, tree, at,
                                 Eigen::Vector3d::Zero(),
                                 {.radius_m = 0.3,
                                  .plane_tolerance_m = 0.005,
                                  .normal_deg = 30.0,
                                  .surface_distance_m = 0.02});
    };
    // The floor z = 0 (1/80 m grid): it fills the bore, where points nearer
    // the centre than 0.06 - 0.02 m are off the annulus and enclosed by it
    // (pi 0.04^2 / 0.0125^2 = 32 of them), and goes on past the rim, where
    // the points are off it but not enclosed.
    const OrientedPoints floor = make_oriented_points(fixtures::plane(1.0, 80));
    const FlatContinuation f = count(moved(floor, at));
    EXPECT_GE(f.enclosed, 25);
    EXPECT_LE(f.enclosed, 45);
    EXPECT_GT(f.off_model, 5 * f.enclosed);
    // The annulus alone, sampled on a shifted grid: all on it, none enclosed;
    // the same with its normals turned over (either sign counts).
    OrientedPoints face;
    face.points = ring.rowwise() + Eigen::RowVector3d(0.004, 0.003, 0.001);
    face.normals = Points3::Zero(ring.rows(), 3);
    face.normals.col(2).setOnes();
    for (double sign : {1.0, -1.0}) {
        OrientedPoints f2 = face;
        f2.normals *= sign;
        const FlatContinuation alone = count(moved(f2, at));
        EXPECT_EQ(alone.on_model, int(ring.rows()));
        EXPECT_EQ(alone.off_model, 0);
        EXPECT_EQ(alone.enclosed, 0);
    }
}

}  // namespace
}  // namespace artisan
