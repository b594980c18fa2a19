// The free-space test (pose/free_space.h) on scenes cast in code: a range
// sensor at the origin looking along +z sees a wall, and model patches stand
// on it, in front of it, or at the edge of a hole in it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/pose/free_space.h"
#include "fixtures/shapes.h"

namespace artisan {
namespace {

// The scene: rays through a square grid of directions, `step` radians apart,
// cast onto the plane through `on` with normal `n`; a ray that meets it
// within `hole_r` of `hole` (in the plane) passes through and meets the
// background plane z = `far` instead.
Points3 cast(const Eigen::Vector3d& on, const Eigen::Vector3d& n, double step,
             int half, const Eigen::Vector3d& hole = Eigen::Vector3d::Zero(),
             double hole_r = 0, double far = 0) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = -half; i <= half; ++i)
        for (int j = -half; j <= half; ++j) {
            const Eigen::Vector3d d =
                Eigen::Vector3d(std::tan(i * step), std::tan(j * step), 1)
                    .normalized();
            Eigen::Vector3d p = d * (n.dot(on) / n.dot(d));
            if (hole_r > 0 && (p - hole).norm() < hole_r) p = d * (far / d.z());
            pts.push_back(p);
        }
    Points3 P(Eigen::Index(pts.size()), 3);
    for (std::size_t k = 0; k < pts.size(); ++k)
        P.row(Eigen::Index(k)) = pts[k].transpose();
    return P;
}

// A model patch: a grid of `k` x `k` points `spacing` apart in the plane
// through `centre` with unit normal `n` (facing the sensor).
OrientedPoints patch(const Eigen::Vector3d& centre, const Eigen::Vector3d& n,
                     double spacing, int k) {
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    OrientedPoints m;
    m.points.resize(k * k, 3);
    m.normals.resize(k * k, 3);
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            const Eigen::Vector3d p =
                centre +
                ((i - (k - 1) / 2.0) * u + (j - (k - 1) / 2.0) * v) * spacing;
            m.points.row(i * k + j) = p.transpose();
            m.normals.row(i * k + j) = n.transpose();
        }
    return m;
}

const double kStep = 0.005;  // radians: 10 mm between rays at 2 m
const double kRes = 0.010;

TEST(FreeSpace, AModelOnTheSeenSurfaceAgreesOneInFrontOfItConflicts) {
    const Eigen::Vector3d n(0, 0, -1), wall(0, 0, 2.0);
    const SensorView view(cast(wall, n, kStep, 40), kRes);
    const OrientedPoints on = patch(wall, n, 0.013, 10);
    const FreeSpaceCount a =
        view.check(on, Eigen::Isometry3d::Identity(), kRes);
    EXPECT_EQ(a.agree, 100);
    EXPECT_EQ(a.behind + a.in_front, 0);
    // 10 cm in front of the wall: the sensor saw the wall through it.
    const OrientedPoints front =
        patch(wall - 0.1 * Eigen::Vector3d::UnitZ(), n, 0.013, 10);
    const FreeSpaceCount b =
        view.check(front, Eigen::Isometry3d::Identity(), kRes);
    EXPECT_EQ(b.behind, 100);
    EXPECT_DOUBLE_EQ(b.conflict_fraction(), 1.0);
    // 10 cm behind it: hidden by it.
    const OrientedPoints back =
        patch(wall + 0.1 * Eigen::Vector3d::UnitZ(), n, 0.013, 10);
    EXPECT_EQ(view.check(back, Eigen::Isometry3d::Identity(), kRes).in_front,
              100);
    // The same under a pose: the model given in its own frame.
    const Eigen::Isometry3d T = fixtures::random_pose(4, 0.5);
    OrientedPoints local = front;
    local.points =
        (front.points.rowwise() - T.translation().transpose()) * T.linear();
    local.normals = front.normals * T.linear();
    EXPECT_EQ(view.check(local, T, kRes).behind, 100);
}

TEST(FreeSpace, AnObliqueSurfaceAgreesAlongItsTangentPlane) {
    // The wall turned 65 degrees from the line of sight, its rays 16 mm
    // apart at 2 m (sparser than the 10 mm resolution, as on oblique
    // surfaces): the nearest ray, up to 8 mm aside, meets the wall up to 17
    // mm (8 mm x tan 65) nearer or farther than the vertex, past the 10 mm
    // margin.
    const double a = 65 * M_PI / 180;
    const Eigen::Vector3d n(std::sin(a), 0, -std::cos(a)), wall(0, 0, 2.0);
    const SensorView view(cast(wall, n, 0.008, 40), kRes);
    // Model vertices at all offsets from the rays (the patch's spacing is
    // not a multiple of theirs).
    const OrientedPoints on = patch(wall, n, 0.013, 12);
    const FreeSpaceCount plain =
        view.check(on, Eigen::Isometry3d::Identity(), kRes);
    const FreeSpaceCount along =
        view.check(on, Eigen::Isometry3d::Identity(), kRes, true);
    // (48 of the 144 here.)
    EXPECT_GE(plain.behind + plain.in_front, 30)
        << plain.agree << " agree, " << plain.behind << " behind";
    EXPECT_EQ(along.behind + along.in_front, 0);
    EXPECT_EQ(along.agree, 144);
}

TEST(FreeSpace, AVertexAtTheEdgeOfAHoleIsInFreeSpaceOnlyWhenAllItsRaysAre) {
    // A wall with a 6 cm hole through to a background 30 cm behind, and a
    // model lying on the wall up to the hole's rim: the rim vertices' nearest
    // ray may pass through the hole.
    const Eigen::Vector3d n(0, 0, -1), wall(0, 0, 2.0);  // hole at its centre
    const SensorView view(cast(wall, n, kStep, 40, wall, 0.06, 2.3), kRes);
    auto check = [&](const OrientedPoints& m, int rays) {
        return view.check(m, Eigen::Isometry3d::Identity(), kRes, false, rays);
    };
    OrientedPoints rim;
    rim.points.resize(72, 3);
    rim.normals.resize(72, 3);
    for (int i = 0; i < 72; ++i) {
        const double t = 2 * M_PI * i / 72;
        rim.points.row(i) =
            Eigen::RowVector3d(0.0605 * std::cos(t), 0.0605 * std::sin(t), 2.0);
        rim.normals.row(i) = n.transpose();
    }
    const FreeSpaceCount one = check(rim, 1), three = check(rim, 3);
    // (28 of the 72 here.)
    EXPECT_GE(one.behind, 15) << one.agree << " agree";
    EXPECT_EQ(one.in_front, 0);
    EXPECT_EQ(three.behind, 0);
    EXPECT_EQ(three.agree, 72);
    // A ring 10 cm behind the wall whose rays meet the wall just outside the
    // hole: their neighbours pass through it to the background. The wall in
    // front of the ring hides it, whatever shows through the hole beside.
    OrientedPoints hidden = rim;
    hidden.points *= 0.066 / 0.0605;
    hidden.points.col(2).setConstant(2.1);
    const FreeSpaceCount hid1 = check(hidden, 1), hid3 = check(hidden, 3);
    EXPECT_GT(hid1.behind, 0) << hid1.in_front << " in front";
    EXPECT_EQ(hid3.behind, 0);
    EXPECT_EQ(hid3.in_front, 72);
    // A model standing over the hole in free space stays in conflict with
    // any number of rays.
    const OrientedPoints over = patch(Eigen::Vector3d(0, 0, 2.2), n, 0.01, 5);
    EXPECT_EQ(check(over, 3).behind, 25);
}

// A flat annulus facing the sensor (normal -z) at depth z: `rings` circles
// of `k` vertices from radius r_in to r_out, triangulated between circles.
// r_in = 0 gives a disc (its inner circle shrunk to a point's worth).
struct AnnulusMesh {
    OrientedPoints points;
    Faces3 faces;
};
AnnulusMesh annulus(double z, double r_in, double r_out, int rings, int k) {
    AnnulusMesh m;
    m.points.points.resize(rings * k, 3);
    m.points.normals.resize(rings * k, 3);
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < k; ++i) {
            const double r = r_in + (r_out - r_in) * j / (rings - 1);
            const double t = 2 * M_PI * (i + 0.5 * j) / k;
            m.points.points.row(j * k + i) << r * std::cos(t), r * std::sin(t),
                z;
            m.points.normals.row(j * k + i) << 0, 0, -1;
        }
    m.faces.resize(2 * (rings - 1) * k, 3);
    int f = 0;
    for (int j = 0; j + 1 < rings; ++j)
        for (int i = 0; i < k; ++i) {
            const int a = j * k + i, b = j * k + (i + 1) % k,
                      c = (j + 1) * k + i, d = (j + 1) * k + (i + 1) % k;
            m.faces.row(f++) << a, c, b;
            m.faces.row(f++) << b, c, d;
        }
    return m;
}

TEST(FreeSpace, CastIntoTheModelARayThroughItsOwnBoreSaysNothing) {
    // A face-on ring (a flange's face, 6-10 cm) lying on a wall whose 6 cm
    // hole shows a background 30 cm behind, as a real ring there would
    // leave it: the inner rim's nearest rays pass into the bore. Compared
    // with the vertex they read as seen free space; cast into the posed
    // model, they miss it (its own bore) and are not counted.
    const Eigen::Vector3d n(0, 0, -1), wall(0, 0, 2.0);
    const SensorView view(cast(wall, n, kStep, 40, wall, 0.06, 2.3), kRes);
    const AnnulusMesh ring = annulus(2.0, 0.0605, 0.10, 5, 72);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    const FreeSpaceCount plain = view.check(ring.points, I, kRes);
    const FreeSpaceCount cast_in =
        view.check(ring.points, I, kRes, false, 1, &ring.faces);
    EXPECT_GE(plain.behind, 15) << plain.agree << " agree";
    EXPECT_EQ(cast_in.behind, 0);
    EXPECT_EQ(cast_in.in_front, 0);
    EXPECT_GE(cast_in.missed, 15);
    EXPECT_EQ(cast_in.agree + cast_in.missed, 360);
    // The same ring given in its own frame under a pose.
    const Eigen::Isometry3d T = fixtures::random_pose(11, 0.5);
    OrientedPoints local = ring.points;
    local.points =
        (ring.points.points.rowwise() - T.translation().transpose()) *
        T.linear();
    local.normals = ring.points.normals * T.linear();
    const FreeSpaceCount posed =
        view.check(local, T, kRes, false, 1, &ring.faces);
    EXPECT_EQ(posed.behind, 0);
    EXPECT_EQ(posed.agree + posed.missed, 360);
    // A solid disc over the hole stands where the sensor saw through: the
    // rays through the hole meet the disc 30 cm before the background.
    const AnnulusMesh disc = annulus(2.0, 0.002, 0.10, 12, 72);
    const FreeSpaceCount over =
        view.check(disc.points, I, kRes, false, 1, &disc.faces);
    // (428 here: of its 864 vertices 504 lie over the hole, those within a
    // ray of its rim meet the wall, and the rest of the disc lies on it.)
    EXPECT_GE(over.behind, 380) << over.agree << " agree";
    EXPECT_GE(over.agree, 250);
    // The ring 10 cm in front of the wall: every ray meets it there and the
    // wall behind it, or the background through the bore.
    const AnnulusMesh front = annulus(1.9, 0.0605, 0.10, 5, 72);
    const FreeSpaceCount f =
        view.check(front.points, I, kRes, false, 1, &front.faces);
    EXPECT_EQ(f.agree + f.in_front, 0);
    EXPECT_EQ(f.behind + f.missed, 360);
    EXPECT_GE(f.behind, 250);  // (288 here)
    // A face naming a vertex the model lacks is refused.
    Faces3 bad = ring.faces;
    bad(0, 1) = int(ring.points.size());
    EXPECT_THROW(view.check(ring.points, I, kRes, false, 1, &bad), InputError);
}

}  // namespace
}  // namespace artisan
