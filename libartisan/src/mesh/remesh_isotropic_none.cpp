// Built when ARTISAN_WITH_CGAL is OFF: remeshing and Hausdorff distance are
// unavailable.
#include "artisan/core/error.h"
#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/mesh/surface_distance.h"

namespace artisan {

RemeshResult remesh_isotropic(const Mesh&, const RemeshParams&) {
    throw InputError(
        "remesh_isotropic: this build of artisan has no CGAL "
        "(ARTISAN_WITH_CGAL=OFF)");
}

double hausdorff_distance(const Mesh&, const Mesh&, double) {
    throw InputError(
        "hausdorff_distance: this build of artisan has no CGAL "
        "(ARTISAN_WITH_CGAL=OFF)");
}

std::vector<double> distances_to_surface(const Points3&, const Points3&, const Faces3&) {
    throw InputError(
        "distances_to_surface: this build of artisan has no CGAL "
        "(ARTISAN_WITH_CGAL=OFF)");
}

}  // namespace artisan
