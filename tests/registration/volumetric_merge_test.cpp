// Lines of sight and the volumetric merge on range views of a sphere, cast
// exactly: distances along rays, confidence weights, a closed merged surface
// from six sides, an honest hole from one, and carving of a stray patch.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/registration/line_of_sight.h"
#include "artisan/registration/volumetric_merge.h"

namespace artisan {
namespace {

constexpr double kDistance = 1.0;  // sensor to the sphere's centre, m
constexpr double kRadius = 0.1;    // m

/// A range view of the sphere of radius kRadius at (0, 0, kDistance), seen
/// from the origin along +z: one vertex per ray that hits it (rays through a
/// square grid of `n` x `n` pixels on the plane z = 1), two triangles per
/// grid cell whose corners all hit, wound towards the sensor; normals out of
/// the sphere.
struct SphereView {
    SceneSurface surface;
    Normals3 normals;
};

SphereView sphere_view(int n = 120) {
    const Eigen::Vector3d c(0, 0, kDistance);
    const double half = 1.2 * kRadius / kDistance;  // the image just holds the sphere
    std::vector<int> index(std::size_t(n * n), -1);
    std::vector<Eigen::Vector3d> pts;
    for (int v = 0; v < n; ++v)
        for (int u = 0; u < n; ++u) {
            const Eigen::Vector3d d =
                Eigen::Vector3d(-half + 2 * half * u / (n - 1), -half + 2 * half * v / (n - 1), 1)
                    .normalized();
            const double b = d.dot(c), disc = b * b - (c.squaredNorm() - kRadius * kRadius);
            if (disc < 0) continue;
            index[std::size_t(v * n + u)] = int(pts.size());
            pts.push_back((b - std::sqrt(disc)) * d);
        }
    SphereView s;
    s.surface.width = n;
    s.surface.height = n;
    s.surface.points.resize(Eigen::Index(pts.size()), 3);
    s.normals.resize(Eigen::Index(pts.size()), 3);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        s.surface.points.row(Eigen::Index(i)) = pts[i].transpose();
        s.normals.row(Eigen::Index(i)) = (pts[i] - c).normalized().transpose();
    }
    std::vector<Eigen::Vector3i> faces;
    for (int v = 0; v + 1 < n; ++v)
        for (int u = 0; u + 1 < n; ++u) {
            const int a = index[std::size_t(v * n + u)], b = index[std::size_t(v * n + u + 1)],
                      cc = index[std::size_t((v + 1) * n + u)],
                      d = index[std::size_t((v + 1) * n + u + 1)];
            if (a < 0 || b < 0 || cc < 0 || d < 0) continue;
            faces.emplace_back(a, cc, b);  // towards the sensor (-z)
            faces.emplace_back(b, cc, d);
        }
    s.surface.faces.resize(Eigen::Index(faces.size()), 3);
    for (std::size_t i = 0; i < faces.size(); ++i)
        s.surface.faces.row(Eigen::Index(i)) = faces[i].transpose();
    s.surface.pixel.assign(pts.size(), 0);
    return s;
}

/// The view seen from `axis` turned by `angle`: its points map into the
/// first view's frame by turning about the sphere's centre.
Eigen::Isometry3d turned(const Eigen::Vector3d& axis, double angle_deg) {
    const Eigen::Vector3d c(0, 0, kDistance);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(c);
    T.rotate(Eigen::AngleAxisd(angle_deg * M_PI / 180, axis.normalized()));
    T.translate(-c);
    return T;
}

/// Boundary edges of a triangle mesh (edges that one triangle has).
int boundary_edges(const Faces3& f) {
    std::map<std::pair<int, int>, int> count;
    for (Eigen::Index i = 0; i < f.rows(); ++i)
        for (int k = 0; k < 3; ++k) {
            const int a = f(i, k), b = f(i, (k + 1) % 3);
            ++count[{std::min(a, b), std::max(a, b)}];
        }
    return int(std::count_if(count.begin(), count.end(), [](const auto& e) { return e.second == 1; }));
}

TEST(LineOfSight, SignedDistanceAlongTheRay) {
    const SphereView s = sphere_view();
    const LineOfSight los(s.surface, std::vector<float>(std::size_t(s.surface.vertex_count()), 1.0f));
    const Eigen::Vector3d hit(0, 0, kDistance - kRadius);  // nearest point of the sphere
    // On the axis the ray is the z axis: 1 cm in front reads +1 cm, behind -1 cm
    // (the grid's chord is a little behind the sphere: within 0.1 mm).
    EXPECT_NEAR(los.sample(hit - Eigen::Vector3d(0, 0, 0.01))->signed_distance_m, 0.01, 1e-4);
    EXPECT_NEAR(los.sample(hit + Eigen::Vector3d(0, 0, 0.01))->signed_distance_m, -0.01, 1e-4);
    // Off the axis the distance is along the ray, not along z.
    const Eigen::Vector3d d = Eigen::Vector3d(0.05, 0, 1).normalized();
    const double b = d.dot(Eigen::Vector3d(0, 0, kDistance));
    const double range = b - std::sqrt(b * b - (kDistance * kDistance - kRadius * kRadius));
    const auto s1 = los.sample((range - 0.02) * d);
    ASSERT_TRUE(s1.has_value());
    EXPECT_NEAR(s1->signed_distance_m, 0.02, 2e-4);
    // Across the surface: times the cosine between the ray and the sphere's
    // normal at the hit (the chord's normal, within a degree or so).
    const double cosine =
        std::abs(d.dot((range * d - Eigen::Vector3d(0, 0, kDistance)).normalized()));
    EXPECT_NEAR(s1->normal_distance_m, 0.02 * cosine, 5e-4);
    EXPECT_LT(s1->normal_distance_m, 0.02 * 0.999);
    EXPECT_NEAR(s1->weight, 1.0, 1e-6);
    // A ray that misses the sphere has no distance.
    EXPECT_FALSE(los.sample(Eigen::Vector3d(0.5, 0.5, kDistance)).has_value());
    EXPECT_FALSE(los.sample(Eigen::Vector3d(0, 0, -1)).has_value());  // behind the sensor
}

TEST(LineOfSight, ConfidenceFallsAtGrazingAnglesAndAtTheBoundary) {
    const SphereView s = sphere_view();
    const std::vector<float> w = sight_confidence(s.surface, s.normals, 3);
    // The vertex nearest the axis sees the sphere head-on; boundary vertices get 0.
    Eigen::Index centre = 0;
    (s.surface.points.leftCols<2>().rowwise().squaredNorm()).minCoeff(&centre);
    EXPECT_NEAR(w[std::size_t(centre)], 1.0, 1e-3);
    int zeros = 0;
    for (float x : w) {
        EXPECT_GE(x, 0.0f);
        EXPECT_LE(x, 1.0f);
        zeros += x == 0.0f;
    }
    EXPECT_GT(zeros, 50);  // the silhouette ring
    EXPECT_THROW(sight_confidence(s.surface, Normals3(3, 3), 3), InputError);
}

TEST(VolumetricMerge, SixViewsCloseTheSphere) {
    const SphereView s = sphere_view();
    std::vector<MergeView> views;
    const std::vector<std::pair<Eigen::Vector3d, double>> turns = {
        {Eigen::Vector3d::UnitY(), 0},  {Eigen::Vector3d::UnitY(), 90},
        {Eigen::Vector3d::UnitY(), 180}, {Eigen::Vector3d::UnitY(), 270},
        {Eigen::Vector3d::UnitX(), 90}, {Eigen::Vector3d::UnitX(), -90}};
    for (const auto& [axis, deg] : turns)
        views.push_back({.surface = &s.surface, .normals = &s.normals, .to_first = turned(axis, deg)});
    const VolumetricMerge m = merge_views(views, {.voxel_m = 0.004});
    ASSERT_GT(m.faces.rows(), 1000);
    // Every vertex on the sphere, within a tenth of a voxel.
    const Eigen::RowVector3d c(0, 0, kDistance);
    std::vector<double> err;
    for (Eigen::Index i = 0; i < m.points.rows(); ++i)
        err.push_back(std::abs((m.points.row(i) - c).norm() - kRadius));
    std::sort(err.begin(), err.end());
    EXPECT_LT(err[err.size() / 2], 0.1 * 0.004);
    EXPECT_LT(err.back(), 0.5 * 0.004);
    EXPECT_EQ(boundary_edges(m.faces), 0);  // closed
    EXPECT_EQ(m.dropped_faces, 0);
    // Wound outwards: each triangle's normal points away from the centre.
    int outward = 0;
    for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
        const Eigen::RowVector3d a = m.points.row(m.faces(f, 0)), b = m.points.row(m.faces(f, 1)),
                                 cc = m.points.row(m.faces(f, 2));
        outward += (b - a).cross(cc - a).dot((a + b + cc) / 3 - c) > 0;
    }
    EXPECT_EQ(outward, m.faces.rows());
}

TEST(VolumetricMerge, OneViewLeavesTheUnseenSideOpen) {
    const SphereView s = sphere_view();
    const VolumetricMerge m =
        merge_views({{.surface = &s.surface, .normals = &s.normals}}, {.voxel_m = 0.004});
    ASSERT_GT(m.faces.rows(), 100);
    EXPECT_GT(boundary_edges(m.faces), 20);  // a cap with a rim, not a closed blob
    // Only the side the sensor saw (z < centre), nothing behind it.
    EXPECT_LT(m.points.col(2).maxCoeff(), kDistance);
    for (Eigen::Index i = 0; i < m.points.rows(); ++i)
        EXPECT_NEAR((m.points.row(i) - Eigen::RowVector3d(0, 0, kDistance)).norm(), kRadius, 0.002);
}

TEST(VolumetricMerge, CarvingRemovesAPatchAnotherViewSeesThrough) {
    // View 0 holds a stray copy of the sphere's cap 4 cm in front of it; view
    // 1, from the same place, sees the sphere through that space.
    const SphereView s = sphere_view();
    SphereView stray = s;
    stray.surface.points.col(2).array() -= 0.04;
    auto merge = [&](bool carve) {
        return merge_views({{.surface = &stray.surface, .normals = &stray.normals},
                            {.surface = &s.surface, .normals = &s.normals}},
                           {.voxel_m = 0.004, .carve = carve});
    };
    const auto stray_vertices = [](const VolumetricMerge& m) {
        return (m.points.col(2).array() < kDistance - kRadius - 0.02).count();
    };
    const VolumetricMerge kept = merge(false), carved = merge(true);
    EXPECT_GT(stray_vertices(kept), 100);
    EXPECT_EQ(stray_vertices(carved), 0);
    // The sphere's cap is there either way.
    EXPECT_GT((carved.points.col(2).array() > kDistance - kRadius - 0.002).count(), 100);
}

TEST(VolumetricMerge, RejectsBadInput) {
    const SphereView s = sphere_view(20);
    EXPECT_THROW(merge_views({}), InputError);
    EXPECT_THROW(merge_views({{.surface = &s.surface, .normals = nullptr}}), InputError);
    EXPECT_THROW(merge_views({{.surface = &s.surface, .normals = &s.normals}}, {.truncation_voxels = 0}),
                 InputError);
}

}  // namespace
}  // namespace artisan
