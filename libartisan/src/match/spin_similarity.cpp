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

/// C from the six sums over the overlap (evaluated in double; the batch path
/// accumulates the sums in float, so an image counts as constant over the
/// overlap when its variance is below 1e-5 of n * sum of squares, a tolerance
/// above float rounding, on both paths alike).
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
    if (!(va > 1e-5 * n * saa) || !(vb > 1e-5 * n * sbb))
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

/// The six sums of two scene images (x, y) against `count` consecutive model
/// images starting at b, in eight independent lanes each (vectorisable without
/// reassociation: the summation order is fixed, so results do not depend on
/// the thread count; the AVX2 clone fuses multiply-adds, so its last bits may
/// differ from the default clone's on a CPU without AVX2). The model image's
/// square and data indicator are formed on the fly, so each model bin is loaded
/// once for both scene images. One dispatch per tile, not per pair.
__attribute__((target_clones("arch=x86-64-v3", "default"))) void tile_sums(
    const float* __restrict xa, const float* __restrict xa2,
    const float* __restrict xi, const float* __restrict ya,
    const float* __restrict ya2, const float* __restrict yi,
    const float* __restrict b, int count, int stride, float* __restrict xout,
    float* __restrict yout) {
    for (int m = 0; m < count; ++m) {
        const float* __restrict bm = b + std::size_t(m) * std::size_t(stride);
        float xn[kLanes] = {}, xsa[kLanes] = {}, xsb[kLanes] = {},
              xsaa[kLanes] = {}, xsbb[kLanes] = {}, xsab[kLanes] = {};
        float yn[kLanes] = {}, ysa[kLanes] = {}, ysb[kLanes] = {},
              ysaa[kLanes] = {}, ysbb[kLanes] = {}, ysab[kLanes] = {};
        for (int k = 0; k < stride; k += kLanes)
            for (int j = 0; j < kLanes; ++j) {
                const int q = k + j;
                const float v = bm[q], v2 = v * v, iv = v > 0.0f ? 1.0f : 0.0f;
                xn[j] += xi[q] * iv;
                xsa[j] += xa[q] * iv;
                xsaa[j] += xa2[q] * iv;
                xsb[j] += xi[q] * v;
                xsbb[j] += xi[q] * v2;
                xsab[j] += xa[q] * v;
                yn[j] += yi[q] * iv;
                ysa[j] += ya[q] * iv;
                ysaa[j] += ya2[q] * iv;
                ysb[j] += yi[q] * v;
                ysbb[j] += yi[q] * v2;
                ysab[j] += ya[q] * v;
            }
        float tx[6] = {}, ty[6] = {};
        for (int j = 0; j < kLanes; ++j) {
            tx[0] += xn[j];
            tx[1] += xsa[j];
            tx[2] += xsb[j];
            tx[3] += xsaa[j];
            tx[4] += xsbb[j];
            tx[5] += xsab[j];
            ty[0] += yn[j];
            ty[1] += ysa[j];
            ty[2] += ysb[j];
            ty[3] += ysaa[j];
            ty[4] += ysbb[j];
            ty[5] += ysab[j];
        }
        for (int i = 0; i < 6; ++i) {
            xout[6 * m + i] = tx[i];
            yout[6 * m + i] = ty[i];
        }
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
    const float min_n = float(std::max(params.min_overlap_bins, 4));
    auto body = [&](const tbb::blocked_range<int>& r) {
        float xs[6 * kModelTile], ys[6 * kModelTile];
        for (int blk = r.begin(); blk < r.end(); ++blk) {
            const int s0 = blk * kSceneBlock,
                      s1 = std::min(S, s0 + kSceneBlock);
            for (int m0 = 0; m0 < M; m0 += kModelTile) {
                const int m1 = std::min(M, m0 + kModelTile);
                const std::size_t mo = std::size_t(m0) * stride;
                for (int s = s0; s < s1; s += 2) {
                    // Scene images in pairs; an odd last one is paired with
                    // itself (its second result is dropped).
                    const int t = std::min(s + 1, s1 - 1);
                    const std::size_t so = std::size_t(s) * stride,
                                      to = std::size_t(t) * stride;
                    tile_sums(&A.v[so], &A.v2[so], &A.ind[so], &A.v[to],
                              &A.v2[to], &A.ind[to], &B.v[mo], m1 - m0, stride,
                              xs, ys);
                    for (int pass = 0; pass < (t > s ? 2 : 1); ++pass) {
                        const float* sums = pass == 0 ? xs : ys;
                        const int row = pass == 0 ? s : t;
                        for (int m = m0; m < m1; ++m) {
                            const float* q = sums + 6 * (m - m0);
                            C(row, m) =
                                q[0] < min_n
                                    ? -std::numeric_limits<float>::infinity()
                                    : float(similarity_from_sums(
                                          q[0], q[1], q[2], q[3], q[4], q[5],
                                          params, nullptr, nullptr));
                        }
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
