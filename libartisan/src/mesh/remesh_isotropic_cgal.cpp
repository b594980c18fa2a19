// The only translation unit of libartisan that includes CGAL: isotropic
// remeshing, sharp-edge detection and the approximate Hausdorff distance.
// Everything crosses the boundary as artisan Mesh / Eigen types.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/mesh/surface_distance.h"

namespace artisan {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh to_cgal(const Mesh& mesh) {
    SurfaceMesh sm;
    sm.reserve(mesh.n_vertices(), mesh.n_edges(), mesh.n_faces());
    std::vector<SurfaceMesh::Vertex_index> vi;
    vi.reserve(mesh.n_vertices());
    for (auto vh : mesh.vertices()) {
        const auto& p = mesh.point(vh);
        vi.push_back(sm.add_vertex(K::Point_3(p[0], p[1], p[2])));
    }
    for (auto fh : mesh.faces()) {
        std::vector<SurfaceMesh::Vertex_index> f;
        for (auto vh : mesh.fv_range(fh))
            f.push_back(vi[static_cast<std::size_t>(vh.idx())]);
        if (sm.add_face(f) == SurfaceMesh::null_face())
            throw InputError(fmt::format(
                "remesh_isotropic: face {} is not manifold", fh.idx()));
    }
    return sm;
}

Mesh from_cgal(SurfaceMesh& sm) {
    sm.collect_garbage();
    Mesh mesh;
    std::vector<Mesh::VertexHandle> vh(sm.number_of_vertices());
    for (auto v : sm.vertices()) {
        const auto& p = sm.point(v);
        vh[static_cast<std::size_t>(v.idx())] =
            mesh.add_vertex(Mesh::Point(p.x(), p.y(), p.z()));
    }
    for (auto f : sm.faces()) {
        std::vector<Mesh::VertexHandle> ids;
        for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
            ids.push_back(vh[v.idx()]);
        if (!mesh.add_face(ids).is_valid())
            throw NumericalError(
                "remesh_isotropic: CGAL produced a non-manifold face");
    }
    return mesh;
}

/// Marks features and runs CGAL's isotropic remeshing on `sm` in place.
void run_remeshing(SurfaceMesh& sm, double target, const RemeshParams& params,
                   RemeshResult& result) {
    result.sharp_edges = 0;
    result.corner_vertices = 0;
    auto ecm = sm.add_property_map<SurfaceMesh::Edge_index, bool>(
                     "e:is_constrained", false)
                   .first;
    auto vcm = sm.add_property_map<SurfaceMesh::Vertex_index, bool>(
                     "v:is_constrained", false)
                   .first;
    if (params.protect_features) {
        PMP::detect_sharp_edges(sm, params.sharp_angle_deg, ecm);
        for (auto e : sm.edges())
            if (sm.is_border(e)) put(ecm, e, true);
        for (auto e : sm.edges())
            if (get(ecm, e)) ++result.sharp_edges;
        // Corners: vertices where the feature polylines end or branch stay
        // fixed.
        for (auto v : sm.vertices()) {
            int n = 0;
            for (auto h : CGAL::halfedges_around_target(sm.halfedge(v), sm))
                if (get(ecm, sm.edge(h))) ++n;
            if (n != 0 && n != 2) {
                put(vcm, v, true);
                ++result.corner_vertices;
            }
        }
    }
    try {
        PMP::isotropic_remeshing(
            faces(sm), target, sm,
            CGAL::parameters::number_of_iterations(
                static_cast<unsigned>(params.iterations))
                .number_of_relaxation_steps(
                    static_cast<unsigned>(params.relaxation_steps))
                .edge_is_constrained_map(ecm)
                .vertex_is_constrained_map(vcm)
                .protect_constraints(false)
                // Feature vertices must not slide along their polylines: with
                // relaxation on, CGAL moved vertices up to 1.4 edge lengths off
                // the CAD surface (samples).
                .relax_constraints(false));
    } catch (const std::exception& e) {
        throw NumericalError(std::string("remesh_isotropic: CGAL failed: ") +
                             e.what());
    }
}

}  // namespace

RemeshResult remesh_isotropic(const Mesh& mesh, const RemeshParams& params) {
    if (mesh.n_faces() == 0)
        throw InputError("remesh_isotropic: the mesh has no faces");
    if (params.iterations < 1)
        throw InputError(fmt::format(
            "RemeshParams.iterations must be >= 1, got {}", params.iterations));
    if (params.relaxation_steps < 0)
        throw InputError(
            fmt::format("RemeshParams.relaxation_steps must be >= 0, got {}",
                        params.relaxation_steps));
    if (!(params.sharp_angle_deg > 0 && params.sharp_angle_deg < 180))
        throw InputError(fmt::format(
            "RemeshParams.sharp_angle_deg must be in (0, 180), got {}",
            params.sharp_angle_deg));
    RemeshResult result;
    result.before = edge_length_stats(mesh);
    result.target_edge_m =
        params.target_edge_m > 0
            ? params.target_edge_m
            : default_target_edge_length(mesh, params.target_vertices);
    if (!std::isfinite(result.target_edge_m) || params.target_edge_m < 0)
        throw InputError(
            fmt::format("RemeshParams.target_edge_m must be >= 0 m, got {}",
                        params.target_edge_m));
    // Refuse targets that would explode the vertex count (a typo such as mm for
    // m).
    const double expected_vertices =
        2.0 * surface_area(mesh) /
        (std::sqrt(3.0) * result.target_edge_m * result.target_edge_m);
    if (expected_vertices > 5e6)
        throw InputError(
            fmt::format("remesh_isotropic: target edge {:.3g} m would give "
                        "about {:.3g} vertices (limit 5e6)",
                        result.target_edge_m, expected_vertices));

    const SurfaceMesh input = to_cgal(mesh);
    const bool refine =
        params.target_edge_m <= 0 && params.max_hausdorff_res > 0;
    for (int attempt = 0;; ++attempt) {
        SurfaceMesh sm = input;
        run_remeshing(sm, result.target_edge_m, params, result);
        const double spacing =
            params.hausdorff_spacing_res * result.target_edge_m;
        auto np =
            CGAL::parameters::use_grid_sampling(true).grid_spacing(spacing);
        result.hausdorff_m =
            PMP::approximate_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
                input, sm, np, np);
        if (!refine || attempt == 6 ||
            result.hausdorff_m <=
                params.max_hausdorff_res * result.target_edge_m) {
            result.mesh = from_cgal(sm);
            result.refinements = attempt;
            break;
        }
        const double next = result.target_edge_m * 0.85;
        if (2.0 * surface_area(mesh) / (std::sqrt(3.0) * next * next) > 5e6) {
            result.mesh =
                from_cgal(sm);  // refining further would pass the vertex limit
            result.refinements = attempt;
            break;
        }
        result.target_edge_m *= 0.85;
    }
    result.after = edge_length_stats(result.mesh);
    return result;
}

double hausdorff_distance(const Mesh& a, const Mesh& b,
                          double sample_spacing_m) {
    if (a.n_faces() == 0 || b.n_faces() == 0)
        throw InputError("hausdorff_distance: a mesh has no faces");
    if (!(sample_spacing_m > 0))
        throw InputError(fmt::format(
            "hausdorff_distance: sample spacing must be > 0 m, got {}",
            sample_spacing_m));
    SurfaceMesh sa = to_cgal(a), sb = to_cgal(b);
    auto np = CGAL::parameters::use_grid_sampling(true).grid_spacing(
        sample_spacing_m);
    return PMP::approximate_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
        sa, sb, np, np);
}

std::vector<double> distances_to_surface(const Points3& queries, const Points3& vertices,
                                         const Faces3& faces) {
    if (faces.rows() == 0) throw InputError("distances_to_surface: the surface has no triangles");
    if (faces.minCoeff() < 0 || faces.maxCoeff() >= vertices.rows())
        throw InputError("distances_to_surface: a face index is out of range");
    using Triangle = K::Triangle_3;
    using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
    using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
    auto point = [&](int v) {
        return K::Point_3(vertices(v, 0), vertices(v, 1), vertices(v, 2));
    };
    std::vector<Triangle> triangles;
    triangles.reserve(std::size_t(faces.rows()));
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
        const Triangle t(point(faces(f, 0)), point(faces(f, 1)), point(faces(f, 2)));
        if (!t.is_degenerate()) triangles.push_back(t);
    }
    if (triangles.empty())
        throw InputError("distances_to_surface: every triangle of the surface is degenerate");
    Tree tree(triangles.begin(), triangles.end());
    tree.accelerate_distance_queries();
    std::vector<double> d(std::size_t(queries.rows()));
    for (Eigen::Index i = 0; i < queries.rows(); ++i)
        d[std::size_t(i)] = std::sqrt(CGAL::to_double(
            tree.squared_distance(K::Point_3(queries(i, 0), queries(i, 1), queries(i, 2)))));
    return d;
}

}  // namespace artisan
