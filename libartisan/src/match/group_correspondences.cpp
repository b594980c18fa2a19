#include "artisan/match/group_correspondences.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

namespace artisan {

std::vector<std::vector<int>> group_correspondences(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const OrientedPoints& model, double resolution_m,
    const GroupingParams& params) {
    const int n = int(list.size());
    std::vector<std::vector<int>> groups;
    if (n < params.min_group_size) return groups;
    const double gamma = params.gamma_resolutions * resolution_m;
    // D_gc of every pair, the larger of both directions (it must hold both
    // ways); a shared scene or model point is never consistent.
    std::vector<float> D(std::size_t(n) * std::size_t(n), 0.0f);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const auto &a = list[std::size_t(i)], &b = list[std::size_t(j)];
            float d = std::numeric_limits<float>::infinity();
            if (a.scene != b.scene && a.model_point != b.model_point) {
                double L1 = 0, L2 = 0;
                const double d1 =
                    consistency_distance(scene, a.scene, b.scene, model,
                                         a.model_point, b.model_point, &L1);
                const double d2 =
                    consistency_distance(scene, b.scene, a.scene, model,
                                         b.model_point, a.model_point, &L2);
                const double D1 = d1 / (1.0 - std::exp(-L1 / gamma)),
                             D2 = d2 / (1.0 - std::exp(-L2 / gamma));
                if (std::isfinite(D1) && std::isfinite(D2))
                    d = float(std::max(D1, D2));
            }
            D[std::size_t(i) * n + j] = D[std::size_t(j) * n + i] = d;
        }
    // Candidates join most similar first.
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return list[std::size_t(a)].similarity >
               list[std::size_t(b)].similarity;
    });
    std::set<std::vector<int>> seen;
    struct Scored {
        std::vector<int> members;
        double similarity;
    };
    std::vector<Scored> found;
    const float T = float(params.threshold);
    for (int seed : order) {
        std::vector<int> g{seed};
        for (int c : order) {
            if (c == seed) continue;
            bool ok = true;
            for (int m : g)
                if (!(D[std::size_t(c) * n + m] < T)) {
                    ok = false;
                    break;
                }
            if (ok) g.push_back(c);
        }
        if (int(g.size()) < params.min_group_size) continue;
        std::sort(g.begin(), g.end());
        if (!seen.insert(g).second) continue;
        double s = 0;
        for (int m : g) s += list[std::size_t(m)].similarity;
        found.push_back({std::move(g), s});
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const Scored& a, const Scored& b) {
                         if (a.members.size() != b.members.size())
                             return a.members.size() > b.members.size();
                         return a.similarity > b.similarity;
                     });
    for (auto& f : found) {
        if (int(groups.size()) >= params.max_groups) break;
        groups.push_back(std::move(f.members));
    }
    return groups;
}

}  // namespace artisan
