// The parts of remesh_isotropic.h that need no CGAL.
#include <cmath>
#include <string>

#include "artisan/core/error.h"
#include "artisan/mesh/remesh_isotropic.h"

namespace artisan {

double default_target_edge_length(const Mesh& mesh, int target_vertices) {
    if (target_vertices < 4)
        throw InputError("target_vertices must be >= 4, got " +
                         std::to_string(target_vertices));
    const double area = surface_area(mesh);
    if (!(area > 0))
        throw InputError("default_target_edge_length: the mesh has zero area");
    return std::sqrt(2.0 * area / (std::sqrt(3.0) * target_vertices));
}

}  // namespace artisan
