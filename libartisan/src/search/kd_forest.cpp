#include "artisan/search/kd_forest.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <flann/flann.hpp>
#include <string>

#include "artisan/core/error.h"

namespace artisan {
namespace {

using Forest = flann::KDTreeIndex<flann::L2<float>>;
using Single = flann::KDTreeSingleIndex<flann::L2<float>>;

flann::Matrix<float> matrix(const float* data, Eigen::Index rows, Eigen::Index cols) {
    return flann::Matrix<float>(const_cast<float*>(data), std::size_t(rows), std::size_t(cols));
}

}  // namespace

struct KdForest::Impl {
    std::unique_ptr<Forest> forest;
};

KdForest::KdForest(const float* data, Eigen::Index rows, Eigen::Index cols, int trees, Seed seed)
    : impl_(std::make_unique<Impl>()) {
    impl_->forest = std::make_unique<Forest>(matrix(data, rows, cols),
                                             flann::KDTreeIndexParams(std::max(1, trees)));
    // FLANN picks its split dimensions with std::rand(), seeded here under one
    // lock; but Debian's FLANN 1.9 also shuffles the points before each tree
    // with std::random_device, which no seed reaches: two builds give
    // different trees. The index is therefore built once and stored
    // (serialize()), and recognition through a stored index is deterministic.
    static std::mutex rand_lock;
    const std::lock_guard<std::mutex> lock(rand_lock);
    std::srand(unsigned(seed));
    impl_->forest->buildIndex();
}

KdForest::KdForest(const float* data, Eigen::Index rows, Eigen::Index cols,
                   const std::vector<std::uint8_t>& blob)
    : impl_(std::make_unique<Impl>()) {
    impl_->forest = std::make_unique<Forest>(matrix(data, rows, cols), flann::KDTreeIndexParams(1));
    FILE* f = fmemopen(const_cast<std::uint8_t*>(blob.data()), blob.size(), "rb");
    if (!f) throw FormatError("kd-tree forest: cannot read the stored bytes");
    try {
        impl_->forest->loadIndex(f);
    } catch (const std::exception& e) {
        std::fclose(f);
        throw FormatError(std::string("kd-tree forest: the stored bytes are unreadable: ") +
                          e.what());
    }
    std::fclose(f);
    if (impl_->forest->size() != std::size_t(rows) || impl_->forest->veclen() != std::size_t(cols))
        throw FormatError("kd-tree forest: stored over " + std::to_string(impl_->forest->size()) +
                          " x " + std::to_string(impl_->forest->veclen()) + " values, given " +
                          std::to_string(rows) + " x " + std::to_string(cols));
}

KdForest::~KdForest() = default;
KdForest::KdForest(KdForest&&) noexcept = default;
KdForest& KdForest::operator=(KdForest&&) noexcept = default;

std::vector<std::uint8_t> KdForest::serialize() const {
    char* buf = nullptr;
    std::size_t size = 0;
    FILE* f = open_memstream(&buf, &size);
    if (!f) throw NumericalError("kd-tree forest: cannot open a memory stream");
    impl_->forest->saveIndex(f);
    std::fclose(f);
    std::vector<std::uint8_t> out(reinterpret_cast<std::uint8_t*>(buf),
                                  reinterpret_cast<std::uint8_t*>(buf) + size);
    std::free(buf);
    return out;
}

void KdForest::nearest(const float* query, int k, int checks, std::vector<std::size_t>& rows,
                       std::vector<float>& squared_distances) const {
    const std::size_t n = impl_->forest->size();
    const auto kk = std::size_t(std::clamp<std::size_t>(std::size_t(std::max(k, 1)), 1, n));
    rows.assign(kk, n);
    squared_distances.assign(kk, 0.0f);
    flann::Matrix<float> q(const_cast<float*>(query), 1, impl_->forest->veclen());
    flann::Matrix<std::size_t> qi(rows.data(), 1, kk);
    flann::Matrix<float> qd(squared_distances.data(), 1, kk);
    impl_->forest->knnSearch(q, qi, qd, kk, flann::SearchParams(checks));
    // Fewer than k found (a tiny forest): the unfilled slots keep n.
    std::size_t found = 0;
    while (found < kk && rows[found] < n) ++found;
    rows.resize(found);
    squared_distances.resize(found);
}

struct FloatKdTree::Impl {
    std::unique_ptr<Single> tree;
    std::size_t cols = 0;
};

FloatKdTree::FloatKdTree(const float* data, Eigen::Index rows, Eigen::Index cols)
    : impl_(std::make_unique<Impl>()) {
    impl_->tree = std::make_unique<Single>(matrix(data, rows, cols),
                                           flann::KDTreeSingleIndexParams(10));
    impl_->tree->buildIndex();
    impl_->cols = std::size_t(cols);
}

FloatKdTree::~FloatKdTree() = default;
FloatKdTree::FloatKdTree(FloatKdTree&&) noexcept = default;
FloatKdTree& FloatKdTree::operator=(FloatKdTree&&) noexcept = default;

std::vector<std::size_t> FloatKdTree::within(const float* query, double radius) const {
    std::vector<std::vector<std::size_t>> idx;
    std::vector<std::vector<float>> dist;
    flann::Matrix<float> q(const_cast<float*>(query), 1, impl_->cols);
    impl_->tree->radiusSearch(q, idx, dist, float(radius * radius),
                              flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED, 0.0f, false));
    std::vector<std::size_t> out = idx.front();
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace artisan
