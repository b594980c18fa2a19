// Turns: a pose and its near-symmetric turns (a fan turned by a blade pitch,
// a flange by any angle), which look alike to spin images and to the
// remeshed model, are told apart by the detailed surface (pose/
// surface_fit.h) on the finest scan there is. Turns standing in free space
// the sensor saw through are ruled out first. The same fit picks among a
// detection's pose and its place rivals.
#include <algorithm>

#include "artisan/pose/surface_fit.h"
#include "stages.h"

namespace artisan::detail {

bool compares_turns(const ModelData& D, const TurnParams& P) {
    return P.resolve_near_symmetries && !D.symmetries.empty() && D.detail != nullptr;
}

bool tests_turn_rays(const ModelData& D, const TurnParams& P) {
    return compares_turns(D, P) && !D.ring && P.free_space_slack >= 0;
}

TurnScene::TurnScene(const SceneContext& ctx, const SceneDetail* detail,
                     const Kept& kept,
                     const std::vector<std::vector<Eigen::Isometry3d>>& rivals,
                     const Library& lib, const TurnParams& P) {
    // The finer scene's tree and rays are built only when some detection
    // needs them.
    if (detail) {
        bool fit = false, rays = false;
        for (std::size_t ki = 0; ki < kept.detections.size(); ++ki) {
            const auto& D = lib.data[std::size_t(kept.detections[ki]->det.model)];
            fit = fit || compares_turns(D, P) || !rivals[ki].empty();
            rays = rays || tests_turn_rays(D, P);
        }
        if (fit) fine_tree = std::make_unique<KdTree>(detail->points);
        if (rays)
            fine_view = std::make_unique<SensorView>(detail->points, detail->resolution_m);
    }
    tree = fine_tree ? fine_tree.get() : &ctx.tree;
    view = fine_view ? fine_view.get() : &ctx.view;
    points = fine_tree ? &detail->points : &ctx.scene.points;
    resolution_m = fine_tree ? detail->resolution_m : ctx.resolution_m;
}

std::vector<int> TurnScene::within(const Eigen::Vector3d& c, double r) const {
    std::vector<int> inside;
    for (const Neighbor& n : tree->radius(c, r)) inside.push_back(int(n.index));
    std::sort(inside.begin(), inside.end());
    return inside;
}

double turn_tolerance(const TurnScene& ts, const ModelData& D, const TurnParams& P) {
    return std::max(P.fit_tolerance_resolutions * ts.resolution_m, D.detail_spacing);
}

TurnChoice choose_turn(const Eigen::Isometry3d& pose, const TurnScene& ts,
                       const RecognitionModel& M, const ModelData& D,
                       const RecognizeParams& RP) {
    const TurnParams& P = RP.turns;
    const FreeSpaceParams& S = RP.acceptance.free_space;
    TurnChoice t;
    t.start = pose;
    if (!compares_turns(D, P)) return t;
    const double tol = turn_tolerance(ts, D, P);
    // The scene points within the model's bounding sphere about its centre,
    // which every turn leaves in place: all turns are scored on the same
    // points.
    const std::vector<int> inside = ts.within(pose * D.detail_centre, D.detail_radius + tol);
    SymmetricTurnParams tp = P.fit;
    if (D.ring) tp.min_z = P.ring_min_z;
    // Turns standing in free space the sensor saw through are ruled out
    // first (the pose, too), by the free-space test cast into the model: a
    // fan turned off its blade pitch puts blades across the gaps between
    // them. An exact twin differs from the pose only by the remesh: the same
    // pose, which does not refute it.
    std::vector<char> refuted;
    if (tests_turn_rays(D, P)) {
        const double margin = S.margin_resolutions *
                              std::max(M.resolution_m, ts.resolution_m);
        const int rays = free_space_rays(S, M, ts.resolution_m);
        auto conflict = [&](const Eigen::Isometry3d& T) {
            return ts.view->check(M.points, T, margin, S.along_plane, rays,
                                  &M.faces)
                .conflict_fraction();
        };
        std::vector<double> share{conflict(pose)};
        for (const auto& sym : D.symmetries) share.push_back(conflict(pose * sym.transform));
        refuted = refuted_turns(share, D.symmetries, tp.same_pose_deg,
                                P.free_space_ratio, P.free_space_slack);
    }
    const SymmetricTurn turn = best_symmetric_turn(*D.detail, *ts.points, inside, pose,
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
}

Eigen::Isometry3d choose_place_pose(const Eigen::Isometry3d& pose,
                                    const std::vector<Eigen::Isometry3d>& rivals,
                                    const TurnScene& ts, const ModelData& D,
                                    const TurnParams& P, bool& rival_won,
                                    double& margin_z) {
    rival_won = false;
    margin_z = std::numeric_limits<double>::infinity();
    if (rivals.empty()) return pose;
    const double tol = turn_tolerance(ts, D, P);
    std::vector<Eigen::Isometry3d> poses{pose};
    const Eigen::Vector3d c = pose * D.detail_centre;
    double shift = 0;
    for (const auto& R : rivals) {
        poses.push_back(R);
        shift = std::max(shift, (R * D.detail_centre - c).norm());
    }
    const PoseChoice choice = best_fitting_pose(
        *D.detail, *ts.points, ts.within(c, D.detail_radius + tol + shift), poses,
        tol, P.fit.fit_points, D.ring ? P.ring_min_z : P.fit.min_z);
    margin_z = choice.margin_z;
    if (choice.index <= 0) return pose;
    rival_won = true;
    return poses[std::size_t(choice.index)];
}

}  // namespace artisan::detail
