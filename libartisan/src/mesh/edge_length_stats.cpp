#include "artisan/mesh/edge_length_stats.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace artisan {

EdgeLengthStats edge_length_stats(const Mesh& mesh) {
    EdgeLengthStats s;
    std::vector<double> len;
    len.reserve(mesh.n_edges());
    for (auto eh : mesh.edges()) len.push_back(mesh.calc_edge_length(eh));
    s.count = len.size();
    if (len.empty()) return s;
    double sum = 0, sum2 = 0;
    s.min_m = len[0];
    s.max_m = len[0];
    for (double l : len) {
        sum += l;
        s.min_m = std::min(s.min_m, l);
        s.max_m = std::max(s.max_m, l);
    }
    s.mean_m = sum / static_cast<double>(len.size());
    for (double l : len) sum2 += (l - s.mean_m) * (l - s.mean_m);
    s.stddev_m = std::sqrt(sum2 / static_cast<double>(len.size()));
    auto mid = len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2);
    std::nth_element(len.begin(), mid, len.end());
    s.median_m = *mid;
    if (len.size() % 2 == 0) {
        double lower = *std::max_element(len.begin(), mid);
        s.median_m = 0.5 * (s.median_m + lower);
    }
    return s;
}

}  // namespace artisan
