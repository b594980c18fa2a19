#include "artisan/match/spin_similarity.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {
namespace {

constexpr int kLanes = 8;

/// C from the six sums over the overlap (in double: the variances are
/// differences of large numbers).
double similarity_from_sums(double n, double sa, double sb, double saa,
                            double sbb, double sab,
                            const SpinSimilarityParams& p, double* r_out,
                            int* n_out) {
    const int N = int(std::lround(n));
    if (n_out) *n_out = N;
    if (r_out) *r_out = 0;
    if (N < std::max(p.min_overlap_bins, 4))
        return -std::numeric_limits<double>::infinity();
    const double va = n * saa - sa * sa, vb = n * sbb - sb * sb;
    if (!(va > 1e-12 * n * saa) || !(vb > 1e-12 * n * sbb))
        return -std::numeric_limits<double>::infinity();
    double r = (n * sab - sa * sb) / std::sqrt(va * vb);
    r = std::clamp(r, -1.0, 1.0);
    if (r_out) *r_out = r;
    // Negative correlation is no likeness: atanh of max(R, 0), so the square
    // does not reward anti-correlated images.
    const double z = std::atanh(std::min(std::max(r, 0.0), 1.0 - 1e-7));
    return z * z - p.lambda / double(N - 3);
}

/// Padded rows: values, squares and the 0/1 indicator of data (> 0).
struct Prepared {
    int rows = 0, stride = 0;
    std::vector<float> v, v2, ind;
    Prepared(const SpinStack& s, int stride_)
        : rows(int(s.rows())), stride(stride_) {
        const std::size_t n = std::size_t(rows) * std::size_t(stride);
        v.assign(n, 0.0f);
        v2.assign(n, 0.0f);
        ind.assign(n, 0.0f);
        for (int i = 0; i < rows; ++i)
            for (int k = 0; k < int(s.cols()); ++k) {
                const float x = s(i, k);
                const std::size_t o = std::size_t(i) * std::size_t(stride) + k;
                if (x > 0) {
                    v[o] = x;
                    v2[o] = x * x;
                    ind[o] = 1.0f;
                }
            }
    }
};

/// The six sums of one scene image against `count` consecutive model images
/// (rows of B starting at b0), in eight independent lanes each (vectorisable
/// without reassociation, so every code path gives the same result). One
/// dispatch per tile, not per pair.
__attribute__((target_clones("arch=x86-64-v3", "default"))) void tile_sums(
    const float* __restrict a, const float* __restrict a2,
    const float* __restrict ia, const float* __restrict b,
    const float* __restrict b2, const float* __restrict ib, int count,
    int stride, float* __restrict out) {
    for (int m = 0; m < count; ++m) {
        const std::size_t o = std::size_t(m) * std::size_t(stride);
        float n[kLanes] = {}, sa[kLanes] = {}, sb[kLanes] = {},
              saa[kLanes] = {}, sbb[kLanes] = {}, sab[kLanes] = {};
        for (int k = 0; k < stride; k += kLanes)
            for (int j = 0; j < kLanes; ++j) {
                const int q = k + j;
                const std::size_t p = o + std::size_t(q);
                n[j] += ia[q] * ib[p];
                sa[j] += a[q] * ib[p];
                saa[j] += a2[q] * ib[p];
                sb[j] += ia[q] * b[p];
                sbb[j] += ia[q] * b2[p];
                sab[j] += a[q] * b[p];
            }
        float t[6] = {};
        for (int j = 0; j < kLanes; ++j) {
            t[0] += n[j];
            t[1] += sa[j];
            t[2] += sb[j];
            t[3] += saa[j];
            t[4] += sbb[j];
            t[5] += sab[j];
        }
        for (int i = 0; i < 6; ++i) out[6 * m + i] = t[i];
    }
}

}  // namespace

SpinSimilarity spin_similarity(const float* a, const float* b, int bins,
                               const SpinSimilarityParams& params) {
    double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (int k = 0; k < bins; ++k)
        if (a[k] > 0 && b[k] > 0) {
            n += 1;
            sa += a[k];
            sb += b[k];
            saa += double(a[k]) * a[k];
            sbb += double(b[k]) * b[k];
            sab += double(a[k]) * b[k];
        }
    SpinSimilarity s;
    s.value = similarity_from_sums(n, sa, sb, saa, sbb, sab, params,
                                   &s.correlation, &s.overlap);
    return s;
}

SimilarityMatrix similarity_matrix(const SpinStack& scene,
                                   const SpinStack& model,
                                   const SpinSimilarityParams& params,
                                   int threads) {
    if (scene.cols() != model.cols())
        throw InputError("similarity_matrix: scene images have " +
                         std::to_string(scene.cols()) +
                         " bins and model images " +
                         std::to_string(model.cols()) +
                         ": stacks made with different image widths");
    const int bins = int(scene.cols());
    const int stride = (bins + 2 * kLanes - 1) / (2 * kLanes) * (2 * kLanes);
    const Prepared A(scene, stride), B(model, stride);
    SimilarityMatrix C(scene.rows(), model.rows());
    const int S = A.rows, M = B.rows;
    constexpr int kSceneBlock = 16, kModelTile = 64;
    const int blocks = (S + kSceneBlock - 1) / kSceneBlock;
    auto body = [&](const tbb::blocked_range<int>& r) {
        float sums[6 * kModelTile];
        for (int blk = r.begin(); blk < r.end(); ++blk) {
            const int s0 = blk * kSceneBlock,
                      s1 = std::min(S, s0 + kSceneBlock);
            for (int m0 = 0; m0 < M; m0 += kModelTile) {
                const int m1 = std::min(M, m0 + kModelTile);
                const std::size_t mo = std::size_t(m0) * stride;
                for (int s = s0; s < s1; ++s) {
                    const std::size_t so = std::size_t(s) * stride;
                    tile_sums(&A.v[so], &A.v2[so], &A.ind[so], &B.v[mo],
                              &B.v2[mo], &B.ind[mo], m1 - m0, stride, sums);
                    for (int m = m0; m < m1; ++m) {
                        const float* t = sums + 6 * (m - m0);
                        C(s, m) =
                            t[0] < float(std::max(params.min_overlap_bins, 4))
                                ? -std::numeric_limits<float>::infinity()
                                : float(similarity_from_sums(
                                      t[0], t[1], t[2], t[3], t[4], t[5],
                                      params, nullptr, nullptr));
                    }
                }
            }
        }
    };
    if (threads == 1) {
        body(tbb::blocked_range<int>(0, blocks));
    } else {
        tbb::task_arena arena(threads > 0 ? threads
                                          : tbb::task_arena::automatic);
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), body);
        });
    }
    return C;
}

}  // namespace artisan
