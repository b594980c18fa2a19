#include "artisan/register_views.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <mutex>
#include <optional>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "artisan/core/error.h"
#include "artisan/pose/rigid_transform.h"
#include "artisan/recognition/recognize.h"
#include "artisan/search/kd_tree.h"
#include "artisan/registration/pose_graph.h"
#include "common/cli.h"

namespace artisan::tools {
namespace {

double angle_deg(const Eigen::Matrix3d& R) {
    return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi;
}

/// One view: its model and the view processed as a scene.
struct View {
    std::string file;
    RecognitionModel model;
    ProcessedScene scene;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< of the model's points
};

/// Stage "views": every scan read, then processed and made a model, the
/// views in parallel (each is independent of the others).
std::vector<View> prepare_views(const std::vector<std::string>& files,
                                const CaptureParams& P,
                                const std::function<void(const std::string&)>& say) {
    const std::vector<SceneInput> inputs = read_scene_inputs(files);
    std::vector<View> views(files.size());
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, files.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k != r.end(); ++k) {
                say(fmt::format("[{}/{}] {}: view and model", k + 1, files.size(), files[k]));
                const SceneInput& in = inputs[k];
                View& v = views[k];
                v.scene = capture_region(in, P);  // processed once: the scene, and the model's region
                CaptureReport report;
                modeldb::ModelRecord rec =
                    capture_model(in, v.scene, fmt::format("view{}", k), "", P, report);
                v.file = files[k];
                v.model.name = fmt::format("view{}", k);
                v.model.points = std::move(rec.points);
                v.model.faces = mesh_faces(rec.mesh);
                v.model.params = rec.stacks[0].params;
                v.model.stack = std::move(rec.stacks[0].images);
                v.model.resolution_m = rec.info.resolution_m;
                v.centroid = v.model.points.points.colwise().mean().transpose();
            }
        },
        tbb::simple_partitioner());
    return views;
}

/// What one direction of a pair gave: view b's model found in view a.
struct Found {
    bool found = false;
    bool accepted = false;  ///< accepted rather than set aside as a duplicate
    double score = 0;       ///< Detection::score
    Eigen::Isometry3d b_to_a = Eigen::Isometry3d::Identity();
    double matched = 0, rms_m = 0;
};

/// Stage "pairs": each view recognized with every other view's model; for
/// each model the best verified pose that passed the acceptance tests (a
/// "duplicate" too: two views that both explain the same surface).
std::vector<std::vector<Found>> find_pairs(const std::vector<View>& views,
                                           const RecognizeParams& rp,
                                           const std::function<void(const std::string&)>& say) {
    const std::size_t n = views.size();
    std::vector<std::vector<Found>> found(n, std::vector<Found>(n));
    // Each view's recognition is independent of the others': views in parallel.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t a = range.begin(); a != range.end(); ++a) {
                say(fmt::format("[{}/{}] {}: looking for the other views", a + 1, n, views[a].file));
                std::vector<RecognitionModel> others;
                std::vector<std::size_t> index;
                for (std::size_t b = 0; b < n; ++b)
                    if (b != a) {
                        others.push_back(views[b].model);
                        index.push_back(b);
                    }
                const Recognizer r(std::move(others), rp);
                const ProcessedScene& s = views[a].scene;
                const RecognitionResult res =
                    r.recognize(s.points, s.resolution_m, nullptr, s.surface.sensor_origin);
                // An accepted pose before a duplicate one, then the better score.
                for (const VerifiedHypothesis& h : res.verified) {
                    if (h.fate != Fate::accepted && h.fate != Fate::duplicate) continue;
                    const bool acc = h.fate == Fate::accepted;
                    Found& f = found[a][index[std::size_t(h.pose.model)]];
                    if (f.found && (f.accepted > acc || (f.accepted == acc && f.score >= h.pose.score)))
                        continue;
                    f = {.found = true,
                         .accepted = acc,
                         .score = h.pose.score,
                         .b_to_a = h.pose.model_to_scene,
                         .matched = h.pose.matched_fraction,
                         .rms_m = h.pose.rms_m};
                }
            }
        },
        tbb::simple_partitioner());
    return found;
}

/// Stage "consistency": a pair counts when both directions found it, at
/// the same relative pose, each matching enough of the other.
std::vector<ViewPair> consistent_pairs(const std::vector<View>& views,
                                       const std::vector<std::vector<Found>>& found,
                                       const RegisterParams& P) {
    std::vector<ViewPair> pairs;
    for (std::size_t a = 0; a < views.size(); ++a)
        for (std::size_t b = a + 1; b < views.size(); ++b) {
            const Found& ab = found[a][b];  // b found in a: p_a = T p_b
            const Found& ba = found[b][a];  // a found in b: p_b = T p_a
            ViewPair p{.a = int(a), .b = int(b), .found_ab = ab.found, .found_ba = ba.found};
            if (!ab.found && !ba.found) continue;  // no overlap seen
            p.overlap = std::min(ab.found ? ab.matched : 0.0, ba.found ? ba.matched : 0.0);
            p.rms_m = std::max(ab.rms_m, ba.rms_m);
            p.b_to_a = ab.matched >= ba.matched || !ba.found ? ab.b_to_a : ba.b_to_a.inverse();
            if (!ab.found || !ba.found) {
                p.why = "found in one direction only";
            } else {
                const Eigen::Isometry3d loop = ab.b_to_a * ba.b_to_a;  // a -> b -> a
                p.disagreement_deg = angle_deg(loop.linear());
                p.disagreement_m = (loop * views[a].centroid - views[a].centroid).norm();
                const double res = std::max(views[a].model.resolution_m, views[b].model.resolution_m);
                if (p.disagreement_deg > P.max_disagreement_deg ||
                    p.disagreement_m > P.max_disagreement_resolutions * res)
                    p.why = "the two directions disagree";
                else if (p.overlap < P.min_overlap)
                    p.why = "too little overlap";
                else
                    p.used = true;
            }
            pairs.push_back(p);
        }
    return pairs;
}

/// Stage "pairs" with starting poses: every pair, at the poses given.
std::vector<ViewPair> initial_pairs(const std::vector<View>& views,
                                    const std::vector<Eigen::Isometry3d>& init) {
    if (init.size() != views.size())
        throw InputError(fmt::format("--init gives {} poses for {} views", init.size(),
                                     views.size()));
    std::vector<ViewPair> pairs;
    for (std::size_t a = 0; a < views.size(); ++a)
        for (std::size_t b = a + 1; b < views.size(); ++b)
            pairs.push_back({.a = int(a), .b = int(b),
                             .b_to_a = init[a].inverse() * init[b], .used = true});
    return pairs;
}

/// Stage "refine": each used pair's pose refined by point-to-plane ICP
/// between the two processed views at their own resolution (up to 6000 of
/// view b's points, matched to view a's points that face the same way within
/// a reach shrinking from 10 to 1.5 scan resolutions over 15 steps, then 15
/// more); its RMS point-to-plane distance and the share of those points
/// matched replace the recognition's. A pair whose ICP stops on a degenerate
/// step (only a plane in common: motions along it are free) or with fewer
/// than 100 matches is not used.
void refine_pairs(const std::vector<View>& views, std::vector<ViewPair>& pairs,
                  const std::function<void(const std::string&)>& say) {
    std::vector<std::optional<KdTree>> trees(views.size());
    for (ViewPair& p : pairs) {
        if (!p.used) continue;
        const ProcessedScene& A = views[std::size_t(p.a)].scene;
        const ProcessedScene& B = views[std::size_t(p.b)].scene;
        auto& tree = trees[std::size_t(p.a)];
        if (!tree) tree.emplace(A.points.points);
        const Eigen::Index nb = B.points.size();
        const Eigen::Index step = std::max<Eigen::Index>(1, (nb + 5999) / 6000);
        const double res = std::max(A.resolution_m, B.resolution_m);
        Eigen::Isometry3d T = p.b_to_a;
        double rms = 0;
        int matched = 0, used = 0;
        bool degenerate = false;
        for (int it = 0; it < 30; ++it) {
            const double reach = std::max(1.5, 10.0 * std::pow(0.15, it / 14.0)) * res;
            std::vector<Eigen::Index> from_i, to_i;
            double sq = 0;
            used = 0;
            for (Eigen::Index i = 0; i < nb; i += step) {
                ++used;
                const Eigen::Vector3d q = T * B.points.points.row(i).transpose();
                const Neighbor nbh = tree->nearest_within(q, reach);
                if (nbh.index < 0) continue;
                const Eigen::Vector3d nq = T.linear() * B.points.normals.row(i).transpose();
                const Eigen::Vector3d na = A.points.normals.row(nbh.index).transpose();
                if (nq.dot(na) < std::cos(45.0 * std::numbers::pi / 180.0)) continue;
                from_i.push_back(i);
                to_i.push_back(nbh.index);
                const double d = (q - A.points.points.row(nbh.index).transpose()).dot(na);
                sq += d * d;
            }
            matched = int(from_i.size());
            if (matched < 6) break;
            rms = std::sqrt(sq / matched);
            Points3 from(matched, 3), to(matched, 3);
            Normals3 normal(matched, 3);
            for (int k = 0; k < matched; ++k) {
                from.row(k) = (T * B.points.points.row(from_i[std::size_t(k)]).transpose()).transpose();
                to.row(k) = A.points.points.row(to_i[std::size_t(k)]);
                normal.row(k) = A.points.normals.row(to_i[std::size_t(k)]);
            }
            const auto D = point_to_plane_step(from, to, normal);
            if (!D) {
                degenerate = true;
                break;
            }
            T = *D * T;
            if (it >= 15 && D->translation().norm() < 1e-6 &&
                Eigen::AngleAxisd(D->linear()).angle() < 1e-6)
                break;
        }
        // The information of the final alignment: each match constrains the
        // motion of view b along its plane's normal (in b's frame).
        Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
        const double sigma2 = std::max(rms * rms, 1e-12);
        for (Eigen::Index i = 0; i < nb; i += step) {
            const Eigen::Vector3d pb = B.points.points.row(i).transpose();
            const Neighbor nbh = tree->nearest_within(T * pb, 1.5 * res);
            if (nbh.index < 0) continue;
            const Eigen::Vector3d na = A.points.normals.row(nbh.index).transpose();
            if ((T.linear() * B.points.normals.row(i).transpose()).dot(na) <
                std::cos(45.0 * std::numbers::pi / 180.0))
                continue;
            const Eigen::Vector3d m = T.linear().transpose() * na;
            Eigen::Matrix<double, 6, 1> J;
            J << pb.cross(m), m;
            info.noalias() += J * J.transpose() / sigma2;
        }
        p.information = info;
        p.b_to_a = T;
        p.rms_m = rms;
        p.overlap = used > 0 ? double(matched) / used : 0.0;
        if (degenerate || matched < 100) {
            p.used = false;
            p.why = degenerate ? "ICP degenerate: the views share a plane only"
                               : "ICP matched under 100 points";
        }
        say(fmt::format("pair {}-{}: ICP rms {:.3f} mm over {:.1f} % of view {}", p.a, p.b,
                        1e3 * rms, 100 * p.overlap, p.b));
    }
}

/// Stage "graph": starting poses from a spanning tree of the used pairs,
/// then the pose graph over all of them. A pair whose pose the loops it
/// closes contradict (after the graph it disagrees by more than a pair's two
/// directions may) is dropped, the worst first, and the graph solved again.
std::vector<Eigen::Isometry3d> solve_graph(const std::vector<View>& views,
                                           std::vector<ViewPair>& pairs,
                                           const RegisterParams& P) {
    std::vector<PoseGraphEdge> edges;
    std::vector<EdgeCheck> checks;
    std::vector<std::size_t> edge_pair;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const ViewPair& p = pairs[k];
        if (!p.used) continue;
        // A pair's uncertainty: its ICP's information matrix (the RMS
        // distance, and that over the view's extent as an angle, are the
        // sigmas the tree orders by).
        const View& vb = views[std::size_t(p.b)];
        const double radius = std::max(
            1e-3,
            (vb.model.points.points.rowwise() - vb.centroid.transpose()).rowwise().norm().maxCoeff());
        const double sigma = std::max(p.rms_m, 1e-6);
        edges.push_back({.a = p.a, .b = p.b, .b_to_a = p.b_to_a,
                         .sigma_m = sigma, .sigma_rad = sigma / radius,
                         .information = p.information});
        // Checked as the pair's two directions are: at view b's centroid.
        const double res = std::max(views[std::size_t(p.a)].model.resolution_m, vb.model.resolution_m);
        checks.push_back({.max_rotation_deg = P.max_disagreement_deg,
                          .max_translation_m = P.max_disagreement_resolutions * res,
                          .probe = vb.centroid});
        edge_pair.push_back(k);
    }
    const ConsistentPoseGraph g = solve_consistent_pose_graph(int(views.size()), edges, checks);
    for (std::size_t e = 0; e < edges.size(); ++e) {
        ViewPair& p = pairs[edge_pair[e]];
        p.final_rotation_deg = g.rotation_deg[e];
        p.final_translation_m = g.translation_m[e];
    }
    for (int e : g.dropped) {
        ViewPair& bad = pairs[edge_pair[std::size_t(e)]];
        bad.used = false;
        bad.why = fmt::format("the loops it closes disagree with it by {:.2f} deg, {:.2f} mm",
                              bad.final_rotation_deg, 1e3 * bad.final_translation_m);
    }
    if (!g.unlinked.empty()) {
        std::string unlinked;
        for (int k : g.unlinked)
            unlinked += (unlinked.empty() ? "" : ", ") + views[std::size_t(k)].file;
        throw InputError(fmt::format(
            "no pair of views links {} to {} (they share too little surface with "
            "the others, or their pairs disagree; --json lists every pair)",
            unlinked, views[0].file));
    }
    return g.to_first;
}

}  // namespace

RecognizeParams register_recognize_params() {
    RecognizeParams p;
    p.turns.resolve_near_symmetries = false;
    p.turns.use_rings = false;
    p.second_pass.regroup_unexplained = false;
    return p;
}

Registration register_views(const std::vector<std::string>& files,
                            const RegisterParams& P,
                            const std::function<void(const std::string&)>& progress) {
    if (files.size() < 2)
        throw InputError(fmt::format("register: needs at least 2 views, got {}", files.size()));
    std::mutex say_mutex;  // stages run views in parallel
    auto say = [&](const std::string& s) {
        const std::lock_guard<std::mutex> lock(say_mutex);
        if (progress) progress(s);
    };
    Registration out;
    out.files = files;
    auto t0 = std::chrono::steady_clock::now();
    // The views' stages run in parallel (the command's --threads bounds the
    // loops nested in them too).
    tbb::task_arena arena(P.recognize.threads > 0 ? P.recognize.threads
                                                  : tbb::task_arena::automatic);
    std::vector<View> views;
    arena.execute([&] { views = prepare_views(files, P.capture, say); });
    for (const View& v : views) out.resolution_m.push_back(v.model.resolution_m);
    out.seconds_views = seconds_since(t0);
    for (const View& v : views) out.points.push_back(v.scene.points);
    out.first_sensor = views[0].scene.surface.sensor_origin;
    t0 = std::chrono::steady_clock::now();
    if (P.init) {
        out.pairs = initial_pairs(views, *P.init);
        refine_pairs(views, out.pairs, say);
        for (ViewPair& p : out.pairs)
            if (p.overlap < P.min_overlap) {
                p.used = false;
                p.why = "too little overlap at the initial poses";
            }
    } else {
        std::vector<std::vector<Found>> found;
        arena.execute([&] { found = find_pairs(views, P.recognize, say); });
        out.pairs = consistent_pairs(views, found, P);
        refine_pairs(views, out.pairs, say);
    }
    out.seconds_pairs = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    say("pose graph");
    out.to_first = solve_graph(views, out.pairs, P);
    out.seconds_graph = seconds_since(t0);
    return out;
}

}  // namespace artisan::tools
