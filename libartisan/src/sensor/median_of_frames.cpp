#include "artisan/sensor/median_of_frames.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "artisan/core/error.h"

namespace artisan {
namespace {

/// Median of values (reordered in place); mean of the two middle ones for an
/// even count. \pre !values.empty()
float median(std::vector<float>& values) {
    const std::size_t n = values.size(), mid = n / 2;
    std::nth_element(values.begin(), values.begin() + mid, values.end());
    const float upper = values[mid];
    if (n % 2 == 1) return upper;
    const float lower = *std::max_element(values.begin(), values.begin() + mid);
    return float((double(lower) + double(upper)) / 2);
}

}  // namespace

RangeImage median_of_frames(const std::vector<RangeImage>& frames,
                            int min_valid) {
    if (frames.empty()) throw InputError("median_of_frames: no frames");
    if (min_valid < 0)
        throw InputError("median_of_frames: min_valid must be >= 0, got " +
                         std::to_string(min_valid));
    const int w = frames[0].width(), h = frames[0].height();
    const std::size_t n = std::size_t(w) * std::size_t(h);
    bool all_intensity = true;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const RangeImage& fr = frames[f];
        if (fr.width() != w || fr.height() != h)
            throw InputError("median_of_frames: frame " + std::to_string(f) +
                             " is " + std::to_string(fr.width()) + "x" +
                             std::to_string(fr.height()) + ", frame 0 is " +
                             std::to_string(w) + "x" + std::to_string(h));
        if (fr.range_m.size() != n)
            throw InputError("median_of_frames: frame " + std::to_string(f) +
                             " has " + std::to_string(fr.range_m.size()) +
                             " ranges, expected " + std::to_string(n));
        if (!fr.intensity.empty() && fr.intensity.size() != n)
            throw InputError("median_of_frames: frame " + std::to_string(f) +
                             " has " + std::to_string(fr.intensity.size()) +
                             " intensities, expected " + std::to_string(n));
        all_intensity = all_intensity && !fr.intensity.empty();
    }
    const std::size_t need =
        min_valid > 0 ? std::size_t(min_valid) : frames.size() / 2 + 1;

    RangeImage out = RangeImage::empty(frames[0].sensor);
    out.sensor_to_world = frames[0].sensor_to_world;
    if (all_intensity) out.intensity.assign(n, 0.0f);
    std::vector<float> ranges, intensities;
    ranges.reserve(frames.size());
    intensities.reserve(frames.size());
    for (std::size_t i = 0; i < n; ++i) {
        ranges.clear();
        intensities.clear();
        for (const RangeImage& fr : frames) {
            if (!std::isfinite(fr.range_m[i])) continue;
            ranges.push_back(fr.range_m[i]);
            if (all_intensity) intensities.push_back(fr.intensity[i]);
        }
        if (ranges.empty() || ranges.size() < need) continue;
        out.range_m[i] = median(ranges);
        if (all_intensity) out.intensity[i] = median(intensities);
    }
    return out;
}

}  // namespace artisan
