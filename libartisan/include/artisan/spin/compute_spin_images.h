#pragma once
/// \file
/// Spin images of oriented points (Johnson and Hebert, "Using Spin Images for
/// Efficient Object Recognition in Cluttered 3D Scenes", PAMI 21(5), 1999).
///
/// For an oriented point (p, n) and a surface point x:
///   alpha = sqrt(|x - p|^2 - (n . (x - p))^2)   (distance from the normal
///   line) beta  = n . (x - p)                          (height above the
///   tangent plane)
/// With bin size b and width w, x falls at the continuous bin coordinates
///   col = alpha / b,   row = (w*b/2 - beta) / b
/// and is spread bilinearly over the four bins (i, j), (i, j+1), (i+1, j),
/// (i+1, j+1) with i = floor(row), j = floor(col) (as in Johnson's thesis, a
/// point at exactly row = i, col = j adds 1 to bin (i, j)); weight that falls
/// outside the w x w image is dropped. Points with -1 < row < w and col < w
/// contribute, so the image is a continuous function of the surface points at
/// all four edges (Johnson's rule, 0 <= row, has a jump at the top edge: a ring
/// of points exactly at beta = w*b/2 flips in and out with rounding). Points
/// whose normal makes an angle > support angle with n do not contribute. p
/// itself contributes too.
#include <memory>

#include "artisan/core/types.h"
#include "artisan/mesh/oriented_points.h"
#include "artisan/spin/spin_image_params.h"

namespace artisan {

/// Computes spin images repeatedly against one fixed set of surface points.
/// Construction builds a uniform grid over the surface points (cell = support
/// radius) so each image visits only the points near its cylinder. Thread-safe
/// for concurrent compute() calls.
class SpinImageGenerator {
public:
    /// \param surface the points that fill the images (usually all vertices of
    /// the mesh) \param params resolved parameters (bin_size_m > 0) \throws
    /// InputError on bad parameters or mismatched points/normals
    SpinImageGenerator(const OrientedPoints& surface,
                       const SpinImageParams& params);
    ~SpinImageGenerator();
    SpinImageGenerator(SpinImageGenerator&&) noexcept;
    SpinImageGenerator& operator=(SpinImageGenerator&&) noexcept;

    /// One image (w*w floats, row-major) for basis point (p, n) into `out`.
    void compute(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                 float* out) const;

    /// Images for all `bases`, #B by w*w, in parallel (TBB). `threads` = 0 uses
    /// all cores. The result does not depend on the thread count.
    SpinStack compute_stack(const OrientedPoints& bases, int threads = 0) const;

    /// Neighbour points visited (inside the search box) by the last
    /// compute_stack(), for throughput figures.
    std::size_t last_visits() const;

    const SpinImageParams& params() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One-off: spin images of every point of `bases` against `surface`, #B by w*w.
/// \throws InputError on bad parameters (bin_size_m must be resolved, > 0)
SpinStack compute_spin_images(const OrientedPoints& bases,
                              const OrientedPoints& surface,
                              const SpinImageParams& params, int threads = 0);

}  // namespace artisan
