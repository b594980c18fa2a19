#include "artisan/mesh/mesh.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {

Points3 mesh_vertices(const Mesh& mesh) {
    Points3 V(static_cast<Eigen::Index>(mesh.n_vertices()), 3);
    for (auto vh : mesh.vertices()) {
        const auto& p = mesh.point(vh);
        V.row(vh.idx()) << p[0], p[1], p[2];
    }
    return V;
}

Faces3 mesh_faces(const Mesh& mesh) {
    Faces3 F(static_cast<Eigen::Index>(mesh.n_faces()), 3);
    for (auto fh : mesh.faces()) {
        int k = 0;
        for (auto vh : mesh.fv_range(fh)) F(fh.idx(), k++) = vh.idx();
    }
    return F;
}

Mesh mesh_from_arrays(const Points3& vertices, const Faces3& faces) {
    Mesh mesh;
    mesh.reserve(static_cast<size_t>(vertices.rows()),
                 static_cast<size_t>(faces.rows()) * 3 / 2,
                 static_cast<size_t>(faces.rows()));
    std::vector<Mesh::VertexHandle> vh(static_cast<size_t>(vertices.rows()));
    for (Eigen::Index i = 0; i < vertices.rows(); ++i)
        vh[static_cast<size_t>(i)] = mesh.add_vertex(
            Mesh::Point(vertices(i, 0), vertices(i, 1), vertices(i, 2)));
    const int n = static_cast<int>(vertices.rows());
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
        int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
        if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n)
            throw InputError("mesh_from_arrays: face " + std::to_string(f) +
                             " has a vertex index outside [0, " +
                             std::to_string(n) + ")");
        auto h = mesh.add_face(vh[a], vh[b], vh[c]);
        if (!h.is_valid())
            throw InputError(
                "mesh_from_arrays: face " + std::to_string(f) +
                " makes the mesh non-manifold or repeats a vertex");
    }
    return mesh;
}

Box3 bounding_box(const Mesh& mesh) {
    Box3 box;
    if (mesh.n_vertices() == 0) return box;
    box.min =
        Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    box.max = -box.min;
    for (auto vh : mesh.vertices()) {
        const auto& p = mesh.point(vh);
        Eigen::Vector3d q(p[0], p[1], p[2]);
        box.min = box.min.cwiseMin(q);
        box.max = box.max.cwiseMax(q);
    }
    return box;
}

double surface_area(const Mesh& mesh) {
    double area = 0;
    for (auto fh : mesh.faces()) {
        auto it = mesh.cfv_begin(fh);
        const auto a = mesh.point(*it++);
        const auto b = mesh.point(*it++);
        const auto c = mesh.point(*it);
        area += 0.5 * ((b - a) % (c - a)).norm();
    }
    return area;
}

double mesh_diameter(const Mesh& mesh) {
    Points3 V = mesh_vertices(mesh);
    const Eigen::Index n = V.rows();
    if (n < 2) return 0.0;
    double best = 0;
    if (n <= 4096) {
        for (Eigen::Index i = 0; i < n; ++i)
            for (Eigen::Index j = i + 1; j < n; ++j)
                best = std::max(best, (V.row(i) - V.row(j)).squaredNorm());
        return std::sqrt(best);
    }
    // Extreme points along many directions (Fibonacci sphere), then exact among
    // those.
    std::vector<Eigen::Index> extreme;
    const int k = 64;
    for (int d = 0; d < k; ++d) {
        double z = 1.0 - (2.0 * d + 1.0) / k, r = std::sqrt(1 - z * z),
               phi = d * 2.399963229728653;
        Eigen::Vector3d dir(r * std::cos(phi), r * std::sin(phi), z);
        Eigen::Index imin = 0, imax = 0;
        Eigen::VectorXd proj = V * dir;
        proj.minCoeff(&imin);
        proj.maxCoeff(&imax);
        extreme.push_back(imin);
        extreme.push_back(imax);
    }
    for (size_t i = 0; i < extreme.size(); ++i)
        for (size_t j = i + 1; j < extreme.size(); ++j)
            best = std::max(
                best, (V.row(extreme[i]) - V.row(extreme[j])).squaredNorm());
    return std::sqrt(best);
}

}  // namespace artisan
