#include "artisan/mesh/compute_vertex_normals.h"

#include <Eigen/Geometry>
#include <string>

#include "artisan/core/error.h"
#include "artisan/mesh/plane_fit.h"

namespace artisan {
namespace {

Eigen::Vector3d to_eigen(const Mesh::Point& p) { return {p[0], p[1], p[2]}; }

/// Area-weighted normal of the faces around `vh` (length = twice the area; may
/// be zero).
Eigen::Vector3d face_normal_sum(const Mesh& mesh, Mesh::VertexHandle vh) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (auto fh : mesh.vf_range(vh)) {
        auto it = mesh.cfv_begin(fh);
        Eigen::Vector3d a = to_eigen(mesh.point(*it++));
        Eigen::Vector3d b = to_eigen(mesh.point(*it++));
        Eigen::Vector3d c = to_eigen(mesh.point(*it));
        sum += (b - a).cross(c - a);
    }
    return sum;
}

}  // namespace

Normals3 compute_vertex_normals(const Mesh& mesh) {
    Normals3 N(static_cast<Eigen::Index>(mesh.n_vertices()), 3);
    for (auto vh : mesh.vertices()) {
        const Eigen::Vector3d orient = face_normal_sum(mesh, vh);
        PlaneFit fit(to_eigen(mesh.point(vh)));
        for (auto nb : mesh.vv_range(vh)) fit.add(to_eigen(mesh.point(nb)));
        Eigen::Vector3d n = fit.normal().value_or(Eigen::Vector3d::Zero());
        if (n.squaredNorm() == 0 || orient.squaredNorm() == 0) {
            if (orient.squaredNorm() == 0)
                throw NumericalError("compute_vertex_normals: vertex " +
                                     std::to_string(vh.idx()) +
                                     " has no non-degenerate incident face");
            n = orient;
        }
        if (n.dot(orient) < 0) n = -n;
        N.row(vh.idx()) = n.normalized();
    }
    return N;
}

OrientedPoints make_oriented_points(const Mesh& mesh) {
    OrientedPoints op;
    op.points = mesh_vertices(mesh);
    op.normals = compute_vertex_normals(mesh);
    return op;
}

}  // namespace artisan
