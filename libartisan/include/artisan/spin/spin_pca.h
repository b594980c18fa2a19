#pragma once
/// \file
/// Principal components of spin images, for a compressed library index
/// (Johnson and Hebert's "spin-image compression"): each image is normalized
/// (mean removed, unit length), so that the squared distance between two
/// images is 2 (1 - R) with R their linear correlation over all bins; the
/// covariance of the normalized images is accumulated in one streaming pass
/// (so that millions of images need only a D x D matrix in memory, D = bins
/// per image), its leading eigenvectors are the basis, and an image's
/// projection onto S of them stands for it in nearest-neighbour search.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "artisan/core/types.h"

namespace artisan {

/// Projections of normalized images, one per row (row-major, contiguous).
using Projections = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The normalized copy of one image of `bins` floats: mean 0, length 1 (an
/// image with all bins equal gives all zeros).
Eigen::VectorXd normalize_spin_image(const float* image, Eigen::Index bins);

/// Sums of normalized images and of their outer products, in double
/// precision; add() in any order gives the same covariance up to rounding.
class SpinCovariance {
public:
    /// \throws InputError if bins < 1
    explicit SpinCovariance(Eigen::Index bins);
    /// Adds every row of `stack`. \throws InputError if its width is not bins
    void add(const SpinStack& stack);
    /// Adds the sums of another accumulator of the same width.
    void merge(const SpinCovariance& other);
    Eigen::Index bins() const { return bins_; }
    std::int64_t count() const { return count_; }
    Eigen::VectorXd mean() const;
    /// The covariance (1 / count) sum (x - mean)(x - mean)^T. \throws
    /// InputError when no image was added
    Eigen::MatrixXd covariance() const;

private:
    Eigen::Index bins_;
    std::int64_t count_ = 0;
    Eigen::VectorXd sum_;
    Eigen::MatrixXd outer_;  ///< upper triangle accumulated, mirrored on read
};

/// Parameters of fit_spin_pca().
struct SpinPcaParams {
    double energy = 0.95;  ///< keep the fewest components holding this share (0-1] of the variance
    int dims = 0;          ///< > 0: keep exactly this many instead
};

/// A basis of principal components.
struct SpinPca {
    Eigen::VectorXf mean;   ///< D: the mean normalized image
    Eigen::MatrixXf basis;  ///< S x D, rows the components, largest variance first
    std::vector<double> variances;  ///< all D eigenvalues, descending
    double energy = 0;      ///< share of the variance the S components hold
    int dims() const { return int(basis.rows()); }

    /// One image of D floats normalized and projected: S values.
    Eigen::VectorXf project(const float* image) const;
    /// Each row of `stack` normalized and projected: #rows x S.
    /// \throws InputError if its width is not D
    Eigen::MatrixXf project(const SpinStack& stack) const;
};

/// The principal components of the accumulated images (Eigen's
/// self-adjoint eigensolver on the D x D covariance). \throws InputError
/// when nothing was accumulated, energy is outside (0, 1] or dims exceeds D
SpinPca fit_spin_pca(const SpinCovariance& covariance, const SpinPcaParams& params = {});

}  // namespace artisan
