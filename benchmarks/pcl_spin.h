#pragma once
/// \file
/// PCL 1.13 pcl::SpinImageEstimation<PointXYZ, Normal, Histogram<(w+1)(2w+1)>>
/// on artisan's points and normals, for the side-by-side benchmarks. Built only
/// when PCL is found (ARTISAN_BENCH_WITH_PCL); PCL's types stay in
/// pcl_spin.cpp.
///
/// How PCL's parameters map onto artisan's SpinImageParams (read from
/// /usr/include/pcl-1.13/pcl/features/impl/spin_image.hpp, computeSiForPoint):
///
///   PCL (rectangular, non-angular)            artisan
///   ---------------------------------------
///   ----------------------------------------------- image_width W
///   (setImageWidth, default 8)  image_width_bins w bin = search_radius / W /
///   sqrt(2)         bin_size_m b alpha in [0, W*bin) alpha in [0, w*b) beta in
///   (-W*bin, W*bin)  (height 2 W bin) beta in [-w*b/2, w*b/2)  (height w b;
///   points up
///                                             to one bin above the top edge
///                                             spread into it)
///   image (W+1) x (2W+1) = Histogram<N>       image w x w (bilinear weight
///   past an edge dropped) neighbours = radiusSearch(search_radius)  neighbours
///   = grid cells meeting the ball of
///                (kd-tree, FLANN, unsorted)   radius sqrt(w^2 + (w/2)^2) b
///                around p
///   setSupportAngle(cos): keeps |n.n_i| >=    support_angle_deg: keeps n.n_i
///   >= cos(angle)
///                cos (opposite normals kept)  (opposite normals dropped)
///   the basis point itself is skipped         the basis point adds its weight
///   image divided by its sum                  raw bilinear counts
///   double arithmetic, Eigen::ArrayXXd        float, structure of arrays
///   min_pts_neighb (0 = off)                  (no equivalent)
///
/// So for artisan (w, b) the matching PCL configuration with the same bin and
/// the same radial support is W = w, search_radius = sqrt(2) w b: alpha ranges
/// and bin grids coincide, PCL's beta range is twice as tall (a superset), and
/// its search ball is sqrt(2)/sqrt(1.25) = 1.26x wider (about 1.6x the
/// neighbours on a surface). pcl_config_same_neighbourhood() instead matches
/// the search ball (same points gathered, bin within a few percent).
#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

#include "artisan/mesh/oriented_points.h"

namespace artisan::bench {

/// One PCL spin image configuration (plain numbers: usable without PCL).
struct PclSpinConfig {
    int image_width =
        8;  ///< PCL image_width W; instantiated: 5, 8, 10, 12, 15, 16, 20
    double search_radius_m =
        0.0;  ///< radiusSearch radius; PCL bin = radius / W / sqrt(2)
    double support_angle_cos =
        0;  ///< setSupportAngle(); 0 = PCL's "not applied"
    /// PCL's bin edge, metres.
    double bin_m() const {
        return search_radius_m / image_width / std::sqrt(2.0);
    }
    /// Histogram<N> size, (W+1)(2W+1).
    int histogram_size() const {
        return (image_width + 1) * (2 * image_width + 1);
    }
};

/// Radius of the ball artisan's grid query gathers for width w and bin b:
/// sqrt(w^2 + (w/2)^2) b.
inline double artisan_ball_radius_m(int w, double bin_m) {
    return std::sqrt(double(w) * w + 0.25 * double(w) * w) * bin_m;
}

/// Same bin b and same radial support w*b as artisan's (w, b, angle): W = w,
/// radius = sqrt(2) w b.
inline PclSpinConfig pcl_config_same_bin(int w, double bin_m,
                                         double support_angle_deg) {
    PclSpinConfig c;
    c.image_width = w;
    c.search_radius_m = std::sqrt(2.0) * w * bin_m;
    c.support_angle_cos = std::cos(support_angle_deg * M_PI / 180.0);
    return c;
}

/// Same search ball as artisan's grid query (radius sqrt(1.25) w b) with W =
/// round(R/(sqrt2 b)), so PCL's bin is within a few percent of b.
inline PclSpinConfig pcl_config_same_neighbourhood(int w, double bin_m,
                                                   double support_angle_deg) {
    PclSpinConfig c;
    c.search_radius_m = artisan_ball_radius_m(w, bin_m);
    c.image_width =
        int(std::lround(c.search_radius_m / bin_m / std::sqrt(2.0)));
    c.support_angle_cos = std::cos(support_angle_deg * M_PI / 180.0);
    return c;
}

#ifdef ARTISAN_BENCH_WITH_PCL
/// Result of one PCL run.
struct PclSpinRun {
    std::size_t images = 0;  ///< spin images computed (= basis indices)
    double seconds =
        0;  ///< wall time of SpinImageEstimation::compute() (one thread)
    double sum_of_all_bins =
        0;  ///< checksum of the output so nothing is optimised away
};

/// Holds the PCL clouds and a kd-tree over all surface points, built once (not
/// timed).
class PclSpinBench {
public:
    /// \param surface every point that fills the images (also the input cloud:
    /// PCL indexes
    ///        the normals of the surface with neighbour indices, so input and
    ///        surface coincide)
    explicit PclSpinBench(const OrientedPoints& surface);
    ~PclSpinBench();
    PclSpinBench(const PclSpinBench&) = delete;
    PclSpinBench& operator=(const PclSpinBench&) = delete;

    /// Spin images of the points `basis_indices` (setIndices) with `config`,
    /// timed.
    PclSpinRun run(const std::vector<int>& basis_indices,
                   const PclSpinConfig& config) const;

    /// Total points returned by radiusSearch(radius) over `basis_indices`
    /// (PCL's neighbour visits), and the time those searches alone take in
    /// `seconds`.
    std::size_t count_neighbours(const std::vector<int>& basis_indices,
                                 double radius_m,
                                 double* seconds = nullptr) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};
#endif  // ARTISAN_BENCH_WITH_PCL

}  // namespace artisan::bench
