#pragma once
/// \file
/// The similarity of two spin images (Johnson and Hebert, PAMI 1999, eq. 3):
///
///   C(P, Q) = atanh(R)^2 - lambda / (N - 3)
///
/// where R is the linear correlation coefficient of the two images over the N
/// bins where both have data (both > 0; in a scene, clutter adds data the model
/// lacks and occlusion removes data it has, so only the overlap is compared).
/// atanh(R)^2 grows without bound as R -> 1 and its variance is about
/// 1 / (N - 3), so the second term penalises a high correlation that rests on
/// few bins. lambda weighs that penalty (the paper leaves it to the user); with
/// the default 3, R = 0.9 gives C = 1.74 over 10 bins and 2.11 over 60 bins,
/// so among images of equal correlation the one with more overlap wins, while
/// a real difference in R still dominates (R = 0.8 over 60 bins: C = 1.17).
/// See docs/modules/match.md.
#include "artisan/core/types.h"

namespace artisan {

/// Parameters of spin_similarity().
struct SpinSimilarityParams {
    double lambda = 3.0;  ///< weight of the overlap penalty lambda / (N - 3)
    int min_overlap_bins =
        10;  ///< fewer bins with data in both images: no similarity (-inf)
};

/// Similarity of one pair.
struct SpinSimilarity {
    double correlation = 0;  ///< R over the overlapping bins, in [-1, 1]
    int overlap = 0;         ///< N, bins where both images are > 0
    double value = 0;        ///< C; -infinity when N < min_overlap_bins or an
                             ///< image is constant over the overlap
};

/// Similarity of images `a` and `b` of `bins` floats each.
SpinSimilarity spin_similarity(const float* a, const float* b, int bins,
                               const SpinSimilarityParams& params = {});

/// #scene by #model similarities, row-major (row i = scene image i).
using SimilarityMatrix =
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// C for every pair: #scene by #model, row i = scene image i. Values of pairs
/// without similarity are -infinity. Both stacks must have the same width.
/// Blocked and vectorised (AVX2/FMA when the CPU has it, which may change the
/// last bits against a CPU without); `threads` = 0 uses all cores; the result
/// does not depend on the thread count.
/// \throws InputError if the widths differ
SimilarityMatrix similarity_matrix(const SpinStack& scene,
                                   const SpinStack& model,
                                   const SpinSimilarityParams& params = {},
                                   int threads = 0);

}  // namespace artisan
