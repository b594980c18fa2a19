// Built when ARTISAN_WITH_CGAL is OFF: remeshing and Hausdorff distance are
// unavailable.
#include "artisan/core/error.h"
#include "artisan/mesh/remesh_isotropic.h"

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

}  // namespace artisan
