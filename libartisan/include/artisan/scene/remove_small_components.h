#pragma once
/// \file
/// Removal of small isolated patches.
#include "artisan/scene/scene_surface.h"

namespace artisan {

/// Removes the connected components (through mesh edges) with fewer than
/// `min_vertices` vertices. \returns the number of vertices removed
Eigen::Index remove_small_components(SceneSurface& surface, int min_vertices);

}  // namespace artisan
