#pragma once
/// \file
/// A scan's range and intensity as pictures, one pixel per scan pixel: what
/// `artisan process --png` shows side by side and `artisan serve` sends.
#include "artisan/sensor/range_image.h"
#include "common/png_canvas.h"

namespace artisan::tools {

struct ScanPictures {
    PngCanvas range;      ///< near = bright (255), far = dim (40)
    PngCanvas intensity;  ///< square root of the intensity; 1 / range^2 without one
};

/// The pictures of an organized cloud (its ranges from its sensor origin);
/// pixels without a return are dark blue.
ScanPictures scan_pictures(const OrganizedCloud& cloud);

}  // namespace artisan::tools
