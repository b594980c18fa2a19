#include "artisan/scene/remove_small_components.h"

#include <numeric>

namespace artisan {
namespace {

int find(std::vector<int>& parent, int x) {
    while (parent[std::size_t(x)] != x) {
        parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
        x = parent[std::size_t(x)];
    }
    return x;
}

}  // namespace

Eigen::Index remove_small_components(SceneSurface& s, int min_vertices) {
    if (min_vertices <= 1) return 0;
    std::vector<int> parent(std::size_t(s.vertex_count()));
    std::iota(parent.begin(), parent.end(), 0);
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
        for (int k = 1; k < 3; ++k) {
            const int a = find(parent, s.faces(f, 0)),
                      b = find(parent, s.faces(f, k));
            if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
        }
    std::vector<int> size(parent.size(), 0);
    for (std::size_t v = 0; v < parent.size(); ++v)
        ++size[std::size_t(find(parent, int(v)))];
    std::vector<char> keep(parent.size());
    for (std::size_t v = 0; v < parent.size(); ++v)
        keep[v] = size[std::size_t(find(parent, int(v)))] >= min_vertices;
    return keep_vertices(s, keep);
}

}  // namespace artisan
