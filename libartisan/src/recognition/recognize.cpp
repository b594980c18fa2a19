#include "artisan/recognition/recognize.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <numeric>
#include <random>
#include <string>
#include <unordered_set>

#include "artisan/core/error.h"
#include "artisan/mesh/thinnest_spread.h"
#include "artisan/mesh/vertex_adjacency.h"
#include "artisan/mesh/sample_surface.h"
#include "artisan/pose/flat_continuation.h"
#include "artisan/pose/free_space.h"
#include "artisan/pose/hull_intrusion.h"
#include "artisan/pose/hypothesize_poses.h"
#include "artisan/pose/hypothesize_ring_poses.h"
#include "artisan/match/ring_correspondences.h"
#include "artisan/pose/rigid_transform.h"
#include "artisan/pose/scene_planes.h"
#include "artisan/pose/screen_pose.h"
#include "artisan/pose/surface_fit.h"
#include "artisan/search/kd_tree.h"
#include "artisan/spin/compute_spin_images.h"

namespace artisan {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A model's points under a pose.
Points3 posed_points(const Points3& points, const Eigen::Isometry3d& T) {
    return (points * T.linear().transpose()).rowwise() +
           T.translation().transpose();
}

/// Whether a posed model surface explains scene point `p`: a point of it
/// lies closer than `tol`.
bool explains(const KdTree& surface, const Eigen::Vector3d& p, double tol) {
    const Neighbor nb = surface.nearest_within(p, tol);
    return nb.index >= 0 && nb.distance2 < tol * tol;
}

struct ModelData {
    VertexAdjacency adjacency;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double diameter = 0;  ///< bounding-box diagonal, m
    double radius = 0;    ///< largest vertex distance from the centroid, m
    std::string key;      ///< params_key of its stack
    /// Dense samples of the detailed surface (model frame) and their tree;
    /// only with resolve_near_symmetries.
    std::unique_ptr<KdTree> detail;
    double detail_spacing = 0;  ///< m
    Eigen::Vector3d detail_centre = Eigen::Vector3d::Zero();
    double detail_radius = 0;  ///< largest sample distance from the centre, m
    std::vector<NearSymmetry> symmetries;
    /// Set when the model has a symmetry of revolution (nearly every turn
    /// about one axis is a near-symmetry): its correspondences are grouped
    /// along rings (pose/hypothesize_ring_poses.h).
    std::optional<RevolutionAxis> ring;
    /// The hull of revolution of the detailed surface (rings only).
    std::optional<RevolutionHull> hull;
    std::unique_ptr<KdTree> vertex_tree;  ///< of the model points
    std::vector<RingPoint> rings;         ///< ring_points() (rings only)
};

struct Hypothesis {
    int model = 0;
    std::vector<int> group;  ///< indices into that model's correspondences
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    VerifiedPose verified;
    /// A ring hypothesis keeps its pose and seeds: its model points were
    /// turned along their rings, so the group's own points do not fit.
    bool ring = false;
    std::vector<int> seeds;
};

/// Ring hypotheses ranked by a screen of each pose (pose/screen_pose.h), not
/// by inliers: a flat face's hypotheses on the floor gather the most inliers,
/// but the posed model matches only its face there. Screens that are
/// three-dimensional come first, then the flat ones, each most matched first;
/// the first max_ring_hypotheses are kept.
std::vector<Hypothesis> rank_by_screen(std::vector<Hypothesis> hyps,
                                       const OrientedPoints& model,
                                       const OrientedPoints& scene,
                                       const KdTree& scene_tree, double res,
                                       const RecognizeParams& P,
                                       tbb::task_arena& arena) {
    std::vector<PoseScreen> screen(hyps.size());
    arena.execute([&] {
        tbb::parallel_for(0, int(hyps.size()), [&](int i) {
            screen[std::size_t(i)] = screen_pose(
                model, scene, scene_tree, hyps[std::size_t(i)].pose,
                P.verify.final_distance_resolutions * res,
                P.verify.max_normal_angle_deg, P.ring_screen_vertices);
        });
    });
    const double flat = P.ring_screen_flat_resolutions * res;
    std::vector<std::size_t> order(hyps.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) {
                         const bool fa = screen[a].thickness_m < flat,
                                    fb = screen[b].thickness_m < flat;
                         if (fa != fb) return fb;
                         return screen[a].matched > screen[b].matched;
                     });
    std::vector<Hypothesis> ranked;
    for (std::size_t i : order) {
        if (int(ranked.size()) >= P.max_ring_hypotheses) break;
        ranked.push_back(std::move(hyps[i]));
    }
    return ranked;
}

}  // namespace

struct Recognizer::Impl {
    std::vector<RecognitionModel> models;
    RecognizeParams params;
    std::vector<ModelData> data;
};

Recognizer::Recognizer(std::vector<RecognitionModel> models,
                       const RecognizeParams& params)
    : impl_(std::make_unique<Impl>()) {
    if (models.empty()) throw InputError("Recognizer: no models given");
    if (!(params.scene_fraction > 0 && params.scene_fraction <= 1))
        throw InputError("Recognizer: scene_fraction must be in (0, 1], got " +
                         std::to_string(params.scene_fraction));
    if (!(params.second_pass_fraction >= 0 && params.second_pass_fraction <= 1))
        throw InputError(
            "Recognizer: second_pass_fraction must be in [0, 1], got " +
            std::to_string(params.second_pass_fraction));
    if (!(params.turn_min_matched_share >= 0 &&
          params.turn_min_matched_share <= 1))
        throw InputError(
            "Recognizer: turn_min_matched_share must be in [0, 1], got " +
            std::to_string(params.turn_min_matched_share));
    if (!(params.hull_margin_resolutions >= 0) ||
        !(params.hull_surface_distance_resolutions > 0))
        throw InputError(
            "Recognizer: hull_margin_resolutions must be >= 0 and "
            "hull_surface_distance_resolutions > 0, got " +
            std::to_string(params.hull_margin_resolutions) + " and " +
            std::to_string(params.hull_surface_distance_resolutions));
    if (params.place_rivals < 0)
        throw InputError("Recognizer: place_rivals must be >= 0, got " +
                         std::to_string(params.place_rivals));
    if (params.second_pass_max_hypotheses < 1)
        throw InputError(
            "Recognizer: second_pass_max_hypotheses must be >= 1, got " +
            std::to_string(params.second_pass_max_hypotheses));
    for (const auto& m : models) {
        const std::string who = "model '" + m.name + "'";
        if (m.points.size() < 3)
            throw InputError(who + " has fewer than 3 points");
        if (m.points.normals.rows() != m.points.size())
            throw InputError(who + ": points and normals differ in number");
        if (!m.points.points.allFinite() || !m.points.normals.allFinite())
            throw InputError(who + ": a point or normal is not finite");
        validate(m.params);
        const int w = m.params.image_width_bins;
        if (m.stack.rows() != m.points.size() || m.stack.cols() != w * w)
            throw InputError(who + ": its spin stack is " +
                             std::to_string(m.stack.rows()) + " x " +
                             std::to_string(m.stack.cols()) + ", expected " +
                             std::to_string(m.points.size()) + " x " +
                             std::to_string(w * w));
        if (!(m.resolution_m > 0))
            throw InputError(who + ": resolution must be > 0");
        ModelData d;
        try {
            d.adjacency = vertex_adjacency(m.faces, m.points.size());
        } catch (const InputError& e) {
            throw InputError(who + ": " + e.what());
        }
        d.centroid = m.points.points.colwise().mean().transpose();
        d.diameter = (m.points.points.colwise().maxCoeff() -
                      m.points.points.colwise().minCoeff())
                         .norm();
        d.radius = (m.points.points.rowwise() - d.centroid.transpose())
                       .rowwise()
                       .norm()
                       .maxCoeff();
        d.key = params_key(m.params);
        if (m.detail_vertices.rows() != 0 || m.detail_faces.rows() != 0) {
            if (m.detail_vertices.rows() < 3 || m.detail_faces.rows() < 1)
                throw InputError(who + ": its detailed surface has " +
                                 std::to_string(m.detail_vertices.rows()) +
                                 " vertices and " +
                                 std::to_string(m.detail_faces.rows()) +
                                 " faces; give both or neither");
            if (!m.detail_vertices.allFinite())
                throw InputError(who +
                                 ": a detailed surface vertex is not finite");
        }
        d.vertex_tree = std::make_unique<KdTree>(m.points.points);
        impl_->data.push_back(std::move(d));
    }
    // The detailed surfaces and their near-symmetries, one model per task.
    if (params.resolve_near_symmetries) {
        tbb::task_arena arena(params.threads > 0 ? params.threads
                                                 : tbb::task_arena::automatic);
        std::vector<std::string> errors(models.size());
        arena.execute([&] {
            tbb::parallel_for(0, int(models.size()), [&](int k) {
                const auto& m = models[std::size_t(k)];
                auto& d = impl_->data[std::size_t(k)];
                const bool own = m.detail_vertices.rows() == 0;
                d.detail_spacing =
                    params.detail_spacing_resolutions * m.resolution_m;
                try {
                    Points3 S = sample_surface(
                        own ? m.points.points : m.detail_vertices,
                        own ? m.faces : m.detail_faces, d.detail_spacing,
                        params.seed);
                    if (S.rows() < 3)
                        throw InputError("its surface has no area to sample (" +
                                         std::to_string(S.rows()) + " points)");
                    d.detail = std::make_unique<KdTree>(S);
                    d.detail_centre = S.colwise().mean().transpose();
                    d.detail_radius =
                        (S.rowwise() - d.detail_centre.transpose())
                            .rowwise()
                            .norm()
                            .maxCoeff();
                    d.symmetries = m.near_symmetries
                                       ? *m.near_symmetries
                                       : artisan::near_symmetries(
                                             S, *d.detail, m.resolution_m,
                                             params.symmetry);
                    if (params.use_rings)
                        d.ring = artisan::revolution_axis(
                            d.symmetries, params.symmetry,
                            params.ring_min_turn_share);
                    if (d.ring) {
                        d.rings = ring_points(*d.ring, m.points);
                        d.hull = revolution_hull(S, *d.ring, m.resolution_m);
                    }
                } catch (const InputError& e) {
                    errors[std::size_t(k)] =
                        "model '" + m.name + "': " + e.what();
                }
            });
        });
        for (const auto& e : errors)
            if (!e.empty()) throw InputError(e);
    }
    impl_->models = std::move(models);
    impl_->params = params;
}

Recognizer::~Recognizer() = default;
Recognizer::Recognizer(Recognizer&&) noexcept = default;
Recognizer& Recognizer::operator=(Recognizer&&) noexcept = default;

const std::vector<RecognitionModel>& Recognizer::models() const {
    return impl_->models;
}
const RecognizeParams& Recognizer::params() const { return impl_->params; }
const std::vector<NearSymmetry>& Recognizer::near_symmetries(
    std::size_t k) const {
    return impl_->data.at(k).symmetries;
}
const std::optional<RevolutionAxis>& Recognizer::revolution_axis(
    std::size_t k) const {
    return impl_->data.at(k).ring;
}

RecognitionResult Recognizer::recognize(const OrientedPoints& scene,
                                        double scene_resolution_m,
                                        const SceneDetail* detail) const {
    const auto& P = impl_->params;
    const auto& models = impl_->models;
    const auto& data = impl_->data;
    if (scene.size() < 10)
        throw InputError("recognize: the scene has " +
                         std::to_string(scene.size()) +
                         " oriented points; at least 10 are needed");
    if (scene.normals.rows() != scene.size())
        throw InputError(
            "recognize: scene points and normals differ in number");
    if (!(scene_resolution_m > 0))
        throw InputError("recognize: scene resolution must be > 0");
    if (detail) {
        if (detail->points.rows() < 10)
            throw InputError("recognize: the scene detail has " +
                             std::to_string(detail->points.rows()) +
                             " points; at least 10 are needed");
        if (!(detail->resolution_m > 0))
            throw InputError("recognize: scene detail resolution must be > 0");
        if (!detail->points.allFinite())
            throw InputError("recognize: a scene detail point is not finite");
    }
    RecognitionResult result;
    result.scene_points = int(scene.size());
    tbb::task_arena arena(P.threads > 0 ? P.threads
                                        : tbb::task_arena::automatic);

    const int N = int(scene.size());
    // How near a posed model's vertex a scene point must lie to be explained
    // by it.
    const auto explained_tol = [&](int model) {
        return P.explained_distance_resolutions *
               std::max(models[std::size_t(model)].resolution_m,
                        scene_resolution_m);
    };
    result.models.resize(models.size());
    for (std::size_t k = 0; k < models.size(); ++k)
        result.models[k].name = models[k].name;
    // The scene's closest points, its rays (free space) and its large planes
    // (a floor, a wall: nothing sinks through them), shared by both passes.
    auto t0 = Clock::now();
    const KdTree tree(scene.points);
    result.timing.group += seconds_since(t0);
    t0 = Clock::now();
    const SensorView view(scene.points, scene_resolution_m);
    const std::vector<ScenePlane> planes =
        P.max_below_plane < 1
            ? find_scene_planes(scene,
                                {.max_planes = P.max_scene_planes,
                                 .min_share = P.min_scene_plane_share,
                                 .tolerance_m = P.plane_tolerance_resolutions *
                                                scene_resolution_m,
                                 .seed = P.seed})
            : std::vector<ScenePlane>{};
    result.timing.verify += seconds_since(t0);
    // The physical tests of a posed model, cheapest first: not sunk below
    // the scene's planes (the largest share over them, max_below_plane), not
    // in seen free space (SensorView::check at free_space_margin_resolutions;
    // a ray query per vertex), and, for a model of revolution, no scene
    // surface through its hull away from its own surface (pose/
    // hull_intrusion.h; max_hull_intruding). Returns the first test failed
    // ("below a plane", "free space", "hull intrusion"; "" when all pass);
    // `d` gets each measure computed.
    const auto physical_fate = [&](int model, const Eigen::Isometry3d& T,
                                   Detection& d) -> std::string {
        const auto& M = models[std::size_t(model)];
        const auto& D = data[std::size_t(model)];
        const double res = std::max(M.resolution_m, scene_resolution_m);
        if (!planes.empty()) {
            d.below_plane = 0;
            for (const ScenePlane& plane : planes)
                d.below_plane = std::max(
                    d.below_plane,
                    plane_penetration(plane, scene.points, M.points.points, T,
                                      P.below_plane_margin_resolutions * res)
                        .share());
            if (d.below_plane > P.max_below_plane) return "below a plane";
        }
        d.free_space_conflict =
            view.check(M.points, T, P.free_space_margin_resolutions * res,
                       P.free_space_along_plane, P.free_space_rays,
                       P.free_space_cast_model >= 2 ? &M.faces : nullptr)
                .conflict_fraction();
        if (d.free_space_conflict > P.max_free_space_conflict)
            return "free space";
        if (P.max_hull_intruding >= 0 && D.hull) {
            const HullIntrusion hi =
                hull_intrusion(*D.hull, *D.detail, scene.points, tree, T,
                               P.hull_margin_resolutions * res,
                               P.hull_surface_distance_resolutions * res);
            d.hull_inside = hi.inside;
            d.hull_intruding = hi.intruding;
            if (hi.intruding > P.max_hull_intruding) return "hull intrusion";
        }
        return "";
    };
    struct Accepted {
        Detection det;
        std::vector<int> scene_points;
        std::size_t verified = 0;  ///< index into result.verified
    };
    std::vector<Accepted> accepted, alternates;
    // Each scene point's correspondences (over all models) once its spin
    // image has been compared: the second pass reuses the first's.
    std::vector<std::vector<PointCorrespondence>> corr_of(
        static_cast<std::size_t>(N));
    std::vector<char> compared(static_cast<std::size_t>(N), 0);
    std::mt19937_64 rng(P.seed);

    // Steps 1 and 2 of a pass for scene points not compared before (sorted):
    // their spin images, per parameter set, and their similarities to every
    // model image; each point's outliers over all models go to corr_of.
    const auto compare_points = [&](const std::vector<int>& fresh) {
        const int count = int(fresh.size());
        OrientedPoints bases;
        bases.points.resize(count, 3);
        bases.normals.resize(count, 3);
        for (int i = 0; i < count; ++i) {
            bases.points.row(i) = scene.points.row(fresh[std::size_t(i)]);
            bases.normals.row(i) = scene.normals.row(fresh[std::size_t(i)]);
        }
        std::map<std::string, SpinStack> scene_stacks;
        for (std::size_t k = 0; k < models.size(); ++k) {
            if (scene_stacks.count(data[k].key)) continue;
            const SpinImageGenerator gen(scene, models[k].params);
            scene_stacks[data[k].key] = gen.compute_stack(bases, P.threads);
        }
        result.timing.spin += seconds_since(t0);

        // 2. Similarities; per scene point, the outliers over all models.
        t0 = Clock::now();
        // A scene point on a plane (floor, wall, a box face) has all its
        // mass in the rows about beta = 0. The band is rows r with
        // |r + 0.5 - w/2| <= 1 (w = 15: rows 6-8, beta from +1.5 to -0.5
        // bins): one bin more on the normal's side, where Taubin-smoothed,
        // noisy floors put their mass. The symmetric band (rows 7-8) measured
        // worse: 48 against 52 percent recognized, 0.32 against 0.22 false
        // positives per scene. Such images match every flat patch of every
        // model equally well and say nothing, so those points are skipped.
        std::vector<char> flat(std::size_t(count), 0);
        for (std::size_t k = 0; k < models.size(); ++k) {
            const SpinStack& S = scene_stacks[data[k].key];
            const int w = models[k].params.image_width_bins;
            for (int i = 0; i < count; ++i) {
                double all = 0, mid = 0;
                for (int r = 0; r < w; ++r)
                    for (int c = 0; c < w; ++c) {
                        const double v = S(i, r * w + c);
                        all += v;
                        if (std::abs(r + 0.5 - 0.5 * w) <= 1.0) mid += v;
                    }
                if (all > 0 && mid > P.max_planar_mass * all)
                    flat[std::size_t(i)] = 1;
            }
        }
        // Only the informative images are compared.
        std::vector<int> active;
        for (int i = 0; i < count; ++i)
            if (!flat[std::size_t(i)]) active.push_back(i);
        std::vector<SimilarityMatrix> sim(models.size());
        std::vector<int> offset(models.size() + 1, 0);
        std::map<std::string, SpinStack> active_stacks;
        for (std::size_t k = 0; k < models.size(); ++k) {
            auto it = active_stacks.find(data[k].key);
            if (it == active_stacks.end()) {
                const SpinStack& S = scene_stacks[data[k].key];
                SpinStack A(Eigen::Index(active.size()), S.cols());
                for (std::size_t a = 0; a < active.size(); ++a)
                    A.row(Eigen::Index(a)) = S.row(active[a]);
                it = active_stacks.emplace(data[k].key, std::move(A)).first;
            }
            sim[k] = similarity_matrix(it->second, models[k].stack,
                                       P.similarity, P.threads);
            offset[k + 1] = offset[k] + int(models[k].stack.rows());
        }
        arena.execute([&] {
            tbb::parallel_for(0, int(active.size()), [&](int a) {
                const int i = active[std::size_t(a)];
                std::vector<float> values(
                    static_cast<std::size_t>(offset.back()));
                for (std::size_t k = 0; k < models.size(); ++k)
                    std::copy(sim[k].row(a).data(),
                              sim[k].row(a).data() + sim[k].cols(),
                              values.begin() + offset[k]);
                for (int j : similarity_outliers(values, P.correspondence)) {
                    const int k =
                        int(std::upper_bound(offset.begin(), offset.end(), j) -
                            offset.begin()) -
                        1;
                    corr_of[std::size_t(fresh[std::size_t(i)])].push_back(
                        {fresh[std::size_t(i)], k, j - offset[std::size_t(k)],
                         values[std::size_t(j)]});
                }
            });
        });
    };

    // One pass over a set of scene points (sorted): their spin images,
    // correspondences, hypotheses and verification; the verified hypotheses
    // go to result.verified and the acceptable ones to accepted/alternates.
    const auto run_pass = [&](const std::vector<int>& pick, int pass,
                              int max_hypotheses) {
        // 1. The scene points' spin images, per parameter set (only of points
        // not compared in an earlier pass).
        t0 = Clock::now();
        std::vector<int> fresh;
        for (int i : pick)
            if (!compared[std::size_t(i)]) fresh.push_back(i);
        const int count = int(fresh.size());
        result.sampled_points += count;
        std::vector<char> is_fresh(static_cast<std::size_t>(N), 0);
        for (int i : fresh) is_fresh[std::size_t(i)] = 1;
        // Steps 1 and 2 only for new points: a regroup (a second pass with
        // none) reuses the correspondences the first pass found.
        if (count > 0) compare_points(fresh);
        for (int i : fresh) compared[std::size_t(i)] = 1;
        std::vector<std::vector<PointCorrespondence>> lists(models.size());
        // Each list holds, per scene point, its correspondences of that model
        // in order of similarity; ranks[k][i] is the place of lists[k][i] among
        // its scene point's correspondences of model k.
        std::vector<std::vector<int>> ranks(models.size());
        for (int i : pick) {
            std::vector<int> seen(models.size(), 0);
            for (const auto& c : corr_of[std::size_t(i)]) {
                lists[std::size_t(c.model)].push_back(c);
                ranks[std::size_t(c.model)].push_back(
                    seen[std::size_t(c.model)]++);
            }
        }
        result.timing.match += seconds_since(t0);

        // 3. Filtering and grouping, per model.
        t0 = Clock::now();
        std::vector<Hypothesis> hyps;
        for (std::size_t k = 0; k < models.size(); ++k) {
            // Models of revolution are looked for again only with
            // second_pass_rings (on by default).
            if (pass > 0 && data[k].ring && !P.second_pass_rings) continue;
            auto& list = lists[k];
            // Counted and kept for reports: each pass adds those of its new
            // scene points (the second pass's reused points were counted by
            // the first).
            for (const auto& c : list)
                if (is_fresh[std::size_t(c.scene)]) {
                    ++result.models[k].selected;
                    if (P.keep_correspondences)
                        result.models[k].selected_list.push_back(c);
                }
            // The consistency filter is quadratic, so the list is capped before
            // it: every scene point's best correspondence first, then the
            // second best, and so on, each round most similar first (a cap by
            // similarity alone would keep the best-matching kind of surface
            // only and drop whole parts of the object).
            if (int(list.size()) > P.max_filtered) {
                std::vector<std::size_t> order(list.size());
                std::iota(order.begin(), order.end(), std::size_t(0));
                const auto& rk = ranks[k];
                std::stable_sort(order.begin(), order.end(),
                                 [&](std::size_t a, std::size_t b) {
                                     if (rk[a] != rk[b]) return rk[a] < rk[b];
                                     return list[a].similarity >
                                            list[b].similarity;
                                 });
                order.resize(std::size_t(P.max_filtered));
                std::vector<PointCorrespondence> capped;
                capped.reserve(order.size());
                for (std::size_t i : order) capped.push_back(list[i]);
                list = std::move(capped);
            }
            const auto& ring = data[k].ring;
            list = ring ? filter_ring_correspondences(
                              list, scene, data[k].rings, P.correspondence)
                        : filter_correspondences(list, scene, models[k].points,
                                                 P.correspondence);
            // The most similar first; grouping is quadratic, so cap the list.
            std::stable_sort(list.begin(), list.end(),
                             [](const auto& a, const auto& b) {
                                 return a.similarity > b.similarity;
                             });
            // Greedy grouping (quadratic) sees the most similar max_grouped;
            // the list is sorted, so their indices are the same in the whole
            // list.
            const std::vector<PointCorrespondence> head(
                list.begin(),
                list.begin() + std::min<std::ptrdiff_t>(
                                   std::ptrdiff_t(list.size()), P.max_grouped));
            for (const auto& c : list)
                if (is_fresh[std::size_t(c.scene)]) {
                    ++result.correspondences;
                    ++result.models[k].filtered;
                    if (P.keep_correspondences)
                        result.models[k].filtered_list.push_back(c);
                }
            const double res =
                std::max(models[k].resolution_m, scene_resolution_m);
            // Each group's pose gathers every correspondence of the list that
            // it explains (within inlier_resolutions); the pose is re-estimated
            // from them once, and the groups explaining most correspondences
            // are verified.
            const auto& M = models[k];
            const double tol = P.inlier_resolutions * res;
            std::vector<Hypothesis> mine;
            if (ring) {
                // Grouping along rings: the seeded triples alone (greedy growth
                // compares untuned model points).
                for (auto& h : hypothesize_ring_poses(
                         list, scene, M.points, data[k].rings, *ring, res,
                         data[k].diameter,
                         P.seed + 7919 * k + 104729 * Seed(pass),
                         P.ring_hypotheses)) {
                    Hypothesis H{int(k),
                                 std::move(h.inliers),
                                 h.model_to_scene,
                                 {},
                                 true,
                                 {}};
                    for (Eigen::Index i = 0; i < h.turned.rows(); ++i)
                        H.seeds.push_back(
                            int(data[k]
                                    .vertex_tree
                                    ->nearest(h.turned.row(i).transpose())
                                    .index));
                    mine.push_back(std::move(H));
                }
                mine = rank_by_screen(std::move(mine), M.points, scene, tree,
                                      res, P, arena);
            }
            for (auto& g : ring ? std::vector<std::vector<int>>{}
                                : group_correspondences(head, scene, M.points,
                                                        res, P.grouping)) {
                std::vector<int> members = g;
                for (int refit = 0; refit < 2; ++refit) {
                    const auto T = pose_from_correspondences(members, list,
                                                             scene, M.points);
                    if (!T) break;
                    // Normals within 60 degrees (as measured for the README).
                    std::vector<int> in = correspondence_inliers(
                        *T, list, scene, M.points, tol, 60.0);
                    if (int(in.size()) < P.grouping.min_group_size) break;
                    members = std::move(in);
                    if (refit == 1) mine.push_back({int(k), members, *T, {}});
                }
            }
            // Seeded sampling of consistent triples over the whole list.
            if (!ring)
                for (auto& h : hypothesize_poses(
                         list, scene, M.points, res, data[k].diameter,
                         P.seed + 7919 * k + 104729 * Seed(pass), P.hypotheses))
                    mine.push_back(
                        {int(k), std::move(h.inliers), h.model_to_scene, {}});
            if (!ring)
                std::stable_sort(mine.begin(), mine.end(),
                                 [](const Hypothesis& a, const Hypothesis& b) {
                                     return a.group.size() > b.group.size();
                                 });
            // One hypothesis per pose: a group whose pose is close to a larger
            // group's (centroid within 0.1 model sizes, rotation within 10
            // degrees) would verify to the same result.
            std::vector<std::size_t> chosen;
            for (auto& h : mine) {
                if (int(chosen.size()) >= max_hypotheses) break;
                bool same = false;
                for (std::size_t c : chosen) {
                    const Hypothesis& o = hyps[c];
                    const double d =
                        (h.pose * data[k].centroid - o.pose * data[k].centroid)
                            .norm();
                    const Eigen::AngleAxisd r(o.pose.linear().transpose() *
                                              h.pose.linear());
                    if (d < 0.1 * data[k].diameter &&
                        std::abs(r.angle()) < 10.0 * M_PI / 180.0) {
                        same = true;
                        break;
                    }
                }
                if (same) continue;
                chosen.push_back(hyps.size());
                hyps.push_back(std::move(h));
                ++result.models[k].groups;
            }
        }
        result.timing.group += seconds_since(t0);

        // 4. Pose per group, spreading ICP, acceptance.
        t0 = Clock::now();
        arena.execute([&] {
            tbb::parallel_for(0, int(hyps.size()), [&](int h) {
                Hypothesis& H = hyps[std::size_t(h)];
                const auto& list = lists[std::size_t(H.model)];
                const auto& M = models[std::size_t(H.model)];
                std::vector<int> seeds = H.seeds;
                if (!H.ring) {
                    const Eigen::Index n = Eigen::Index(H.group.size());
                    Points3 from(n, 3), to(n, 3);
                    for (Eigen::Index i = 0; i < n; ++i) {
                        const auto& c =
                            list[std::size_t(H.group[std::size_t(i)])];
                        from.row(i) = M.points.points.row(c.model_point);
                        to.row(i) = scene.points.row(c.scene);
                        seeds.push_back(c.model_point);
                    }
                    const auto pose = rigid_transform(from, to);
                    if (!pose) return;
                    H.pose = *pose;
                }
                VerifyParams vp = P.verify;
                const double abandon_ref = std::min(
                    P.min_matched_fraction, P.abandon_reference_fraction);
                vp.abandon_below_fraction = 0.5 * abandon_ref;
                vp.late_abandon_pass = P.late_abandon_pass;
                vp.late_abandon_below_fraction =
                    P.late_abandon_share * abandon_ref;
                H.verified = verify_pose(
                    M.points, data[std::size_t(H.model)].adjacency, scene, tree,
                    H.pose, seeds, std::max(M.resolution_m, scene_resolution_m),
                    vp);
            });
        });
        result.hypotheses += int(hyps.size());
        for (const auto& H : hyps) {
            const auto& V = H.verified;
            const auto& M = models[std::size_t(H.model)];
            auto& st = result.models[std::size_t(H.model)];
            if (V.matched_fraction > st.best_matched_fraction) {
                st.best_matched_fraction = V.matched_fraction;
                st.best_rms_m = V.rms_m;
            }
            const double res = std::max(M.resolution_m, scene_resolution_m);
            const double max_rms = P.max_rms_resolutions * res;
            Detection d;
            d.model = H.model;
            d.name = M.name;
            d.model_to_scene = V.model_to_scene;
            d.matched_fraction = V.matched_fraction;
            d.rms_m = V.rms_m;
            d.score =
                V.matched_fraction * std::max(0.0, 1.0 - V.rms_m / max_rms);
            d.correspondences = int(H.group.size());
            // The fate is the first test the hypothesis fails, in the order
            // matched fraction, RMS, flat support, below a plane, free space
            // and then correspondences (which a better pose of an accepted
            // detection may override, below). Flat support: a match on one flat
            // face (a flange's face on the floor, its body sunk below it) fixes
            // no pose, so a flat match is kept only when the flat surface ends
            // where the model does (a face seen face on); the thickness is
            // measured for every hypothesis (reports and tuning).
            d.support_thickness_m =
                thinnest_spread(M.points.points, V.model_vertices);
            std::string fate;
            // Refused for few correspondences alone: kept aside, in case a pose
            // of the same model at the same place is accepted (below).
            bool few_only = false;
            if (V.matched < 3 || V.matched_fraction < P.min_matched_fraction)
                fate = "few matched";
            else if (V.rms_m > max_rms)
                fate = "rms";
            else if (d.support_thickness_m <
                     P.min_support_thickness_resolutions * res) {
                // Flat: a face of the model seen face on, or a plane the face
                // was matched on (pose/flat_continuation.h).
                const auto& D = data[std::size_t(H.model)];
                const FlatContinuation fc = flat_continuation(
                    M.points.points, V.model_vertices, *D.vertex_tree, scene,
                    tree, V.model_to_scene, D.centroid,
                    {.radius_m = 0.5 * P.flat_continuation_radius * D.diameter,
                     .plane_tolerance_m =
                         P.flat_plane_tolerance_resolutions * res,
                     .normal_deg = P.flat_normal_deg,
                     .surface_distance_m =
                         P.verify.final_distance_resolutions * res});
                d.flat_continuation = fc.share();
                d.flat_enclosed = fc.enclosed;
                // The matched face's own scene points lie in its plane: with
                // fewer than 3 of them there the plane is not the face's.
                bool keep = fc.on_model >= 3 &&
                            d.flat_continuation <= P.max_flat_continuation &&
                            fc.enclosed <= P.max_flat_enclosed;
                // A face-on view shows nothing in front of the face: the
                // model's other sensor-facing parts (a flange's hub, when it is
                // matched back for face) must not stand in seen free space, at
                // a margin of flat_free_space_margin_resolutions.
                if (keep) {
                    d.flat_free_space_conflict =
                        view.check(M.points, V.model_to_scene,
                                   P.flat_free_space_margin_resolutions * res,
                                   P.free_space_along_plane, P.free_space_rays,
                                   P.free_space_cast_model >= 1 ? &M.faces
                                                                : nullptr)
                            .conflict_fraction();
                    keep = d.flat_free_space_conflict <=
                           P.max_flat_free_space_conflict;
                }
                if (!keep) fate = "flat support";
            }
            // The second pass looks where the first found nothing, among
            // clutter: its poses need more correspondences.
            if (fate.empty() && pass > 0 &&
                int(H.group.size()) < P.second_pass_min_correspondences)
                fate = "few correspondences";
            if (fate.empty() && int(H.group.size()) < P.min_correspondences &&
                !(int(H.group.size()) >= P.small_group_correspondences &&
                  V.matched_fraction >= P.small_group_min_matched_fraction)) {
                if (P.better_pose_fraction > 0)
                    few_only = true;
                else
                    fate = "few correspondences";
            }
            // The physical tests (costlier) only for hypotheses the others
            // left.
            if (fate.empty())
                fate = physical_fate(H.model, V.model_to_scene, d);
            if (fate.empty() && few_only) fate = "few correspondences";
            result.verified.push_back({d, fate});
            if (!fate.empty() && !(few_only && fate == "few correspondences"))
                continue;
            std::vector<int> sp = V.scene_points;
            std::sort(sp.begin(), sp.end());
            sp.erase(std::unique(sp.begin(), sp.end()), sp.end());
            (few_only ? alternates : accepted)
                .push_back({d, std::move(sp), result.verified.size() - 1});
        }
        result.timing.verify += seconds_since(t0);
    };

    // The first pass: scene_fraction of the scene's points, chosen by a
    // partial Fisher-Yates shuffle.
    t0 = Clock::now();
    std::vector<int> pick(static_cast<std::size_t>(N));
    std::iota(pick.begin(), pick.end(), 0);
    const int count = std::clamp(int(std::lround(P.scene_fraction * N)), 1, N);
    for (int i = 0; i < count; ++i) {
        std::uniform_int_distribution<int> u(i, N - 1);
        std::swap(pick[std::size_t(i)], pick[std::size_t(u(rng))]);
    }
    pick.resize(std::size_t(count));
    std::sort(pick.begin(), pick.end());
    result.timing.spin += seconds_since(t0);
    run_pass(pick, 0, P.max_hypotheses);
    // The second pass looks again where the first found nothing: a small
    // object (a far flange) got too few of the first pass's points to be
    // hypothesized. It takes the first pass's points that no accepted pose
    // explains and second_pass_fraction of the scene's other points that none
    // explains (a point is explained within explained_distance_resolutions of
    // the posed model's vertices). With regroup_unexplained and no share of
    // other points, it regroups the first pass's unexplained points alone:
    // their correspondences are reused, and no spin image is computed.
    if (P.second_pass_fraction > 0 || P.regroup_unexplained) {
        t0 = Clock::now();
        std::vector<char> explained(static_cast<std::size_t>(N), 0);
        for (const auto& a : accepted) {
            const auto& D = data[std::size_t(a.det.model)];
            const double tol = explained_tol(a.det.model);
            const KdTree surface(
                posed_points(models[std::size_t(a.det.model)].points.points,
                             a.det.model_to_scene));
            for (const Neighbor& n :
                 tree.radius(a.det.model_to_scene * D.centroid, D.radius + tol))
                if (!explained[std::size_t(n.index)] &&
                    explains(surface, scene.points.row(n.index).transpose(),
                             tol))
                    explained[std::size_t(n.index)] = 1;
        }
        std::vector<int> second, pool;
        for (int i : pick)
            if (!explained[std::size_t(i)]) second.push_back(i);
        for (int i = 0; i < N; ++i)
            if (!explained[std::size_t(i)] && !compared[std::size_t(i)])
                pool.push_back(i);
        const int more = std::min(
            int(pool.size()),
            int(std::lround(P.second_pass_fraction * double(pool.size()))));
        for (int i = 0; i < more; ++i) {
            std::uniform_int_distribution<int> u(i, int(pool.size()) - 1);
            std::swap(pool[std::size_t(i)], pool[std::size_t(u(rng))]);
        }
        second.insert(second.end(), pool.begin(), pool.begin() + more);
        std::sort(second.begin(), second.end());
        result.timing.spin += seconds_since(t0);
        if (more > 0 || (P.regroup_unexplained && !second.empty()))
            run_pass(second, 1, P.second_pass_max_hypotheses);
    }
    t0 = Clock::now();
    // A pose of an accepted detection's model at the same place that was
    // refused only for gathering few correspondences, but matches clearly
    // more of the model, replaces it: the accepted one says the model is
    // there, and the better fit is the better pose of it.
    for (const auto& alt : alternates) {
        const auto& D = data[std::size_t(alt.det.model)];
        Accepted* worst = nullptr;
        for (auto& a : accepted) {
            if (a.det.model != alt.det.model) continue;
            const double dist = (a.det.model_to_scene * D.centroid -
                                 alt.det.model_to_scene * D.centroid)
                                    .norm();
            if (dist >= P.duplicate_distance_fraction * D.diameter) continue;
            if (alt.det.matched_fraction <
                P.better_pose_fraction * a.det.matched_fraction)
                continue;
            if (!worst || a.det.matched_fraction < worst->det.matched_fraction)
                worst = &a;
        }
        if (!worst) continue;
        result.verified[worst->verified].fate = "duplicate";
        *worst = alt;
    }
    // Duplicates are resolved in favour of the detection that explains more
    // of the scene (matched points weighed by fit), so a small model matched
    // on part of a larger one (a flange on a valve's flange) gives way to it.
    auto explained = [](const Accepted& a) {
        return double(a.scene_points.size()) * a.det.score /
               std::max(1e-12, a.det.matched_fraction);
    };
    std::stable_sort(accepted.begin(), accepted.end(),
                     [&](const Accepted& a, const Accepted& b) {
                         return explained(a) > explained(b);
                     });
    std::vector<const Accepted*> kept;
    // The posed surface of each kept detection, to ask whether it already
    // explains a weaker detection's scene points (a look-alike part: an elbow
    // on a pump's flanged nozzle).
    std::vector<std::unique_ptr<KdTree>> kept_surface;
    for (const auto& a : accepted) {
        bool dup = false;
        for (std::size_t ki = 0; ki < kept.size() && !dup; ++ki) {
            const Accepted* k = kept[ki];
            const double tol = explained_tol(k->det.model);
            std::size_t explained_by_k = 0;
            for (int sp : a.scene_points)
                explained_by_k += explains(
                    *kept_surface[ki], scene.points.row(sp).transpose(), tol);
            if (double(explained_by_k) >
                P.max_shared_fraction * double(a.scene_points.size()))
                dup = true;
            if (a.det.model == k->det.model) {
                const auto& D = data[std::size_t(a.det.model)];
                const double dist = (a.det.model_to_scene * D.centroid -
                                     k->det.model_to_scene * D.centroid)
                                        .norm();
                if (dist < P.duplicate_distance_fraction * D.diameter)
                    dup = true;
            }
            // Any two detections explaining mostly the same scene points.
            std::size_t shared = 0;
            for (int s : a.scene_points)
                shared += std::binary_search(k->scene_points.begin(),
                                             k->scene_points.end(), s);
            if (double(shared) > P.max_shared_fraction *
                                     double(std::min(a.scene_points.size(),
                                                     k->scene_points.size())))
                dup = true;
            if (dup) break;
        }
        result.verified[a.verified].fate = dup ? "duplicate" : "accepted";
        if (!dup) {
            kept.push_back(&a);
            kept_surface.push_back(std::make_unique<KdTree>(
                posed_points(models[std::size_t(a.det.model)].points.points,
                             a.det.model_to_scene)));
        }
    }
    // Containment, whatever the order: a kept detection whose scene points
    // lie mostly on another kept detection's posed surface, while that one's
    // lie mostly off it, is a part of the other that looks alike (a flange on
    // a pump's flanged nozzle, which explains fewer scene points only because
    // the pump's mesh is coarser).
    if (P.max_contained_fraction < 1 && kept.size() > 1) {
        auto explained_by = [&](std::size_t a, std::size_t b) {
            const double tol = explained_tol(kept[b]->det.model);
            std::size_t n = 0;
            for (int sp : kept[a]->scene_points)
                n += explains(*kept_surface[b],
                              scene.points.row(sp).transpose(), tol);
            return double(n) /
                   std::max<double>(1.0, double(kept[a]->scene_points.size()));
        };
        std::vector<char> drop(kept.size(), 0);
        for (std::size_t a = 0; a < kept.size(); ++a)
            for (std::size_t b = 0; b < kept.size() && !drop[a]; ++b) {
                if (a == b || kept[a]->det.model == kept[b]->det.model)
                    continue;
                if (explained_by(a, b) > P.max_contained_fraction &&
                    explained_by(b, a) < P.max_shared_fraction)
                    drop[a] = 1;
            }
        std::vector<const Accepted*> left;
        std::vector<std::unique_ptr<KdTree>> left_surface;
        for (std::size_t a = 0; a < kept.size(); ++a) {
            if (drop[a]) {
                result.verified[kept[a]->verified].fate = "duplicate";
                continue;
            }
            left.push_back(kept[a]);
            left_surface.push_back(std::move(kept_surface[a]));
        }
        kept = std::move(left);
        kept_surface = std::move(left_surface);
    }
    // Each detection's pose is polished by more all-vertex ICP passes (the
    // verification stops early to keep wrong hypotheses cheap); its measures
    // stay those it was accepted with.
    //
    // Before that, a pose and its near-symmetric turns, which look alike to
    // spin images and to the remeshed model, are told apart by the detailed
    // surface. The scene points compared are those within the model's
    // bounding sphere about its centre, which every turn leaves in place, so
    // all turns are scored on the same points: first every turn on a few of
    // them, then the best few turns on more.
    //
    // Whether a model's turns are compared, and whether they are put to the
    // free-space test first (used below and in the loop).
    const auto compares_turns = [&](const ModelData& D) {
        return P.resolve_near_symmetries && !D.symmetries.empty() &&
               D.detail != nullptr;
    };
    const auto tests_turn_rays = [&](const ModelData& D) {
        return compares_turns(D) && !D.ring && P.turn_free_space_slack >= 0;
    };
    // Other poses of each kept detection's object: verified hypotheses of
    // its model at its place (centroid within duplicate_distance_fraction)
    // that were lost as duplicates, or refused for flat support or few
    // correspondences, and match at least turn_min_matched_share of what it
    // matched. The detailed surface picks among them and the pose
    // (place_rivals). A pose that is the same as the detection's, as one of
    // its near-symmetric turns (those are compared anyway) or as a rival
    // taken before is skipped; the most matched come first.
    std::vector<std::vector<Eigen::Isometry3d>> place_rivals(kept.size());
    if (P.place_rivals > 0 && P.resolve_near_symmetries) {
        std::vector<std::size_t> order(result.verified.size());
        std::iota(order.begin(), order.end(), std::size_t(0));
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) {
                             return result.verified[a].pose.matched_fraction >
                                    result.verified[b].pose.matched_fraction;
                         });
        for (std::size_t ki = 0; ki < kept.size(); ++ki) {
            const Accepted* k = kept[ki];
            const auto& D = data[std::size_t(k->det.model)];
            if (!D.detail) continue;
            const Eigen::Isometry3d& T = k->det.model_to_scene;
            std::vector<Eigen::Matrix3d> taken{T.linear()};
            for (const auto& sym : D.symmetries)
                taken.push_back((T * sym.transform).linear());
            for (std::size_t j : order) {
                if (int(place_rivals[ki].size()) >= P.place_rivals) break;
                const VerifiedHypothesis& v = result.verified[j];
                if (j == k->verified || v.pose.model != k->det.model) continue;
                // A duplicate passed every acceptance test; the others may
                // have been refused before the plane, free-space and hull
                // tests, and are put to them below.
                const bool tested = v.fate == "duplicate";
                if (!(tested || v.fate == "flat support" ||
                      v.fate == "few correspondences"))
                    continue;
                if (v.pose.matched_fraction <
                    P.turn_min_matched_share * k->det.matched_fraction)
                    break;  // in order: none after it matches more
                const Eigen::Isometry3d& R = v.pose.model_to_scene;
                if ((R * D.centroid - T * D.centroid).norm() >=
                    P.duplicate_distance_fraction * D.diameter)
                    continue;
                bool same = false;
                for (const auto& t : taken)
                    same = same ||
                           same_pose(t.transpose() * R.linear(), D.symmetries,
                                     P.symmetry.min_turn_deg);
                if (same) continue;
                if (!tested) {
                    Detection measures;
                    if (!physical_fate(v.pose.model, R, measures).empty())
                        continue;
                }
                taken.push_back(R.linear());
                place_rivals[ki].push_back(R);
            }
        }
    }
    // The turns are compared on the finer scene when there is one; its tree
    // and rays are built only when some detection needs them.
    std::unique_ptr<KdTree> fine_tree;
    std::unique_ptr<SensorView> fine_view;
    if (detail) {
        bool fit = false, rays = false;
        for (std::size_t ki = 0; ki < kept.size(); ++ki) {
            const auto& D = data[std::size_t(kept[ki]->det.model)];
            fit = fit || compares_turns(D) || !place_rivals[ki].empty();
            rays = rays || tests_turn_rays(D);
        }
        if (fit) fine_tree = std::make_unique<KdTree>(detail->points);
        if (rays)
            fine_view = std::make_unique<SensorView>(detail->points,
                                                     detail->resolution_m);
    }
    const KdTree& turn_tree = fine_tree ? *fine_tree : tree;
    const SensorView& turn_view = fine_view ? *fine_view : view;
    const Points3& turn_points = fine_tree ? detail->points : scene.points;
    const double turn_res =
        fine_tree ? detail->resolution_m : scene_resolution_m;
    // The turn scene's points within a sphere, in scene order (the poses
    // compared are scored on the same points).
    const auto turn_points_within = [&](const Eigen::Vector3d& c, double r) {
        std::vector<int> inside;
        for (const Neighbor& n : turn_tree.radius(c, r))
            inside.push_back(int(n.index));
        std::sort(inside.begin(), inside.end());
        return inside;
    };
    std::vector<Detection> polished(kept.size());
    arena.execute([&] {
        tbb::parallel_for(0, int(kept.size()), [&](int ki) {
            const Accepted* k = kept[std::size_t(ki)];
            const auto& D = data[std::size_t(k->det.model)];
            const auto& M = models[std::size_t(k->det.model)];
            const double tol =
                std::max(P.symmetry_fit_tolerance_resolutions * turn_res,
                         D.detail_spacing);
            // A pose's near-symmetric turns compared (when the model's are):
            // the winner (`start`, turned by `deg`; the pose itself when 0),
            // its margin and rival turns (model -> model after it), and those
            // of the pose in case the turn is dropped.
            struct Turned {
                Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
                double deg = 0;
                bool pose_refuted = false;
                double margin = std::numeric_limits<double>::infinity();
                double margin_of_pose = margin;
                std::vector<Eigen::Isometry3d> rivals, rivals_of_pose;
            };
            auto compare_turns = [&](const Eigen::Isometry3d& pose) {
                Turned t;
                t.start = pose;
                if (!compares_turns(D)) return t;
                const std::vector<int> inside = turn_points_within(
                    pose * D.detail_centre, D.detail_radius + tol);
                SymmetricTurnParams tp;
                tp.min_z = D.ring ? P.ring_symmetry_min_z : P.symmetry_min_z;
                tp.fit_points = P.symmetry_fit_points;
                tp.finalists = P.symmetry_finalists;
                tp.same_pose_deg = P.symmetry.min_turn_deg;
                tp.alternative_z = P.turn_alternative_z;
                // Turns standing in free space the sensor saw through are
                // ruled out first (the pose, too), by the free-space test
                // cast into the model: a fan turned off its blade pitch
                // puts blades across the gaps between them.
                std::vector<char> refuted;
                if (tests_turn_rays(D)) {
                    const double margin = P.free_space_margin_resolutions *
                                          std::max(M.resolution_m, turn_res);
                    std::vector<double> share;
                    auto conflict = [&](const Eigen::Isometry3d& T) {
                        return turn_view
                            .check(M.points, T, margin,
                                   P.free_space_along_plane, P.free_space_rays,
                                   &M.faces)
                            .conflict_fraction();
                    };
                    share.push_back(conflict(pose));
                    for (const auto& sym : D.symmetries)
                        share.push_back(conflict(pose * sym.transform));
                    // An exact twin differs from the pose only by the
                    // remesh: the same pose, which does not refute it.
                    refuted = refuted_turns(
                        share, D.symmetries, tp.same_pose_deg,
                        P.turn_free_space_ratio, P.turn_free_space_slack);
                }
                const SymmetricTurn turn =
                    best_symmetric_turn(*D.detail, turn_points, inside, pose,
                                        D.symmetries, tol, tp, refuted);
                t.pose_refuted = !refuted.empty() && refuted[0];
                t.margin = turn.margin_z;
                t.rivals = turn.alternatives;
                t.margin_of_pose = turn.margin_z_of_pose;
                t.rivals_of_pose = turn.alternatives_of_pose;
                if (turn.symmetry >= 0) {
                    t.start = turn.model_to_scene;
                    t.deg = D.symmetries[std::size_t(turn.symmetry)].angle_deg;
                }
                return t;
            };
            // First the pose among the other poses of its object
            // (place_rivals): the one that fits the detailed surface best
            // goes on as the pose whose turns are compared.
            Eigen::Isometry3d base = k->det.model_to_scene;
            bool rival_won = false;
            double place_margin = std::numeric_limits<double>::infinity();
            if (const auto& others = place_rivals[std::size_t(ki)];
                !others.empty()) {
                std::vector<Eigen::Isometry3d> poses{base};
                const Eigen::Vector3d c = base * D.detail_centre;
                double shift = 0;
                for (const auto& R : others) {
                    poses.push_back(R);
                    shift = std::max(shift, (R * D.detail_centre - c).norm());
                }
                const PoseChoice choice = best_fitting_pose(
                    *D.detail, turn_points,
                    turn_points_within(c, D.detail_radius + tol + shift), poses,
                    tol, P.symmetry_fit_points,
                    D.ring ? P.ring_symmetry_min_z : P.symmetry_min_z);
                place_margin = choice.margin_z;
                if (choice.index > 0) {
                    base = poses[std::size_t(choice.index)];
                    rival_won = true;
                }
            }
            // The polish: each detection's pose is polished by more
            // all-vertex ICP passes, and must then match as much as the
            // accepted pose (a turned one, or another hypothesis's,
            // turn_min_matched_share of it). A turn that does not is dropped
            // and the pose it turned polished instead; a rival that does not
            // either gives way to the accepted pose (attempted again, with
            // its own turns). `out` gets the pose (the base unpolished when
            // its polish fails) and its turn measures; returns whether a
            // polish met its bar (or none was asked for).
            std::vector<int> all(static_cast<std::size_t>(M.points.size()));
            std::iota(all.begin(), all.end(), 0);
            VerifyParams vp = P.verify;
            vp.max_iterations = 1;
            vp.all_vertex_iterations = std::max(1, P.polish_iterations);
            const double res = std::max(M.resolution_m, scene_resolution_m);
            const double need =
                k->det.matched_fraction * double(M.points.size());
            const double need_moved = P.turn_min_matched_share * need;
            auto attempt = [&](const Eigen::Isometry3d& pose, bool rival,
                               Detection& out) {
                const Turned t = compare_turns(pose);
                out = k->det;
                out.place_rival = rival;
                out.place_margin_z = place_margin;
                out.verified_pose_refuted = t.pose_refuted;
                auto set = [&](const Eigen::Isometry3d& T, double deg,
                               double margin,
                               const std::vector<Eigen::Isometry3d>& rv) {
                    out.model_to_scene = T;
                    out.symmetric_turn_deg = deg;
                    out.turn_margin_z = margin;
                    out.turn_alternatives.clear();
                    for (const auto& r : rv)
                        out.turn_alternatives.push_back(T * r);
                };
                set(pose, 0, t.margin, t.rivals);
                if (P.polish_iterations <= 0 && t.deg == 0) return true;
                VerifiedPose V = verify_pose(M.points, D.adjacency, scene, tree,
                                             t.start, all, res, vp);
                if (V.matched >= (t.deg != 0 || rival ? need_moved : need)) {
                    set(V.model_to_scene, t.deg, t.margin, t.rivals);
                    return true;
                }
                if (t.deg == 0) return false;
                // The pose it turned stays: its own margin (below -min_z, as
                // the turn fit better by that, unless it was refuted: then
                // the detection is ambiguous, below) and rivals.
                set(pose, 0, t.margin_of_pose, t.rivals_of_pose);
                // No polish asked for: the pose stays as it is, as when it
                // was not turned.
                if (P.polish_iterations <= 0) return true;
                V = verify_pose(M.points, D.adjacency, scene, tree, pose, all,
                                res, vp);
                if (V.matched < (rival ? need_moved : need)) return false;
                set(V.model_to_scene, 0, t.margin_of_pose, t.rivals_of_pose);
                return true;
            };
            Detection out;
            if (!attempt(base, rival_won, out) && rival_won)
                attempt(k->det.model_to_scene, false, out);
            polished[std::size_t(ki)] = std::move(out);
        });
    });
    // A detection whose turn the detailed surface cannot tell from a rival
    // turn (margin below ambiguous_turn_margin_z) is reported apart, as
    // ambiguous; so is one whose verified pose stood in seen free space,
    // unless a turn replaced it that beats its rivals by symmetry_min_z too
    // (with symmetry_min_z 0, the default, the margin bar alone decides).
    for (std::size_t ki = 0; ki < polished.size(); ++ki) {
        const Detection& pd = polished[ki];
        const auto& D = data[std::size_t(pd.model)];
        const bool ambiguous =
            !D.ring && (pd.turn_margin_z < P.ambiguous_turn_margin_z ||
                        (pd.verified_pose_refuted &&
                         (pd.symmetric_turn_deg == 0 ||
                          pd.turn_margin_z < P.symmetry_min_z)));
        if (ambiguous) {
            result.verified[kept[ki]->verified].fate = "ambiguous turn";
            result.ambiguous.push_back(std::move(polished[ki]));
        } else {
            result.detections.push_back(std::move(polished[ki]));
        }
    }
    auto by_score = [](const Detection& a, const Detection& b) {
        return a.score > b.score;
    };
    std::stable_sort(result.detections.begin(), result.detections.end(),
                     by_score);
    std::stable_sort(result.ambiguous.begin(), result.ambiguous.end(),
                     by_score);
    result.timing.verify += seconds_since(t0);
    return result;
}

}  // namespace artisan
