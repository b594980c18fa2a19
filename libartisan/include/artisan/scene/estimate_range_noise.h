#pragma once
/// \file
/// The range noise of an organized scan against its sample spacing, measured
/// on the scan itself: along every row and column, the second difference of
/// three neighbouring points, taken along the middle point's line of sight,
/// is zero on a smooth surface (up to its curvature over two pixels) and has
/// variance 6 sigma^2 for independent range noise sigma. The root mean square
/// of the smallest 90 percent of them (scaled to a Gaussian's sigma), each
/// divided first by the lateral spacing of its three points, gives the noise
/// in units of the spacing robustly: depth edges, mixed pixels and corners
/// are a minority of the triples and fall in the largest tenth. A quantised
/// range counts as noise (it tilts normals as noise does).
#include "artisan/scene/grid_mesh.h"
#include "artisan/sensor/range_image.h"

namespace artisan {

/// Parameters of estimate_range_noise().
struct RangeNoiseParams {
    PixelRect roi;  ///< pixels measured; default the whole image
    /// A triple is used when both of its edges are at most this many times
    /// the lateral spacing: longer ones span a depth edge. Far above
    /// grid_mesh()'s 4, so that noise of several spacings (whose edges are
    /// about sqrt(2) sigma long) is measured whole and not cut off.
    double max_edge_ratio = 25.0;
};

/// What estimate_range_noise() measured.
struct RangeNoise {
    double sigma_m = 0;    ///< range noise along the line of sight, m (trimmed RMS)
    double spacing_m = 0;  ///< median lateral spacing of neighbouring pixels, m
    /// sigma / spacing, from the per-triple ratios (so that noise growing
    /// with range is weighed against the spacing at that range)
    double ratio = 0;
    Eigen::Index triples = 0;  ///< row and column triples measured; 0 = none
};

/// Measures the scan's range noise (see the file comment); rays start at
/// cloud.sensor_origin. A cloud without three neighbouring returns in a row
/// or column gives triples = 0 and zeros. \throws InputError for a region
/// outside the image or max_edge_ratio <= 0
RangeNoise estimate_range_noise(const OrganizedCloud& cloud,
                                const RangeNoiseParams& params = {});

}  // namespace artisan
