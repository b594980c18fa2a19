// The simulated scanner's ray caster: a CGAL AABB tree over the scene's
// triangles (world frame) answering first-hit ray queries. The only file of the
// sensor module that includes CGAL; everything crosses the boundary as Eigen
// types (see ray_caster.h).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "artisan/core/error.h"
#include "ray_caster.h"

namespace artisan::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIt>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

Eigen::Vector3d to_eigen(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

struct RayCaster::Impl {
    std::vector<Triangle> triangles;
    std::vector<int> object;  // per triangle: scene index
    std::vector<int> face;    // per triangle: face idx in the object's mesh
    std::vector<Eigen::Vector3d> a;       // per triangle: first vertex
    std::vector<Eigen::Vector3d> normal;  // per triangle: unit normal
    Tree tree;
};

RayCaster::RayCaster(const std::vector<SceneObject>& scene)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    for (std::size_t k = 0; k < scene.size(); ++k) {
        const SceneObject& obj = scene[k];
        for (auto fh : obj.mesh.faces()) {
            Eigen::Vector3d p[3];
            int i = 0;
            for (auto vh : obj.mesh.fv_range(fh)) {
                if (i == 3) break;
                const auto& q = obj.mesh.point(vh);
                p[i++] = obj.model_to_world * Eigen::Vector3d(q[0], q[1], q[2]);
            }
            if (i != 3) continue;
            const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
            const double len = n.norm();
            if (!(len > 0) || !std::isfinite(len)) continue;  // degenerate
            m.triangles.emplace_back(K::Point_3(p[0].x(), p[0].y(), p[0].z()),
                                     K::Point_3(p[1].x(), p[1].y(), p[1].z()),
                                     K::Point_3(p[2].x(), p[2].y(), p[2].z()));
            m.object.push_back(static_cast<int>(k));
            m.face.push_back(fh.idx());
            m.a.push_back(p[0]);
            m.normal.push_back(n / len);
        }
    }
    if (m.triangles.empty())
        throw InputError(
            "simulate_scan: the scene has no non-degenerate triangle "
            "(every SceneObject.mesh is empty)");
    m.tree.insert(m.triangles.cbegin(), m.triangles.cend());
    m.tree.build();  // explicit: lazy building in a const query is not
                     // something to rely on from several threads
}

RayCaster::~RayCaster() = default;

RayCaster::Hit RayCaster::cast(const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& dir) const {
    const Impl& m = *impl_;
    Hit hit;
    const double dlen = dir.norm();
    if (!(dlen > 0)) return hit;
    const Eigen::Vector3d d = dir / dlen;
    const K::Ray_3 ray(K::Point_3(origin.x(), origin.y(), origin.z()),
                       K::Vector_3(d.x(), d.y(), d.z()));
    const auto result = m.tree.first_intersection(ray);
    if (!result) return hit;
    const auto index =
        static_cast<std::size_t>(result->second - m.triangles.cbegin());
    double t = std::numeric_limits<double>::quiet_NaN();
    if (const K::Point_3* p = boost::get<K::Point_3>(&result->first)) {
        // Distance from the triangle's plane (more accurate than the
        // constructed point), falling back to the point for grazing rays.
        const double dn = m.normal[index].dot(d);
        if (std::abs(dn) > 1e-12)
            t = m.normal[index].dot(m.a[index] - origin) / dn;
        else
            t = (to_eigen(*p) - origin).dot(d);
    } else if (const K::Segment_3* s =
                   boost::get<K::Segment_3>(&result->first)) {
        // The ray lies in the triangle's plane: first point of the overlap.
        t = std::min((to_eigen(s->source()) - origin).dot(d),
                     (to_eigen(s->target()) - origin).dot(d));
    }
    if (!std::isfinite(t)) return hit;
    hit.hit = true;
    hit.t = std::max(t, 0.0);
    hit.object = m.object[index];
    hit.face = m.face[index];
    hit.normal = m.normal[index];
    return hit;
}

}  // namespace artisan::detail
