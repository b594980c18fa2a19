#pragma once
/// \file
/// Region of interest, sub-sampling and the grid mesh of an organized cloud.
#include "artisan/scene/scene_surface.h"
#include "artisan/sensor/range_image.h"

namespace artisan {

/// A rectangle of pixels: columns x0 <= u < x1, rows y0 <= v < y1. x1 = 0 or y1
/// = 0 means "to the image's edge".
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// `roi` with x1 = 0 and y1 = 0 replaced by the image's edges. \throws
/// InputError naming the rectangle when it is empty or not inside the
/// width x height image
PixelRect resolve_roi(const PixelRect& roi, int width, int height);

/// Parameters of grid_mesh().
struct GridMeshParams {
    PixelRect roi;      ///< region of interest; default the whole image
    int subsample = 1;  ///< keep every k-th row and column of the region
    double max_edge_ratio =
        4.0;  ///< an edge between neighbouring pixels is kept when it is at
              ///< most this many times r * dtheta (r the nearer range, dtheta
              ///< the angle between the two rays); longer edges span a range
              ///< discontinuity. 4 keeps surfaces seen up to ~75 deg incidence
};

/// Each valid pixel of the region becomes a vertex; each 2 x 2 block of valid
/// pixels gives two triangles over its shorter diagonal; a triangle is made
/// only if its three edges pass the max_edge_ratio test, so no triangle spans a
/// range discontinuity. Ranges and rays are seen from cloud.sensor_origin
/// (copied to the surface), and faces are wound so their normals face it.
/// Vertices used by no face are dropped. \throws InputError for an empty or
/// out-of-image region, subsample < 1, or ratio <= 0
SceneSurface grid_mesh(const OrganizedCloud& cloud,
                       const GridMeshParams& params = {});

}  // namespace artisan
