#include "artisan/mesh/clean_triangle_soup.h"

#include <Eigen/Geometry>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {
namespace {

struct KeyHash {
    std::size_t operator()(const std::array<double, 3>& k) const noexcept {
        std::size_t h = 1469598103934665603ull;
        for (double d : k) {
            if (d == 0.0) d = 0.0;  // +0 and -0 are the same point
            std::uint64_t bits;
            std::memcpy(&bits, &d, sizeof bits);
            h = (h ^ bits) * 1099511628211ull;
        }
        return h;
    }
};

/// Representative index for each vertex after welding.
std::vector<int> weld(const Points3& V, double tol, std::size_t& merged) {
    const auto n = static_cast<std::size_t>(V.rows());
    std::vector<int> rep(n);
    merged = 0;
    if (tol <= 0) {
        std::unordered_map<std::array<double, 3>, int, KeyHash> seen;
        seen.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            std::array<double, 3> k = {V(i, 0) + 0.0, V(i, 1) + 0.0,
                                       V(i, 2) + 0.0};
            auto [it, fresh] = seen.emplace(k, static_cast<int>(i));
            rep[i] = it->second;
            if (!fresh) ++merged;
        }
        return rep;
    }
    // Grid of cell size tol; a vertex merges into the first earlier vertex
    // within tol.
    std::map<std::array<long, 3>, std::vector<int>> grid;
    const double tol2 = tol * tol;
    for (std::size_t i = 0; i < n; ++i) {
        std::array<long, 3> c;
        for (int a = 0; a < 3; ++a)
            c[a] = static_cast<long>(std::floor(V(i, a) / tol));
        int found = -1;
        for (long dx = -1; dx <= 1 && found < 0; ++dx)
            for (long dy = -1; dy <= 1 && found < 0; ++dy)
                for (long dz = -1; dz <= 1 && found < 0; ++dz) {
                    auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
                    if (it == grid.end()) continue;
                    for (int j : it->second)
                        if ((V.row(i) - V.row(j)).squaredNorm() <= tol2) {
                            found = j;
                            break;
                        }
                }
        if (found >= 0) {
            rep[i] = found;
            ++merged;
        } else {
            rep[i] = static_cast<int>(i);
            grid[c].push_back(static_cast<int>(i));
        }
    }
    return rep;
}

}  // namespace

CleanResult clean_triangle_soup(const Points3& vertices, const Faces3& faces,
                                const CleanParams& params) {
    CleanResult out;
    CleanReport& r = out.report;
    r.input_vertices = static_cast<std::size_t>(vertices.rows());
    r.input_faces = static_cast<std::size_t>(faces.rows());
    for (Eigen::Index i = 0; i < vertices.rows(); ++i)
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(vertices(i, a)))
                throw InputError("vertex " + std::to_string(i) +
                                 " has a non-finite coordinate (" +
                                 std::to_string(vertices(i, a)) + ")");
    const int nv = static_cast<int>(vertices.rows());
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            if (faces(f, k) < 0 || faces(f, k) >= nv)
                throw InputError(
                    "face " + std::to_string(f) + " refers to vertex " +
                    std::to_string(faces(f, k)) + ", but there are " +
                    std::to_string(nv) + " vertices");

    std::vector<int> rep =
        weld(vertices, params.weld_tolerance_m, r.merged_vertices);

    // Degenerate and duplicate faces.
    std::vector<std::array<int, 3>> kept;
    kept.reserve(static_cast<std::size_t>(faces.rows()));
    std::set<std::array<int, 3>> seen;
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
        std::array<int, 3> t = {rep[faces(f, 0)], rep[faces(f, 1)],
                                rep[faces(f, 2)]};
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
            ++r.degenerate_faces;
            continue;
        }
        Eigen::Vector3d a = vertices.row(t[0]), b = vertices.row(t[1]),
                        c = vertices.row(t[2]);
        double area = 0.5 * (b - a).cross(c - a).norm();
        double longest2 =
            std::max({(b - a).squaredNorm(), (c - b).squaredNorm(),
                      (a - c).squaredNorm()});
        // Zero area: below the floating-point noise of the longest edge (or the
        // user's floor).
        if (area <= params.min_face_area_sq_m || area <= 1e-12 * longest2) {
            ++r.degenerate_faces;
            continue;
        }
        std::array<int, 3> key = t;
        std::sort(key.begin(), key.end());
        if (!seen.insert(key).second) {
            ++r.duplicate_faces;
            continue;
        }
        kept.push_back(t);
    }

    // Compact referenced vertices, then add faces; faces OpenMesh refuses are
    // non-manifold.
    std::vector<int> new_index(static_cast<std::size_t>(nv), -1);
    Mesh& mesh = out.mesh;
    std::vector<Mesh::VertexHandle> handles;
    for (const auto& t : kept)
        for (int v : t)
            if (new_index[v] < 0) {
                new_index[v] = static_cast<int>(handles.size());
                handles.push_back(mesh.add_vertex(Mesh::Point(
                    vertices(v, 0), vertices(v, 1), vertices(v, 2))));
            }
    const bool was_enabled = omerr().is_enabled();
    omerr().disable();  // OpenMesh prints "complex edge" for each refused face;
                        // we count them
    for (const auto& t : kept) {
        auto h =
            mesh.add_face(handles[new_index[t[0]]], handles[new_index[t[1]]],
                          handles[new_index[t[2]]]);
        if (!h.is_valid()) ++r.non_manifold_faces;
    }
    if (was_enabled) omerr().enable();
    // Vertices left isolated by refused faces.
    std::size_t isolated = 0;
    for (auto vh : mesh.vertices())
        if (mesh.is_isolated(vh)) {
            mesh.request_vertex_status();
            mesh.delete_vertex(vh, false);
            ++isolated;
        }
    if (isolated) {
        mesh.request_face_status();
        mesh.request_edge_status();
        mesh.garbage_collection();
    }
    std::size_t referenced = 0;
    for (int v = 0; v < nv; ++v)
        if (rep[v] == v) ++referenced;  // distinct positions
    r.unreferenced_vertices = referenced - handles.size() + isolated;
    r.output_vertices = mesh.n_vertices();
    r.output_faces = mesh.n_faces();
    return out;
}

}  // namespace artisan
