#pragma once
/// \file
/// Grouping geometrically consistent correspondences (Johnson and Hebert, PAMI
/// 1999, section 4.3). Each correspondence seeds a group; others join, most
/// similar first, while their distance D_gc to every member stays below the
/// threshold, where
///
///   D_gc = d_gc / (1 - exp(-L / gamma)),  L = mean spin-map length
///
/// so pairs far apart (large L, a well-conditioned pose) are favoured over
/// close ones. Groups are returned largest first, duplicates removed.
#include <vector>

#include "artisan/match/correspondences.h"

namespace artisan {

/// Parameters of group_correspondences().
struct GroupingParams {
    double threshold = 0.25;  ///< D_gc below this joins a group
    /// gamma in units of the model's mesh resolution: pairs closer than a few
    /// resolutions say little about the pose.
    double gamma_resolutions = 4.0;
    int min_group_size = 3;  ///< smaller groups give no pose
    int max_groups = 96;     ///< keep at most this many (largest) groups
};

/// Groups of one model's correspondences, as indices into `list`, largest
/// first. `resolution_m` is the model's mesh resolution.
std::vector<std::vector<int>> group_correspondences(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, double resolution_m,
    const GroupingParams& params = {});

}  // namespace artisan
