#include "artisan/scene/scene_surface.h"

#include "artisan/mesh/plane_fit.h"

#include <algorithm>
#include <cmath>

namespace artisan {

VertexAdjacency vertex_adjacency(const SceneSurface& s) {
    const auto n = static_cast<std::size_t>(s.vertex_count());
    std::vector<std::int32_t> count(n + 1, 0);
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
        for (int k = 0; k < 3; ++k) count[std::size_t(s.faces(f, k)) + 1] += 2;
    VertexAdjacency a;
    a.offset.assign(n + 1, 0);
    for (std::size_t v = 0; v < n; ++v)
        a.offset[v + 1] = a.offset[v] + count[v + 1];
    a.index.resize(std::size_t(a.offset[n]));
    std::vector<std::int32_t> fill(a.offset.begin(), a.offset.end() - 1);
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int v = s.faces(f, k), w1 = s.faces(f, (k + 1) % 3),
                      w2 = s.faces(f, (k + 2) % 3);
            a.index[std::size_t(fill[std::size_t(v)]++)] = w1;
            a.index[std::size_t(fill[std::size_t(v)]++)] = w2;
        }
    // Sort and deduplicate each list in place, then compact.
    std::vector<std::int32_t> offset(n + 1, 0);
    std::size_t out = 0;
    for (std::size_t v = 0; v < n; ++v) {
        auto b = a.index.begin() + a.offset[v],
             e = a.index.begin() + a.offset[v + 1];
        std::sort(b, e);
        auto last = std::unique(b, e);
        offset[v] = std::int32_t(out);
        for (auto it = b; it != last; ++it) a.index[out++] = *it;
    }
    offset[n] = std::int32_t(out);
    a.index.resize(out);
    a.offset = std::move(offset);
    return a;
}

Normals3 normals_toward_sensor(const SceneSurface& s,
                               const VertexAdjacency& a) {
    Normals3 N(s.vertex_count(), 3);
    for (Eigen::Index v = 0; v < s.vertex_count(); ++v) {
        const Eigen::Vector3d p = s.points.row(v).transpose();
        const auto b = a.offset[std::size_t(v)],
                   e = a.offset[std::size_t(v) + 1];
        PlaneFit fit(p);
        for (auto i = b; i < e; ++i)
            fit.add(s.points.row(a.index[std::size_t(i)]).transpose());
        Eigen::Vector3d n = fit.normal().value_or(-p.normalized());
        if (n.dot(p) > 0) n = -n;
        N.row(v) = n.normalized().transpose();
    }
    return N;
}

Eigen::Index keep_vertices(SceneSurface& s, const std::vector<char>& keep) {
    std::vector<int> map(std::size_t(s.vertex_count()), -1);
    Eigen::Index m = 0;
    for (Eigen::Index v = 0; v < s.vertex_count(); ++v)
        if (keep[std::size_t(v)]) {
            map[std::size_t(v)] = int(m);
            if (m != v) {
                s.points.row(m) = s.points.row(v);
                s.pixel[std::size_t(m)] = s.pixel[std::size_t(v)];
            }
            ++m;
        }
    const Eigen::Index removed = s.vertex_count() - m;
    s.points.conservativeResize(m, 3);
    s.pixel.resize(std::size_t(m));
    Eigen::Index f2 = 0;
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
        const int a = map[std::size_t(s.faces(f, 0))],
                  b = map[std::size_t(s.faces(f, 1))],
                  c = map[std::size_t(s.faces(f, 2))];
        if (a < 0 || b < 0 || c < 0) continue;
        s.faces.row(f2++) << a, b, c;
    }
    s.faces.conservativeResize(f2, 3);
    return removed;
}

double median_edge_length(const SceneSurface& s) {
    return median_edge_length(s, vertex_adjacency(s));
}

double median_edge_length(const SceneSurface& s, const VertexAdjacency& a) {
    std::vector<double> len;
    len.reserve(a.index.size() / 2);
    for (Eigen::Index v = 0; v < s.vertex_count(); ++v)
        for (auto i = a.offset[std::size_t(v)];
             i < a.offset[std::size_t(v) + 1]; ++i) {
            const int w = a.index[std::size_t(i)];
            if (w > v)
                len.push_back((s.points.row(v) - s.points.row(w)).norm());
        }
    if (len.empty()) return 0.0;
    auto mid = len.begin() + std::ptrdiff_t(len.size() / 2);
    std::nth_element(len.begin(), mid, len.end());
    return *mid;
}

}  // namespace artisan
