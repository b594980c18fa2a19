#pragma once
/// \file
/// Edge-length statistics of a mesh; the median is the mesh resolution of
/// Johnson and Hebert.
#include <cstddef>

#include "artisan/mesh/mesh.h"

namespace artisan {

/// Statistics over all edges of a mesh, metres.
struct EdgeLengthStats {
    std::size_t count = 0;  ///< number of edges
    double mean_m = 0;      ///< mean edge length
    double stddev_m = 0;    ///< population standard deviation
    double min_m = 0;       ///< shortest edge
    double max_m = 0;       ///< longest edge
    double median_m = 0;    ///< median edge length: the mesh resolution
    /// Coefficient of variation stddev/mean (0 for an empty mesh).
    double relative_stddev() const {
        return mean_m > 0 ? stddev_m / mean_m : 0.0;
    }
};

/// Computes EdgeLengthStats over every edge of `mesh`.
EdgeLengthStats edge_length_stats(const Mesh& mesh);

}  // namespace artisan
