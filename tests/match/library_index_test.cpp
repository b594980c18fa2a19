// Mirrors artisan/match/library_index.h: nearest neighbours of scene images
// among several models' compressed images, the symmetric reduction, the
// stored forest, subsets.
#include "artisan/match/library_index.h"

#include <gtest/gtest.h>

#include <set>

#include "artisan/core/error.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/spin/model_stack.h"
#include "fixtures/shapes.h"

namespace artisan {
namespace {

/// Three models of different shape, with one shared parameter set.
struct Models : StackSource {
    std::vector<OrientedPoints> points;
    std::vector<Faces3> faces;
    std::vector<SpinStack> stacks;
    SpinImageParams spin;
    Models() {
        std::vector<Mesh> meshes = {
            fixtures::box(Eigen::Vector3d(0.20, 0.12, 0.08), 12),
            fixtures::torus(0.10, 0.035, 48, 16),
            fixtures::transformed(fixtures::box(Eigen::Vector3d(0.06, 0.30, 0.06), 14),
                                  Eigen::Isometry3d::Identity())};
        spin.bin_size_m = 0.01;
        for (const Mesh& m : meshes) {
            points.push_back(make_oriented_points(m));
            faces.push_back(mesh_faces(m));
            stacks.push_back(compute_model_stack(points.back(), faces.back(), spin, {}, 1));
        }
    }
    int models() const override { return int(stacks.size()); }
    SpinStack stack(int k) const override { return stacks[std::size_t(k)]; }
};

const Models& models() {
    static const Models m;
    return m;
}

TEST(LibraryIndex, ImagesOfAnotherSampleFindTheirModelAndPlace) {
    const Models& M = models();
    IndexBuildReport report;
    const LibraryIndex index = build_library_index(M, {.duplicate_distance = 0}, &report);
    EXPECT_EQ(report.images, M.stacks[0].rows() + M.stacks[1].rows() + M.stacks[2].rows());
    EXPECT_GE(index.pca().energy, 0.95);
    EXPECT_LT(index.pca().dims(), 225);
    // The scene: each model's images filled from another surface sample.
    for (int k = 0; k < 3; ++k) {
        const SpinStack scene = compute_model_stack(M.points[std::size_t(k)],
                                                    M.faces[std::size_t(k)], M.spin,
                                                    {.seed = 77}, 1);
        const auto found = index.match(scene);
        int right_model = 0, near_place = 0, with = 0;
        for (Eigen::Index r = 0; r < scene.rows(); ++r) {
            const auto& list = found[std::size_t(r)];
            if (list.empty()) continue;
            ++with;
            EXPECT_EQ(list.front().scene, r);
            right_model += list.front().model == k;
            // The best match is about as correlated with the image as the
            // best of all the library's images (models are symmetric, so
            // the place itself need not be the one).
            const Eigen::VectorXd q = normalize_spin_image(scene.row(r).data(), scene.cols());
            auto corr = [&](int model, Eigen::Index row) {
                return q.dot(normalize_spin_image(M.stacks[std::size_t(model)].row(row).data(),
                                                  scene.cols()));
            };
            double best = -1;
            for (int m = 0; m < 3; ++m)
                for (Eigen::Index i = 0; i < M.stacks[std::size_t(m)].rows(); ++i)
                    best = std::max(best, corr(m, i));
            near_place += corr(list.front().model, list.front().model_point) > best - 0.02;
            for (std::size_t j = 1; j < list.size(); ++j)
                EXPECT_GE(list[j - 1].similarity, list[j].similarity);
        }
        SCOPED_TRACE("model " + std::to_string(k));
        EXPECT_GT(with, 0.95 * double(scene.rows()));  // measured 99.8-100 %
        EXPECT_GT(right_model, 0.98 * with);  // measured 99.7-100 %
        EXPECT_GT(near_place, 0.98 * with);  // measured 99.9-100 %
    }
}

TEST(LibraryIndex, SymmetricReductionKeepsOnePerRingOfTheTorus) {
    const Models& M = models();
    IndexBuildReport report;
    const LibraryIndex index = build_library_index(M, {.duplicate_distance = 0.2}, &report);
    ASSERT_EQ(report.per_model.size(), 3u);
    // The torus (48 x 16 vertices) has 9 distinct rings of images (16 about
    // the tube, mirrored top and bottom), fewer once neighbours merge.
    const IndexModelStats& torus = report.per_model[1];
    EXPECT_EQ(torus.points, 48 * 16);
    EXPECT_LT(torus.representatives, torus.points / 8);
    EXPECT_GE(torus.representatives, 4);
    // Every point of every model is stood for exactly once.
    std::vector<std::set<int>> covered(3);
    for (std::size_t e = 0; e < index.entries().size(); ++e) {
        const int k = index.entries()[e].model;
        EXPECT_EQ(index.members()[std::size_t(index.members_offset()[e])],
                  index.entries()[e].point);
        for (auto i = index.members_offset()[e]; i < index.members_offset()[e + 1]; ++i)
            EXPECT_TRUE(covered[std::size_t(k)].insert(index.members()[std::size_t(i)]).second);
    }
    for (int k = 0; k < 3; ++k)
        EXPECT_EQ(int(covered[std::size_t(k)].size()), M.stacks[std::size_t(k)].rows());
    // A torus image still finds the torus, through its representative.
    const auto found = index.match(M.stacks[1].topRows(50));
    int torus_hits = 0;
    for (const auto& l : found) torus_hits += !l.empty() && l.front().model == 1;
    EXPECT_GT(torus_hits, 45);
}

TEST(LibraryIndex, StoredForestGivesTheSameMatches) {
    const Models& M = models();
    const LibraryIndex a = build_library_index(M, {});
    const std::vector<std::uint8_t> blob = a.serialize_forest();
    ASSERT_GT(blob.size(), 100u);
    const LibraryIndex b(a.pca(), a.projections(), a.entries(), a.members_offset(), a.members(),
                         a.model_count(), blob);
    const SpinStack scene = M.stacks[0].topRows(80);
    const auto x = a.match(scene, {}, 1), y = b.match(scene, {}, 2);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t r = 0; r < x.size(); ++r) {
        ASSERT_EQ(x[r].size(), y[r].size());
        for (std::size_t j = 0; j < x[r].size(); ++j) {
            EXPECT_EQ(x[r][j].model, y[r][j].model);
            EXPECT_EQ(x[r][j].model_point, y[r][j].model_point);
        }
    }
    // A blob of other projections is refused.
    Projections fewer = a.projections().topRows(a.projections().rows() - 1);
    std::vector<IndexEntry> entries(a.entries().begin(), a.entries().end() - 1);
    std::vector<std::int64_t> offset(a.members_offset().begin(), a.members_offset().end() - 1);
    std::vector<int> members(a.members().begin(), a.members().begin() + offset.back());
    EXPECT_THROW(LibraryIndex(a.pca(), fewer, entries, offset, members, 3, blob), FormatError);
    EXPECT_THROW(LibraryIndex(a.pca(), fewer, entries, offset, members, 3,
                              std::vector<std::uint8_t>(64, 7)),
                 FormatError);
}

TEST(LibraryIndex, SubsetMatchesOnlyItsModels) {
    const Models& M = models();
    const LibraryIndex all = build_library_index(M, {});
    const LibraryIndex two = all.subset({0, 2});
    for (const auto& e : two.entries()) EXPECT_NE(e.model, 1);
    const auto found = two.match(M.stacks[1].topRows(40));
    for (const auto& l : found)
        for (const auto& c : l) EXPECT_NE(c.model, 1);
    EXPECT_THROW(all.subset({5}), InputError);
}

TEST(LibraryIndex, RefusesBadInput) {
    const Models& M = models();
    const LibraryIndex index = build_library_index(M, {});
    EXPECT_THROW(index.match(SpinStack::Zero(3, 100)), InputError);
    struct Empty : StackSource {
        int models() const override { return 0; }
        SpinStack stack(int) const override { return {}; }
    };
    EXPECT_THROW(build_library_index(Empty{}, {}), InputError);
    std::vector<IndexEntry> entries = index.entries();
    entries[0].model = 9;
    EXPECT_THROW(LibraryIndex(index.pca(), index.projections(), entries, index.members_offset(),
                              index.members(), 3, {}),
                 InputError);
}

}  // namespace
}  // namespace artisan
