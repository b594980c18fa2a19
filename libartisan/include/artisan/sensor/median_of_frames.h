#pragma once
/// \file
/// Several frames of one view -> one range image by the per-pixel median (the
/// Artisan paper averages about ten frames of the Perceptron this way to
/// suppress range noise).
#include <vector>

#include "artisan/sensor/range_image.h"

namespace artisan {

/// Per pixel, the median of the frames' valid ranges (for an even count, the
/// mean of the two middle values); a pixel is valid when at least `min_valid`
/// frames have a return there (0 = more than half of the frames). Intensity,
/// when all frames have it, is the median too. \throws InputError if there are
/// no frames or their sensors' sizes differ
RangeImage median_of_frames(const std::vector<RangeImage>& frames,
                            int min_valid = 0);

}  // namespace artisan
