// The library index: the shared principal components, the symmetric
// reduction, the FLANN forest (stored as bytes beside the projections) and
// the matching of scene images against it.
#include "artisan/match/library_index.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "artisan/core/error.h"
#include "artisan/search/kd_forest.h"

namespace artisan {
namespace {

/// atanh(max(R, 0))^2 for the squared distance d2 of two normalized images.
float similarity_of(float d2) {
    const double r = std::clamp(1.0 - 0.5 * double(d2), 0.0, 1.0 - 1e-7);
    const double z = std::atanh(r);
    return float(z * z);
}

/// One point of every `rows / count` rows, all when fewer.
std::vector<int> spread_sample(Eigen::Index rows, int count) {
    std::vector<int> out;
    if (rows <= count) {
        for (Eigen::Index i = 0; i < rows; ++i) out.push_back(int(i));
        return out;
    }
    for (int i = 0; i < count; ++i) out.push_back(int((std::int64_t(i) * rows) / count));
    return out;
}

}  // namespace

struct LibraryIndex::Impl {
    SpinPca pca;
    Projections projections;
    std::vector<IndexEntry> entries;
    std::vector<std::int64_t> members_offset;
    std::vector<int> members;
    int model_count = 0;
    std::unique_ptr<KdForest> forest;

    void make_forest(const std::vector<std::uint8_t>& blob, const IndexBuildParams& params);
};

void LibraryIndex::Impl::make_forest(const std::vector<std::uint8_t>& blob,
                                     const IndexBuildParams& params) {
    if (projections.rows() == 0) return;
    forest = blob.empty() ? std::make_unique<KdForest>(projections.data(), projections.rows(),
                                                       projections.cols(), params.trees,
                                                       params.seed)
                          : std::make_unique<KdForest>(projections.data(), projections.rows(),
                                                       projections.cols(), blob);
}

LibraryIndex::LibraryIndex(SpinPca pca, Projections projections,
                           std::vector<IndexEntry> entries,
                           std::vector<std::int64_t> members_offset, std::vector<int> members,
                           int model_count, const std::vector<std::uint8_t>& flann_blob,
                           const IndexBuildParams& params)
    : impl_(std::make_unique<Impl>()) {
    const Eigen::Index S = pca.basis.rows(), D = pca.basis.cols();
    if (S < 1 || pca.mean.size() != D)
        throw InputError("library index: the basis is " + std::to_string(S) + " x " +
                         std::to_string(D) + " with a mean of " +
                         std::to_string(pca.mean.size()));
    if (projections.cols() != S && projections.rows() > 0)
        throw InputError("library index: projections of " + std::to_string(projections.cols()) +
                         " values for a basis of " + std::to_string(S));
    if (Eigen::Index(entries.size()) != projections.rows())
        throw InputError("library index: " + std::to_string(entries.size()) + " entries for " +
                         std::to_string(projections.rows()) + " projections");
    if (members_offset.size() != entries.size() + 1 || members_offset.front() != 0 ||
        members_offset.back() != std::int64_t(members.size()))
        throw InputError("library index: the member offsets do not fit the entries");
    for (std::size_t e = 0; e < entries.size(); ++e) {
        if (entries[e].model < 0 || entries[e].model >= model_count)
            throw InputError("library index: entry " + std::to_string(e) + " names model " +
                             std::to_string(entries[e].model) + " of " +
                             std::to_string(model_count));
        if (members_offset[e + 1] <= members_offset[e])
            throw InputError("library index: entry " + std::to_string(e) +
                             " stands for no point");
    }
    impl_->pca = std::move(pca);
    impl_->projections = std::move(projections);
    impl_->projections.conservativeResize(impl_->projections.rows(), S);
    impl_->entries = std::move(entries);
    impl_->members_offset = std::move(members_offset);
    impl_->members = std::move(members);
    impl_->model_count = model_count;
    impl_->make_forest(flann_blob, params);
}

LibraryIndex::~LibraryIndex() = default;
LibraryIndex::LibraryIndex(LibraryIndex&&) noexcept = default;
LibraryIndex& LibraryIndex::operator=(LibraryIndex&&) noexcept = default;

const SpinPca& LibraryIndex::pca() const { return impl_->pca; }
const Projections& LibraryIndex::projections() const { return impl_->projections; }
const std::vector<IndexEntry>& LibraryIndex::entries() const { return impl_->entries; }
const std::vector<std::int64_t>& LibraryIndex::members_offset() const {
    return impl_->members_offset;
}
const std::vector<int>& LibraryIndex::members() const { return impl_->members; }
int LibraryIndex::model_count() const { return impl_->model_count; }

std::vector<std::uint8_t> LibraryIndex::serialize_forest() const {
    return impl_->forest ? impl_->forest->serialize() : std::vector<std::uint8_t>{};
}

LibraryIndex LibraryIndex::subset(const std::vector<int>& models,
                                  const IndexBuildParams& params) const {
    std::vector<char> keep(std::size_t(impl_->model_count), 0);
    for (int k : models) {
        if (k < 0 || k >= impl_->model_count)
            throw InputError("library index: no model " + std::to_string(k));
        keep[std::size_t(k)] = 1;
    }
    std::vector<int> rows;
    for (std::size_t e = 0; e < impl_->entries.size(); ++e)
        if (keep[std::size_t(impl_->entries[e].model)]) rows.push_back(int(e));
    Projections P(Eigen::Index(rows.size()), impl_->projections.cols());
    std::vector<IndexEntry> entries;
    std::vector<std::int64_t> offset{0};
    std::vector<int> members;
    std::vector<char> seen(std::size_t(impl_->model_count), 0);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto e = std::size_t(rows[i]);
        P.row(Eigen::Index(i)) = impl_->projections.row(Eigen::Index(e));
        entries.push_back(impl_->entries[e]);
        seen[std::size_t(impl_->entries[e].model)] = 1;
        members.insert(members.end(), impl_->members.begin() + impl_->members_offset[e],
                       impl_->members.begin() + impl_->members_offset[e + 1]);
        offset.push_back(std::int64_t(members.size()));
    }
    for (int k : models)
        if (!seen[std::size_t(k)])
            throw InputError("library index: model " + std::to_string(k) + " has no entries");
    return LibraryIndex(impl_->pca, std::move(P), std::move(entries), std::move(offset),
                        std::move(members), impl_->model_count, {}, params);
}

std::vector<std::vector<PointCorrespondence>> LibraryIndex::match(
    const SpinStack& scene, const IndexQueryParams& params, int threads) const {
    const SpinPca& pca = impl_->pca;
    if (scene.cols() != pca.mean.size())
        throw InputError("library index: scene images of " + std::to_string(scene.cols()) +
                         " bins for an index of " + std::to_string(pca.mean.size()));
    std::vector<std::vector<PointCorrespondence>> out(std::size_t(scene.rows()));
    const Eigen::Index N = impl_->projections.rows();
    if (N == 0 || scene.rows() == 0) return out;
    const std::vector<int> sample = spread_sample(N, std::max(8, params.distribution_sample));
    Projections Q(Eigen::Index(sample.size()), impl_->projections.cols());
    for (std::size_t i = 0; i < sample.size(); ++i)
        Q.row(Eigen::Index(i)) = impl_->projections.row(sample[i]);
    const int k = int(std::min<Eigen::Index>(std::max(1, params.neighbours), N));
    const int cap = params.correspondence.max_per_scene_point;
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(Eigen::Index(0), scene.rows(), [&](Eigen::Index r) {
            const float* image = scene.row(r).data();
            if ((Eigen::Map<const Eigen::ArrayXf>(image, scene.cols()) == image[0]).all())
                return;  // a constant image matches nothing
            const Eigen::Matrix<float, 1, Eigen::Dynamic> c = pca.project(image).transpose();
            // The distribution of this image's similarity to the library.
            std::vector<float> values(sample.size());
            for (std::size_t i = 0; i < sample.size(); ++i)
                values[i] = similarity_of((Q.row(Eigen::Index(i)) - c).squaredNorm());
            const double threshold = outlier_threshold(values, params.correspondence);
            if (!std::isfinite(threshold)) return;

            std::vector<std::size_t> idx;
            std::vector<float> dist;
            impl_->forest->nearest(c.data(), k, params.checks, idx, dist);
            // The hits, most similar first (nearest first).
            std::vector<std::pair<std::size_t, float>> hits;
            for (std::size_t j = 0; j < idx.size(); ++j) {
                const float v = similarity_of(dist[j]);
                if (v > threshold) hits.emplace_back(idx[j], v);
            }
            // Each hit's representative first, then the points they stand
            // for, a hit at a time, until the cap.
            auto& list = out[std::size_t(r)];
            std::vector<std::int64_t> next(hits.size());
            for (std::size_t h = 0; h < hits.size(); ++h)
                next[h] = impl_->members_offset[hits[h].first];
            bool more = true;
            while (more && int(list.size()) < cap) {
                more = false;
                for (std::size_t h = 0; h < hits.size() && int(list.size()) < cap; ++h) {
                    const std::size_t e = hits[h].first;
                    if (next[h] >= impl_->members_offset[e + 1]) continue;
                    list.push_back({int(r), impl_->entries[e].model,
                                    impl_->members[std::size_t(next[h]++)], hits[h].second});
                    more = true;
                }
            }
        });
    });
    return out;
}

std::vector<std::vector<int>> symmetric_representatives(const Projections& rows,
                                                        double distance) {
    std::vector<std::vector<int>> out;
    const Eigen::Index n = rows.rows();
    if (n == 0) return out;
    if (!(distance > 0)) {
        for (Eigen::Index i = 0; i < n; ++i) out.push_back({int(i)});
        return out;
    }
    const FloatKdTree tree(rows.data(), n, rows.cols());
    std::vector<char> taken(std::size_t(n), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
        if (taken[std::size_t(i)]) continue;
        std::vector<int> group{int(i)};
        taken[std::size_t(i)] = 1;
        for (std::size_t j : tree.within(rows.row(i).data(), distance))
            if (!taken[j]) {
                taken[j] = 1;
                group.push_back(int(j));
            }
        out.push_back(std::move(group));
    }
    return out;
}

LibraryIndex build_library_index(const StackSource& stacks, const IndexBuildParams& params,
                                 IndexBuildReport* report,
                                 const std::function<void(int, int)>& progress) {
    const int K = stacks.models();
    if (K < 1) throw InputError("library index: no models to index");
    std::optional<SpinCovariance> cov;
    IndexBuildReport rep;
    for (int k = 0; k < K; ++k) {
        const SpinStack S = stacks.stack(k);
        if (S.rows() == 0)
            throw InputError("library index: model " + std::to_string(k) + " has no images");
        if (!cov) cov.emplace(S.cols());
        if (S.cols() != cov->bins())
            throw InputError("library index: model " + std::to_string(k) + "'s images have " +
                             std::to_string(S.cols()) + " bins, the others " +
                             std::to_string(cov->bins()));
        cov->add(S);
        rep.images += S.rows();
        if (progress) progress(0, k);
    }
    SpinPca pca = fit_spin_pca(*cov, params.pca);
    std::vector<float> values;
    std::vector<IndexEntry> entries;
    std::vector<std::int64_t> offset{0};
    std::vector<int> members;
    const Eigen::Index dims = pca.basis.rows();
    for (int k = 0; k < K; ++k) {
        const Projections P = pca.project(stacks.stack(k));
        const auto groups = symmetric_representatives(P, params.duplicate_distance);
        for (const auto& g : groups) {
            entries.push_back({k, g.front()});
            values.insert(values.end(), P.row(g.front()).data(), P.row(g.front()).data() + dims);
            members.insert(members.end(), g.begin(), g.end());
            offset.push_back(std::int64_t(members.size()));
        }
        rep.per_model.push_back({int(P.rows()), int(groups.size())});
        if (progress) progress(1, k);
    }
    Projections all =
        Eigen::Map<const Projections>(values.data(), Eigen::Index(entries.size()), dims);
    values = {};
    if (report) *report = std::move(rep);
    return LibraryIndex(std::move(pca), std::move(all), std::move(entries), std::move(offset),
                        std::move(members), K, {}, params);
}

}  // namespace artisan
