#include "artisan/spin/refit_normals.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "artisan/core/error.h"
#include "artisan/mesh/plane_fit.h"
#include "artisan/search/kd_tree.h"

namespace artisan {

OrientedPoints refit_normals(const OrientedPoints& points,
                             const RefitNormalsParams& P) {
    if (!(P.radius_m > 0))
        throw InputError("refit_normals: radius must be > 0, got " +
                         std::to_string(P.radius_m));
    if (points.normals.rows() != points.points.rows())
        throw InputError("refit_normals: points and normals differ in number");
    OrientedPoints out = points;
    if (points.size() == 0) return out;
    const KdTree tree(points.points);
    tbb::task_arena arena(P.threads > 0 ? P.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(Eigen::Index(0), points.size(), [&](Eigen::Index v) {
            const Eigen::Vector3d p = points.points.row(v).transpose();
            PlaneFit fit(p);
            for (const Neighbor& nb : tree.radius(p, P.radius_m))
                if (nb.index != v) fit.add(points.points.row(nb.index).transpose());
            const auto n = fit.normal();
            if (!n) return;
            const Eigen::Vector3d given = points.normals.row(v).transpose();
            out.normals.row(v) = (n->dot(given) < 0 ? -*n : *n).normalized().transpose();
        });
    });
    return out;
}

}  // namespace artisan
