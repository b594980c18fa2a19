#pragma once
/// \file
/// The median of a few values, as statistics defines it: the middle value,
/// or the mean of the middle two for an even count. Used wherever a handful
/// of models' resolutions stand for the library (choose_subsample(), the
/// recognizer's sampling and normal scale), so that they agree.
#include <algorithm>
#include <vector>

namespace artisan {

/// \returns the median of `values`; 0 when there are none
inline double median(std::vector<double> values) {
    const std::size_t n = values.size();
    if (n == 0) return 0;
    const auto hi = values.begin() + std::ptrdiff_t(n / 2);
    std::nth_element(values.begin(), hi, values.end());
    if (n % 2) return *hi;
    return 0.5 * (*hi + *std::max_element(values.begin(), hi));
}

}  // namespace artisan
