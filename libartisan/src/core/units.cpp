#include "artisan/core/units.h"

namespace artisan {

std::optional<double> metres_per_unit(std::string_view name) {
    if (name == "m") return 1.0;
    if (name == "cm") return 0.01;
    if (name == "mm") return 0.001;
    if (name == "in") return 0.0254;
    if (name == "ft") return 0.3048;
    return std::nullopt;
}

std::string unit_names() { return "m|cm|mm|in|ft"; }

}  // namespace artisan
