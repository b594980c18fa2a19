#include "artisan/mesh/vertex_adjacency.h"

#include <algorithm>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

VertexAdjacency vertex_adjacency(const Faces3& faces, Eigen::Index vertices) {
    const auto n = static_cast<std::size_t>(vertices);
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            if (faces(f, k) < 0 || faces(f, k) >= vertices)
                throw InputError("vertex_adjacency: face " + std::to_string(f) +
                                 " has vertex index " +
                                 std::to_string(faces(f, k)) + " outside [0, " +
                                 std::to_string(vertices) + ")");
    std::vector<std::int32_t> count(n + 1, 0);
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
        for (int k = 0; k < 3; ++k) count[std::size_t(faces(f, k)) + 1] += 2;
    VertexAdjacency a;
    a.offset.assign(n + 1, 0);
    for (std::size_t v = 0; v < n; ++v)
        a.offset[v + 1] = a.offset[v] + count[v + 1];
    a.index.resize(std::size_t(a.offset[n]));
    std::vector<std::int32_t> fill(a.offset.begin(), a.offset.end() - 1);
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int v = faces(f, k), w1 = faces(f, (k + 1) % 3),
                      w2 = faces(f, (k + 2) % 3);
            a.index[std::size_t(fill[std::size_t(v)]++)] = w1;
            a.index[std::size_t(fill[std::size_t(v)]++)] = w2;
        }
    // Sort, drop duplicates and self-loops (repeated face indices), compact.
    std::vector<std::int32_t> offset(n + 1, 0);
    std::size_t out = 0;
    for (std::size_t v = 0; v < n; ++v) {
        auto b = a.index.begin() + a.offset[v],
             e = a.index.begin() + a.offset[v + 1];
        std::sort(b, e);
        auto last = std::unique(b, e);
        offset[v] = std::int32_t(out);
        for (auto it = b; it != last; ++it)
            if (*it != std::int32_t(v)) a.index[out++] = *it;
    }
    offset[n] = std::int32_t(out);
    a.index.resize(out);
    a.offset = std::move(offset);
    return a;
}

}  // namespace artisan
