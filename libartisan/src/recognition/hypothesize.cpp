// Hypotheses: per model, the correspondences are capped, filtered for
// geometric consistency (along rings for a model of revolution), grouped
// (Johnson and Hebert's greedy grouping and seeded consistent triples, or
// seeded triples along rings, screened), and turned into distinct poses.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

#include "artisan/match/group_correspondences.h"
#include "artisan/pose/hypothesize_poses.h"
#include "artisan/pose/hypothesize_ring_poses.h"
#include "artisan/pose/screen_pose.h"
#include "stages.h"

namespace artisan::detail {
namespace {

/// The consistency filter is quadratic, so the list is capped before it:
/// every scene point's best correspondence first, then the second best, and
/// so on, each round most similar first (a cap by similarity alone would
/// keep the best-matching kind of surface only and drop whole parts).
void cap_by_rounds(std::vector<PointCorrespondence>& list,
                   const std::vector<int>& rank, int max_filtered) {
    if (int(list.size()) <= max_filtered) return;
    std::vector<std::size_t> order(list.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (rank[a] != rank[b]) return rank[a] < rank[b];
        return list[a].similarity > list[b].similarity;
    });
    order.resize(std::size_t(max_filtered));
    std::vector<PointCorrespondence> capped;
    capped.reserve(order.size());
    for (std::size_t i : order) capped.push_back(list[i]);
    list = std::move(capped);
}

/// Ring hypotheses ranked by a screen of each pose (pose/screen_pose.h), not
/// by inliers: a flat face's hypotheses on the floor gather the most
/// inliers, but the posed model matches only its face there. Screens that
/// are three-dimensional come first, then the flat ones, each most matched
/// first; the first max_ring_hypotheses are kept.
std::vector<Hypothesis> rank_by_screen(std::vector<Hypothesis> hyps,
                                       const OrientedPoints& model,
                                       const SceneContext& ctx, double res,
                                       const RecognizeParams& P,
                                       tbb::task_arena& arena) {
    const HypothesesParams& H = P.hypotheses;
    const VerifyParams& icp = P.verification.icp;
    std::vector<PoseScreen> screen(hyps.size());
    arena.execute([&] {
        tbb::parallel_for(0, int(hyps.size()), [&](int i) {
            screen[std::size_t(i)] = screen_pose(
                model, ctx.scene, ctx.tree, hyps[std::size_t(i)].pose,
                icp.final_distance_resolutions * res, icp.max_normal_angle_deg,
                H.ring_screen_vertices);
        });
    });
    const double flat = H.ring_screen_flat_resolutions * res;
    std::vector<std::size_t> order(hyps.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const bool fa = screen[a].thickness_m < flat, fb = screen[b].thickness_m < flat;
        if (fa != fb) return fb;
        return screen[a].matched > screen[b].matched;
    });
    std::vector<Hypothesis> ranked;
    for (std::size_t i : order) {
        if (int(ranked.size()) >= H.max_ring_hypotheses) break;
        ranked.push_back(std::move(hyps[i]));
    }
    return ranked;
}

Seed pass_seed(const RecognizeParams& P, std::size_t k, int pass) {
    return P.seed + 7919 * k + 104729 * Seed(pass);
}

/// Seeded triples along the rings of a model of revolution, screened.
std::vector<Hypothesis> ring_hypotheses(const std::vector<PointCorrespondence>& list,
                                        std::size_t k, int pass,
                                        const SceneContext& ctx, const Library& lib,
                                        const RecognizeParams& P,
                                        tbb::task_arena& arena) {
    const auto& M = lib.models[k];
    const auto& D = lib.data[k];
    const double res = ctx.res(M);
    std::vector<Hypothesis> mine;
    for (auto& h : hypothesize_ring_poses(list, ctx.scene, M.points, D.rings,
                                          *D.ring, res, D.diameter,
                                          pass_seed(P, k, pass),
                                          P.hypotheses.ring_triples)) {
        Hypothesis H{int(k), std::move(h.inliers), h.model_to_scene, {}, true, {}};
        for (Eigen::Index i = 0; i < h.turned.rows(); ++i)
            H.seeds.push_back(
                int(D.vertex_tree->nearest(h.turned.row(i).transpose()).index));
        mine.push_back(std::move(H));
    }
    return rank_by_screen(std::move(mine), M.points, ctx, res, P, arena);
}

/// Greedy groups on the most similar max_grouped, each group's pose
/// gathering every correspondence of the list it explains (twice), then
/// seeded triples over the whole list; most correspondences first.
std::vector<Hypothesis> group_hypotheses(const std::vector<PointCorrespondence>& list,
                                         std::size_t k, int pass,
                                         const SceneContext& ctx,
                                         const Library& lib,
                                         const RecognizeParams& P) {
    const auto& M = lib.models[k];
    const auto& D = lib.data[k];
    const HypothesesParams& H = P.hypotheses;
    const double res = ctx.res(M);
    const double tol = H.inlier_resolutions * res;
    // The list is sorted by similarity, so the head's indices are the same
    // in the whole list.
    const std::vector<PointCorrespondence> head(
        list.begin(),
        list.begin() + std::min<std::ptrdiff_t>(std::ptrdiff_t(list.size()),
                                                H.max_grouped));
    std::vector<Hypothesis> mine;
    for (auto& g : group_correspondences(head, ctx.scene, M.points, res, H.grouping)) {
        std::vector<int> members = g;
        for (int refit = 0; refit < 2; ++refit) {
            const auto T = pose_from_correspondences(members, list, ctx.scene, M.points);
            if (!T) break;
            // Normals within 60 degrees.
            std::vector<int> in =
                correspondence_inliers(*T, list, ctx.scene, M.points, tol, 60.0);
            if (int(in.size()) < H.grouping.min_group_size) break;
            members = std::move(in);
            if (refit == 1) mine.push_back({int(k), members, *T, {}});
        }
    }
    for (auto& h : hypothesize_poses(list, ctx.scene, M.points, res, D.diameter,
                                     pass_seed(P, k, pass), H.triples))
        mine.push_back({int(k), std::move(h.inliers), h.model_to_scene, {}});
    std::stable_sort(mine.begin(), mine.end(),
                     [](const Hypothesis& a, const Hypothesis& b) {
                         return a.group.size() > b.group.size();
                     });
    return mine;
}

/// One hypothesis per pose: one whose pose is close to an earlier one's
/// (centroid within 0.1 model sizes, rotation within 10 degrees) would
/// verify to the same result. At most `max` are kept.
std::vector<Hypothesis> distinct_poses(std::vector<Hypothesis> mine,
                                       const ModelData& D, int max) {
    std::vector<Hypothesis> chosen;
    for (auto& h : mine) {
        if (int(chosen.size()) >= max) break;
        bool same = false;
        for (const Hypothesis& o : chosen) {
            const double d = (h.pose * D.centroid - o.pose * D.centroid).norm();
            const Eigen::AngleAxisd r(o.pose.linear().transpose() * h.pose.linear());
            if (d < 0.1 * D.diameter && std::abs(r.angle()) < 10.0 * M_PI / 180.0) {
                same = true;
                break;
            }
        }
        if (!same) chosen.push_back(std::move(h));
    }
    return chosen;
}

}  // namespace

PassCorrespondences gather_correspondences(const std::vector<int>& pick,
                                           const std::vector<int>& fresh,
                                           const MatchState& state,
                                           const Library& lib) {
    const std::size_t models = lib.models.size();
    PassCorrespondences c;
    c.lists.resize(models);
    c.ranks.resize(models);
    c.fresh.assign(state.compared.size(), 0);
    for (int i : fresh) c.fresh[std::size_t(i)] = 1;
    for (int i : pick) {
        std::vector<int> seen(models, 0);
        for (const auto& x : state.of[std::size_t(i)]) {
            if (!lib.data[std::size_t(x.model)].loaded) continue;
            // A source's point beyond the model's (an index of another
            // revision of it) is no correspondence.
            if (x.model_point < 0 ||
                x.model_point >= lib.models[std::size_t(x.model)].points.size())
                continue;
            c.lists[std::size_t(x.model)].push_back(x);
            c.ranks[std::size_t(x.model)].push_back(seen[std::size_t(x.model)]++);
        }
    }
    return c;
}

std::vector<Hypothesis> hypothesize(PassCorrespondences& corr, int pass,
                                    int max_hypotheses, const SceneContext& ctx,
                                    const Library& lib, const RecognizeParams& P,
                                    tbb::task_arena& arena,
                                    RecognitionResult& result) {
    std::vector<Hypothesis> hyps;
    for (std::size_t k = 0; k < lib.models.size(); ++k) {
        const auto& D = lib.data[k];
        if (pass > 0 && D.ring && !P.second_pass.rings) continue;
        auto& list = corr.lists[k];
        if (list.empty()) continue;
        auto& stats = result.models[k];
        // Counted once: each pass adds those of its new scene points.
        for (const auto& c : list)
            if (corr.fresh[std::size_t(c.scene)]) {
                ++stats.selected;
                if (P.keep_correspondences) stats.selected_list.push_back(c);
            }
        cap_by_rounds(list, corr.ranks[k], P.hypotheses.max_filtered);
        list = D.ring ? filter_ring_correspondences(list, ctx.scene, D.rings,
                                                    P.matching.correspondence)
                      : filter_correspondences(list, ctx.scene,
                                               lib.models[k].points,
                                               P.matching.correspondence);
        std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
            return a.similarity > b.similarity;
        });
        for (const auto& c : list)
            if (corr.fresh[std::size_t(c.scene)]) {
                ++result.correspondences;
                ++stats.filtered;
                if (P.keep_correspondences) stats.filtered_list.push_back(c);
            }
        std::vector<Hypothesis> mine =
            D.ring ? ring_hypotheses(list, k, pass, ctx, lib, P, arena)
                   : group_hypotheses(list, k, pass, ctx, lib, P);
        for (auto& h : distinct_poses(std::move(mine), D, max_hypotheses)) {
            hyps.push_back(std::move(h));
            ++stats.groups;
        }
    }
    return hyps;
}

void keep_best_screened(std::vector<Hypothesis>& hyps, const SceneContext& ctx,
                        const Library& lib, const RecognizeParams& P, tbb::task_arena& arena) {
    const int max = P.hypotheses.max_verified;
    if (max <= 0 || int(hyps.size()) <= max) return;
    const VerifyParams& icp = P.verification.icp;
    std::vector<int> matched(hyps.size());
    arena.execute([&] {
        tbb::parallel_for(0, int(hyps.size()), [&](int i) {
            const Hypothesis& h = hyps[std::size_t(i)];
            const RecognitionModel& M = lib.models[std::size_t(h.model)];
            matched[std::size_t(i)] =
                screen_pose(M.points, ctx.scene, ctx.tree, h.pose,
                            icp.final_distance_resolutions * ctx.res(M),
                            icp.max_normal_angle_deg, P.hypotheses.ring_screen_vertices)
                    .matched;
        });
    });
    std::vector<std::size_t> order(hyps.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return matched[a] > matched[b]; });
    order.resize(std::size_t(max));
    std::sort(order.begin(), order.end());  // the kept ones in their order
    std::vector<Hypothesis> kept;
    kept.reserve(order.size());
    for (std::size_t i : order) kept.push_back(std::move(hyps[i]));
    hyps = std::move(kept);
}

}  // namespace artisan::detail
