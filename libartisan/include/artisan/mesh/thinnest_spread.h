#pragma once
/// \file
/// How far a set of points is from flat: the RMS spread along its thinnest
/// principal direction (a flange's face alone: 0; its face, rim and hub: a
/// few millimetres).
#include <vector>

#include "artisan/core/types.h"

namespace artisan {

/// RMS spread of the rows `rows` of `X` along their thinnest direction, in
/// the units of X (0 = coplanar; fewer than 3 rows count as coplanar).
double thinnest_spread(const Points3& X, const std::vector<int>& rows);

}  // namespace artisan
