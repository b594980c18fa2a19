#pragma once
/// \file
/// Length units accepted at the edges (CLI, import). Inside artisan everything
/// is metres.
#include <optional>
#include <string>
#include <string_view>

namespace artisan {

/// Metres per one unit named `name` ("m", "cm", "mm", "in", "ft"); nullopt for
/// anything else.
std::optional<double> metres_per_unit(std::string_view name);

/// "m|cm|mm|in|ft": the accepted unit names, for help texts and error messages.
std::string unit_names();

/// Degrees to radians.
constexpr double deg_to_rad(double deg) {
    return deg * 3.14159265358979323846 / 180.0;
}
/// Radians to degrees.
constexpr double rad_to_deg(double rad) {
    return rad * 180.0 / 3.14159265358979323846;
}

}  // namespace artisan
