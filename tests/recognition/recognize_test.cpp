// Recognition end to end in the library: sample models imported and remeshed
// as `artisan import` does, scenes from the simulated scanner, the
// recognizer's detections compared with the ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <string>

#include "artisan/core/error.h"
#include "artisan/import/import_mesh.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/pose/pose_error.h"
#include "artisan/recognition/recognize.h"
#include "artisan/scene/process_scene.h"
#include "artisan/sensor/median_of_frames.h"
#include "artisan/match/library_index.h"
#include "artisan/sensor/simulate_scan.h"
#include "artisan/spin/model_stack.h"
#include "artisan/spin/compute_spin_images.h"

namespace artisan {
namespace {

std::string samples() {
    const char* s = std::getenv("ARTISAN_SOURCE_DIR");
    return std::string(s ? s : ".") + "/samples/models/";
}

struct Built {
    RecognitionModel model;
    Mesh mesh;
};

/// A model as `artisan import` builds it (default remeshing, bin = resolution).
const Built& built(const std::string& name) {
    static std::map<std::string, Built> cache;
    auto it = cache.find(name);
    if (it != cache.end()) return it->second;
    static const std::map<std::string, std::pair<std::string, std::string>>
        files = {{"valve", {"valve.stl", "mm"}},
                 {"flange", {"flange.ply", "in"}},
                 {"pump", {"pump.dae", "mm"}},
                 {"elbow", {"elbow.obj", "mm"}}};
    const auto& [file, unit] = files.at(name);
    import::ImportParams ip;
    ip.unit = unit;
    ip.unit_is_explicit = true;
    const auto imp = import::import_mesh(samples() + file, ip);
    const RemeshResult rem = remesh_isotropic(imp.mesh, {});
    Built b;
    b.mesh = rem.mesh;
    b.model.name = name;
    b.model.points = make_oriented_points(rem.mesh);
    b.model.faces = mesh_faces(rem.mesh);
    b.model.resolution_m = rem.after.median_m;
    b.model.params.bin_size_m = rem.after.median_m;
    b.model.stack =
        compute_spin_images(b.model.points, b.model.points, b.model.params);
    return cache.emplace(name, std::move(b)).first->second;
}

std::vector<RecognitionModel> models(const std::vector<std::string>& names) {
    std::vector<RecognitionModel> out;
    for (const auto& n : names) out.push_back(built(n).model);
    return out;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    return q.normalized().toRotationMatrix();
}

/// The model at 2 m in front of the laser scanner (sensor frame = world).
SceneObject place(const std::string& name, const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& at) {
    const Built& b = built(name);
    const Eigen::Vector3d c =
        b.model.points.points.colwise().mean().transpose();
    SceneObject o;
    o.name = name;
    o.mesh = b.mesh;
    o.model_to_world.linear() = R;
    o.model_to_world.translation() = at - R * c;
    return o;
}

SceneObject box(const Eigen::Vector3d& size, const Eigen::Vector3d& at) {
    Points3 V(8, 3);
    for (int i = 0; i < 8; ++i)
        V.row(i) << (i & 1 ? 0.5 : -0.5) * size.x(),
            (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z();
    Faces3 F(12, 3);
    F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7,
        0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
    SceneObject o;
    o.name = "box";
    o.clutter = true;
    o.mesh = mesh_from_arrays(V, F);
    o.model_to_world = Eigen::Translation3d(at) * Eigen::Isometry3d::Identity();
    return o;
}

ScanNoiseParams no_noise() {
    ScanNoiseParams n;
    n.range_sigma_m = 0;
    n.shiny_bias_m_per_rad = 0;
    n.dropout_probability = 0;
    n.mixed_pixels = false;
    n.quantize = false;
    return n;
}

/// Scans the objects in front of a wall 3 m away (a scene has a background:
/// rays that pass a wrongly posed model show the wall behind it).
OrganizedCloud scan_cloud(std::vector<SceneObject> objects,
                          const ScanNoiseParams& noise, int frames,
                          std::vector<ScanGroundTruth>* truth, Seed seed = 11) {
    objects.push_back(box({1.4, 1.4, 0.05}, {0.0, 0.0, 2.9}));
    objects.back().name = "wall";
    const SimulatedScan s =
        simulate_scan(objects, SensorModel::laser_scanner(),
                      Eigen::Isometry3d::Identity(), frames, noise, seed);
    if (truth) *truth = s.truth;
    const RangeImage img =
        frames > 1 ? median_of_frames(s.frames) : s.frames.front();
    return to_organized_cloud(img);
}

/// The same, processed with process_scene's defaults.
ProcessedScene scan(std::vector<SceneObject> objects,
                    const ScanNoiseParams& noise, int frames,
                    std::vector<ScanGroundTruth>* truth, Seed seed = 11) {
    return process_scene(
        scan_cloud(std::move(objects), noise, frames, truth, seed));
}

std::string report(const RecognitionResult& r) {
    std::string s = "sampled " + std::to_string(r.sampled_points) + " of " +
                    std::to_string(r.scene_points) + "\n";
    for (const auto& m : r.models)
        s += m.name + ": selected " + std::to_string(m.selected) +
             " filtered " + std::to_string(m.filtered) + " groups " +
             std::to_string(m.groups) + " best fraction " +
             std::to_string(m.best_matched_fraction) + " rms " +
             std::to_string(m.best_rms_m) + "\n";
    for (const auto& d : r.detections)
        s += "detected " + d.name + " fraction " +
             std::to_string(d.matched_fraction) + "\n";
    return s;
}

const Detection* find(const RecognitionResult& r, const std::string& name) {
    for (const auto& d : r.detections)
        if (d.name == name) return &d;
    return nullptr;
}

/// A detection's pose error against a scanned object's truth, with the
/// symmetries of its model (by name).
PoseError error_of(const Detection& d, const ScanGroundTruth& truth) {
    const auto& m = built(d.name).model;
    return pose_error(d.model_to_scene, truth.model_to_sensor, m.points.points,
                      m.resolution_m);
}

TEST(Recognize, CleanSceneOfTheModelsOwnMeshUnderRandomPoses) {
    const Recognizer rec(models({"valve", "pump", "elbow"}));
    std::mt19937_64 rng(2024);
    for (int trial = 0; trial < 4; ++trial) {
        const Eigen::Matrix3d R = random_rotation(rng);
        std::vector<ScanGroundTruth> truth;
        const ProcessedScene scene =
            scan({place("valve", R, {0.0, 0.0, 2.0})}, no_noise(), 1, &truth);
        const RecognitionResult r =
            rec.recognize(scene.points, scene.resolution_m);
        const Detection* d = find(r, "valve");
        ASSERT_NE(d, nullptr) << "trial " << trial << ": valve not found\n"
                              << report(r);
        const PoseError e = error_of(*d, truth[0]);
        EXPECT_LT(e.translation_m, 0.001) << "trial " << trial;
        EXPECT_LT(e.rotation_deg, 0.5) << "trial " << trial;
        EXPECT_EQ(r.detections.size(), 1u) << "trial " << trial << report(r);
        EXPECT_GT(d->matched_fraction, 0.2);
        // The valve's half turn about its stem is exact: it is the same
        // pose, so there is no rival turn and nothing ambiguous.
        EXPECT_TRUE(std::isinf(d->turn_margin_z)) << d->turn_margin_z;
        EXPECT_TRUE(d->turn_alternatives.empty());
        EXPECT_TRUE(r.ambiguous.empty()) << "trial " << trial;
    }
}

TEST(Recognize, LooksFromTheSensorOriginItIsGiven) {
    // The same scan in a frame whose origin is not the sensor (a Stanford
    // range grid's frame puts it under the object): recognized from the
    // sensor's place, the poses are those of the sensor frame moved by it;
    // taken as seen from the frame's origin instead, the right pose stands
    // in front of the surface seen through it and is refused (free space).
    const Recognizer rec(models({"valve"}));
    std::mt19937_64 rng(7);
    std::vector<ScanGroundTruth> truth;
    const ProcessedScene scene = scan(
        {place("valve", random_rotation(rng), {0.0, 0.0, 2.0})}, no_noise(), 1, &truth);
    const RecognitionResult at_sensor = rec.recognize(scene.points, scene.resolution_m);
    const Detection* d0 = find(at_sensor, "valve");
    ASSERT_NE(d0, nullptr) << report(at_sensor);

    // The scan's frame with its origin 2 m ahead of the sensor, beyond the valve.
    const Eigen::Vector3d o(0.3, -0.2, -2.4);
    OrientedPoints moved = scene.points;
    moved.points.rowwise() += o.transpose();
    const RecognitionResult r =
        rec.recognize(moved, scene.resolution_m, nullptr, o);
    ASSERT_EQ(r.detections.size(), at_sensor.detections.size()) << report(r);
    const Detection* d = find(r, "valve");
    ASSERT_NE(d, nullptr) << report(r);
    const Eigen::Isometry3d expected = Eigen::Translation3d(o) * d0->model_to_scene;
    EXPECT_LT((d->model_to_scene.translation() - expected.translation()).norm(), 1e-6);
    EXPECT_LT((d->model_to_scene.linear() - expected.linear()).norm(), 1e-6);
    // Every verified hypothesis, not only the detection, is moved back.
    ASSERT_EQ(r.verified.size(), at_sensor.verified.size());
    for (std::size_t i = 0; i < r.verified.size(); ++i) {
        const Eigen::Isometry3d moved_pose =
            Eigen::Translation3d(o) * at_sensor.verified[i].pose.model_to_scene;
        EXPECT_LT((r.verified[i].pose.model_to_scene.matrix() - moved_pose.matrix()).norm(), 1e-6)
            << "verified hypothesis " << i;
        EXPECT_EQ(r.verified[i].fate, at_sensor.verified[i].fate) << "verified hypothesis " << i;
    }

    const RecognitionResult from_origin = rec.recognize(moved, scene.resolution_m);
    EXPECT_EQ(find(from_origin, "valve"), nullptr) << report(from_origin);
    EXPECT_THROW(rec.recognize(moved, scene.resolution_m, nullptr,
                               Eigen::Vector3d(0, std::nan(""), 0)),
                 InputError);
}

TEST(Recognize, ModelOfRevolutionIsGroupedAlongRingsAndTurnedOntoItsBoltHoles) {
    // The flange (axis = the file's z) has a symmetry of revolution broken
    // only by its 8 bolt holes; the valve has a half turn, no ring.
    const Recognizer rec(models({"flange", "valve"}));
    ASSERT_TRUE(rec.revolution_axis(0).has_value());
    EXPECT_GT(std::abs(rec.revolution_axis(0)->axis.z()),
              std::cos(2.0 * M_PI / 180));
    EXPECT_FALSE(rec.revolution_axis(1).has_value());
    EXPECT_GE(rec.near_symmetries(0).size(), 100u);
    bool valve_half_turn = false;
    for (const auto& n : rec.near_symmetries(1))
        valve_half_turn = valve_half_turn || (n.angle_deg == 180.0 && n.exact);
    EXPECT_TRUE(valve_half_turn);
    std::mt19937_64 rng(7);
    int found = 0;
    for (int trial = 0; trial < 3; ++trial) {
        const Eigen::Matrix3d R = random_rotation(rng);
        std::vector<ScanGroundTruth> truth;
        const ProcessedScene scene =
            scan({place("flange", R, {0.0, 0.0, 1.5})}, no_noise(), 1, &truth);
        const RecognitionResult r =
            rec.recognize(scene.points, scene.resolution_m);
        for (const auto& x : r.detections)
            EXPECT_EQ(x.name, "flange") << "trial " << trial << report(r);
        const Detection* d = find(r, "flange");
        if (!d) continue;
        // Correct up to the bolt pitch (45 degrees, a true symmetry).
        const PoseError e = error_of(*d, truth[0]);
        EXPECT_LT(e.translation_m, 0.003) << "trial " << trial;
        EXPECT_LT(e.rotation_deg, 3.0) << "trial " << trial;
        ++found;
    }
    EXPECT_GE(found, 2);
}

TEST(Recognize, TurnsAreComparedOnTheSceneDetailWhenGiven) {
    // The flange recognized on its scan sub-sampled by 2, with the scan at
    // full resolution as the scene detail: its turn about the axis (left to
    // the detailed surface's fit, on the bolt holes) follows the detail. The
    // detail here is a scan of the flange turned by half a bolt pitch (22.5
    // degrees; the pitch, 45, is a true symmetry), so the turn reported is
    // off the sub-sampled scan's by that much, while without the detail it
    // is the sub-sampled scan's own.
    const Recognizer rec(models({"flange"}));
    std::mt19937_64 rng(7);
    // The turn about the model's axis (z) from pose `a` to pose `b`, modulo
    // the bolt pitch, in [0, 45).
    auto turn_deg = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
        const Eigen::Matrix3d rel = a.linear().transpose() * b.linear();
        const double t = std::atan2(rel(1, 0), rel(0, 0)) * 180 / M_PI;
        return std::fmod(std::fmod(t, 45.0) + 45.0, 45.0);
    };
    ProcessSceneParams coarse;
    coarse.grid.subsample = 2;
    int followed = 0, own = 0;
    std::string log;
    for (int trial = 0; trial < 3; ++trial) {
        const Eigen::Matrix3d R = random_rotation(rng);
        const Eigen::Matrix3d turned =
            R * Eigen::AngleAxisd(22.5 * M_PI / 180, Eigen::Vector3d::UnitZ())
                    .toRotationMatrix();
        std::vector<ScanGroundTruth> truth;
        const ProcessedScene scene =
            process_scene(scan_cloud({place("flange", R, {0.0, 0.0, 1.5})},
                                     no_noise(), 1, &truth),
                          coarse);
        const ProcessedScene fine =
            process_scene(scan_cloud({place("flange", turned, {0.0, 0.0, 1.5})},
                                     no_noise(), 1, nullptr));
        ASSERT_GT(scene.resolution_m, 1.5 * fine.resolution_m);
        const SceneDetail detail{.points = fine.points.points,
                                 .resolution_m = fine.resolution_m};
        const RecognitionResult with =
            rec.recognize(scene.points, scene.resolution_m, &detail);
        const RecognitionResult without =
            rec.recognize(scene.points, scene.resolution_m);
        const Detection* d = find(with, "flange");
        const Detection* d0 = find(without, "flange");
        if (!d || !d0) {
            log += "trial " + std::to_string(trial) + ": not found\n";
            continue;
        }
        // The turned scan's flange is where the coarse one is (turned about
        // its own axis through its centroid).
        EXPECT_LT((d->model_to_scene.translation() -
                   truth[0].model_to_sensor.translation())
                      .norm(),
                  0.005);
        const double t = turn_deg(truth[0].model_to_sensor, d->model_to_scene);
        const double t0 =
            turn_deg(truth[0].model_to_sensor, d0->model_to_scene);
        log += "trial " + std::to_string(trial) + ": turn " +
               std::to_string(t) + " deg with the detail, " +
               std::to_string(t0) + " without\n";
        followed += std::abs(t - 22.5) < 4.0;
        own += std::min(t0, 45.0 - t0) < 4.0;
    }
    EXPECT_GE(followed, 2) << log;
    EXPECT_GE(own, 2) << log;
}

TEST(Recognize, FlangeInFrontOfAFlatFaceIsFoundThoughItsFaceMatchesTheFlat) {
    // A flange's faces are flat annuli: spin images of a large flat surface
    // near other surfaces (here a board right behind the flange, seen around
    // it) match them better than the flange's own points do, so the most
    // similar correspondences all lie on the board, and so would every
    // hypothesis seeded from them. Seeds spread over scene points and the
    // screen of every ring hypothesis (RecognizeParams::ring_hypotheses,
    // max_ring_hypotheses) find the flange.
    const Recognizer rec(models({"flange", "valve"}));
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int found = 0;
    const int trials = 4;
    std::string misses;
    for (int trial = 0; trial < trials; ++trial) {
        // The face (the model's z = 0 side) towards the sensor, tilted by
        // 35-55 degrees about a random axis across the view, so that the rim
        // and hub show too (face on, the flange is flat: "flat support").
        const double across = 2 * M_PI * u(rng),
                     by = (35.0 + 20.0 * u(rng)) * M_PI / 180;
        const Eigen::Matrix3d R =
            (Eigen::AngleAxisd(
                 by, Eigen::Vector3d(std::cos(across), std::sin(across), 0.0)) *
             Eigen::AngleAxisd(2 * M_PI * u(rng), Eigen::Vector3d::UnitZ()))
                .toRotationMatrix();
        std::vector<ScanGroundTruth> truth;
        const ProcessedScene scene =
            scan({place("flange", R, {0.0, 0.0, 1.5}),
                  box({1.0, 1.0, 0.03}, {0.1, 0.05, 1.65})},
                 ScanNoiseParams{}, 1, &truth);
        const RecognitionResult r =
            rec.recognize(scene.points, scene.resolution_m);
        const Detection* d = find(r, "flange");
        if (!d) {
            misses +=
                "trial " + std::to_string(trial) + ": not found\n" + report(r);
            continue;
        }
        const PoseError e = error_of(*d, truth[0]);
        if (!(e.translation_m < 0.005 && e.rotation_deg < 5.0)) {
            misses += "trial " + std::to_string(trial) + ": " +
                      std::to_string(e.translation_m) + " m, " +
                      std::to_string(e.rotation_deg) + " deg\n";
            continue;
        }
        ++found;
    }
    // The plain seed order and the 16 most-inlier hypotheses found 2 of 4.
    EXPECT_GE(found, trials - 1) << misses;
}

TEST(Recognize, NoiseAndPartialOcclusion) {
    const Recognizer rec(models({"valve", "pump", "elbow"}));
    std::mt19937_64 rng(2024);  // the first pose of the clean test
    const Eigen::Matrix3d R = random_rotation(rng);
    // A board in front of one side of the valve hides part of it.
    std::vector<ScanGroundTruth> truth;
    const ProcessedScene scene =
        scan({place("valve", R, {0.0, 0.0, 2.2}),
              box({0.06, 0.6, 0.02}, {0.15, 0.0, 1.7})},
             ScanNoiseParams{}, 5, &truth);
    ASSERT_GT(truth[0].occlusion, 0.55);
    const RecognitionResult r = rec.recognize(scene.points, scene.resolution_m);
    const Detection* d = find(r, "valve");
    ASSERT_NE(d, nullptr) << "occlusion " << truth[0].occlusion << "\n"
                          << report(r);
    const PoseError e = error_of(*d, truth[0]);
    EXPECT_LT(e.translation_m, 0.005);
    EXPECT_LT(e.rotation_deg, 1.0);
    for (const auto& x : r.detections) EXPECT_EQ(x.name, "valve") << report(r);
}

// A pump and a valve in front of a wall, both found by the first pass at a
// scene_fraction of 0.02 (the second-pass and regroup tests); scanned once.
const ProcessedScene& pump_and_valve_scene() {
    static const ProcessedScene scene = [] {
        std::mt19937_64 rng(2024);
        const Eigen::Matrix3d R = random_rotation(rng);
        return scan({place("pump", random_rotation(rng), {-0.12, 0.0, 2.0}),
                     place("valve", R, {0.42, 0.1, 2.5})},
                    ScanNoiseParams{}, 3, nullptr);
    }();
    return scene;
}

// `two` has the detections of `one`, by model, in the same poses.
void expect_same_detections(const RecognitionResult& one,
                            const RecognitionResult& two) {
    ASSERT_EQ(two.detections.size(), one.detections.size()) << report(two);
    for (const auto& d : one.detections) {
        const Detection* e = find(two, d.name);
        ASSERT_NE(e, nullptr) << d.name << "\n" << report(two);
        EXPECT_TRUE(e->model_to_scene.isApprox(d.model_to_scene, 1e-9))
            << d.name;
    }
}

TEST(Recognize, SecondPassSamplesOnlyWhereNoDetectionExplainsTheScene) {
    // A pump and a valve in front of a wall, both found by the first pass.
    // The second pass gives spin images to scene points that neither
    // detection explains (the wall, the floor of the scan), and must leave
    // the first pass's detections as they are.
    const ProcessedScene& scene = pump_and_valve_scene();
    RecognizeParams p;
    p.selection.scene_fraction = 0.02;
    p.selection.at_model_resolution = false;  // a share of the scene's own points
    // The scan's own normals: refitted at the models' scale the wall and the
    // floor are planes whose images are not matched, and the second pass
    // would have no correspondences to show.
    p.scene_normals.radius_model_resolutions = 0;
    p.keep_correspondences = true;
    const auto one = Recognizer(models({"pump", "valve"}), p)
                         .recognize(scene.points, scene.resolution_m);
    p.second_pass.fraction = 0.1;
    const auto two = Recognizer(models({"pump", "valve"}), p)
                         .recognize(scene.points, scene.resolution_m);
    ASSERT_NE(find(one, "pump"), nullptr) << report(one);
    ASSERT_NE(find(one, "valve"), nullptr) << report(one);
    expect_same_detections(one, two);
    // The second pass's points: more than none, and fewer than a tenth of
    // the points the first pass left (the two objects explain many).
    const auto N = scene.points.size();
    const int first = int(std::lround(p.selection.scene_fraction * double(N)));
    EXPECT_EQ(one.sampled_points, first);
    const int more = two.sampled_points - first;
    EXPECT_GT(more, 0);
    EXPECT_LT(more, int(std::lround(0.1 * double(N - first))) * 9 / 10)
        << "sampled " << two.sampled_points << " of " << N;
    // None of its new points lies on a detected object: each is farther from
    // every posed model than the explained distance (1.5 resolutions, less
    // 2 mm for the polish that moved the poses after the pass).
    int checked = 0;
    for (std::size_t k = 0; k < one.models.size(); ++k) {
        const auto& a = one.models[k].selected_list;
        const auto& b = two.models[k].selected_list;
        ASSERT_GE(b.size(), a.size());
        for (std::size_t i = a.size(); i < b.size(); ++i) {
            const Eigen::Vector3d x = scene.points.points.row(b[i].scene);
            for (const auto& d : one.detections) {
                const auto& m = built(d.name).model;
                const double tol =
                    1.5 * std::max(m.resolution_m, scene.resolution_m) - 0.002;
                double best = INFINITY;
                for (Eigen::Index v = 0; v < m.points.size(); ++v)
                    best = std::min(
                        best,
                        (d.model_to_scene * m.points.points.row(v).transpose() -
                         x)
                            .norm());
                EXPECT_GT(best, tol)
                    << "scene point " << b[i].scene << " on " << d.name;
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 0);
}

TEST(Recognize, RegroupReusesTheFirstPassPointsAndKeepsItsDetections) {
    // The regroup (regroup_unexplained, a second pass with no share of new
    // points) groups again the correspondences of the first pass's points
    // that no detection explains: it computes no spin image, and the first
    // pass's detections stay as they are.
    const ProcessedScene& scene = pump_and_valve_scene();
    RecognizeParams p;
    p.selection.scene_fraction = 0.02;
    p.selection.at_model_resolution = false;
    p.scene_normals.radius_model_resolutions = 0;  // as in the test above
    p.second_pass.regroup_unexplained = false;
    const auto one = Recognizer(models({"pump", "valve"}), p)
                         .recognize(scene.points, scene.resolution_m);
    p.second_pass.regroup_unexplained = true;
    const auto two = Recognizer(models({"pump", "valve"}), p)
                         .recognize(scene.points, scene.resolution_m);
    ASSERT_NE(find(one, "pump"), nullptr) << report(one);
    ASSERT_NE(find(one, "valve"), nullptr) << report(one);
    EXPECT_EQ(two.sampled_points, one.sampled_points);
    EXPECT_EQ(two.correspondences, one.correspondences);
    for (std::size_t k = 0; k < one.models.size(); ++k)
        EXPECT_EQ(two.models[k].selected, one.models[k].selected);
    // The regroup ran: it verified hypotheses of its own (the wall's and the
    // floor's leftover correspondences), after the first pass's, which are
    // the same. In this scene none of them displaces a detection (one that
    // explained more of the scene could, as any duplicate).
    EXPECT_GT(two.hypotheses, one.hypotheses);
    ASSERT_GE(two.verified.size(), one.verified.size());
    for (std::size_t h = 0; h < one.verified.size(); ++h)
        EXPECT_TRUE(two.verified[h].pose.model_to_scene.isApprox(
            one.verified[h].pose.model_to_scene, 1e-12))
            << "verified hypothesis " << h;
    expect_same_detections(one, two);
}

TEST(Recognize, SceneWithoutTheModelsGivesNoDetection) {
    // Boxes of several sizes in front of the wall; the recognizer looks for
    // three models none of which is there. (A pump is not used here: its
    // flanged nozzles look like the elbow's flanged legs, and the elbow is
    // then sometimes found on them, one of the false positives the README's
    // evaluation counts.)
    const Recognizer rec(models({"valve", "elbow", "pump"}));
    const ProcessedScene scene =
        scan({box({0.3, 0.2, 0.4}, {-0.35, 0.1, 2.4}),
              box({0.15, 0.5, 0.15}, {0.2, -0.1, 2.2}),
              box({0.4, 0.1, 0.25}, {0.05, 0.35, 2.5})},
             ScanNoiseParams{}, 3, nullptr);
    const RecognitionResult r = rec.recognize(scene.points, scene.resolution_m);
    EXPECT_TRUE(r.detections.empty())
        << r.detections.size()
        << " detections, first: " << r.detections.front().name << " fraction "
        << r.detections.front().matched_fraction;
    // Points were matched, so the empty result is the filters' doing.
    EXPECT_GT(r.sampled_points, 100);
}

TEST(Recognize, DeterministicForASeedOnAnyThreadCount) {
    std::mt19937_64 rng(8);
    const ProcessedScene scene =
        scan({place("elbow", random_rotation(rng), {0.0, 0.0, 1.8})},
             ScanNoiseParams{}, 1, nullptr);
    const auto run = [&](double second_pass, int threads) {
        RecognizeParams p;
        p.second_pass.fraction = second_pass;
        p.threads = threads;
        return Recognizer(models({"elbow", "pump"}), p)
            .recognize(scene.points, scene.resolution_m);
    };
    const auto expect_same = [](const RecognitionResult& a,
                                const RecognitionResult& b) {
        EXPECT_EQ(a.sampled_points, b.sampled_points);
        EXPECT_EQ(a.hypotheses, b.hypotheses);
        ASSERT_EQ(a.detections.size(), b.detections.size());
        ASSERT_FALSE(a.detections.empty());
        for (std::size_t i = 0; i < a.detections.size(); ++i) {
            EXPECT_EQ(a.detections[i].name, b.detections[i].name);
            EXPECT_EQ(a.detections[i].model_to_scene.matrix(),
                      b.detections[i].model_to_scene.matrix());
        }
    };
    const auto r1 = run(0.0, 1);
    expect_same(r1, run(0.0, 2));
    // A tenth of the points the scene would have at the models' median
    // resolution (of the elbow and the pump: the mean of the two).
    const double model_res =
        0.5 * (built("elbow").model.resolution_m + built("pump").model.resolution_m);
    const double ratio = std::min(1.0, scene.resolution_m / model_res);
    EXPECT_LT(ratio, 0.9);  // the scan is finer than the models
    EXPECT_EQ(r1.sampled_points,
              int(std::lround(0.1 * ratio * ratio * double(scene.points.size()))));
    // The same with a second pass.
    const auto s1 = run(0.1, 1);
    expect_same(s1, run(0.1, 2));
    EXPECT_GT(s1.sampled_points, r1.sampled_points);
}

/// A library index as the recognizer's correspondence source.
struct IndexSource final : CorrespondenceSource {
    IndexSource(LibraryIndex i, SpinImageParams p) : index(std::move(i)), spin(p) {}
    LibraryIndex index;
    SpinImageParams spin;
    const SpinImageParams& params() const override { return spin; }
    std::vector<std::vector<PointCorrespondence>> match(const SpinStack& images,
                                                        int threads) const override {
        return index.match(images, {}, threads);
    }
};

TEST(Recognize, LibraryIndexFindsTheModelsAndLoadsEachMatchedModelOnce) {
    // Four models share one parameter set (the bin their median resolution);
    // the index over their images serves the matching, and the recognizer
    // holds headers only until matches name a model.
    const std::vector<std::string> names = {"elbow", "flange", "pump", "valve"};
    std::vector<double> res;
    for (const auto& n : names) res.push_back(built(n).model.resolution_m);
    std::sort(res.begin(), res.end());
    SpinImageParams shared;
    shared.bin_size_m = 0.5 * (res[1] + res[2]);
    struct Stacks : StackSource {
        std::vector<SpinStack> s;
        int models() const override { return int(s.size()); }
        SpinStack stack(int k) const override { return s[std::size_t(k)]; }
    } stacks;
    for (const auto& n : names)
        stacks.s.push_back(compute_model_stack(built(n).model.points, built(n).model.faces,
                                               shared));
    const auto source = std::make_shared<IndexSource>(build_library_index(stacks, {}), shared);
    std::vector<RecognitionModel> headers;
    for (const auto& n : names) {
        RecognitionModel h;
        h.name = n;
        h.resolution_m = built(n).model.resolution_m;
        headers.push_back(h);
    }
    std::vector<int> loads(names.size(), 0);
    const Recognizer rec(headers, {}, source, [&](std::size_t k) {
        ++loads[k];
        RecognitionModel m = built(names[k]).model;
        m.params = shared;
        m.stack = SpinStack();  // the index holds the images
        return m;
    });
    for (std::size_t k = 0; k < names.size(); ++k) EXPECT_FALSE(rec.loaded(k));
    std::vector<ScanGroundTruth> truth;
    std::mt19937_64 rng(2024);
    const Eigen::Matrix3d R = random_rotation(rng);
    const ProcessedScene scene =
        scan({place("pump", random_rotation(rng), {-0.12, 0.0, 2.0}),
              place("valve", R, {0.42, 0.1, 2.5})},
             ScanNoiseParams{}, 3, &truth);
    const RecognitionResult r = rec.recognize(scene.points, scene.resolution_m);
    for (const char* n : {"pump", "valve"}) {
        const Detection* d = find(r, n);
        ASSERT_NE(d, nullptr) << n << "\n" << report(r);
        const auto t = std::find_if(truth.begin(), truth.end(),
                                    [&](const ScanGroundTruth& g) { return g.name == n; });
        ASSERT_NE(t, truth.end());
        const PoseError e = error_of(*d, *t);
        EXPECT_LT(e.translation_m, 0.005) << n;
        EXPECT_LT(e.rotation_deg, 1.0) << n;
    }
    EXPECT_EQ(r.detections.size(), 2u) << report(r);
    // Found models were loaded once; a second scan loads nothing again.
    EXPECT_EQ(loads[2], 1);
    EXPECT_EQ(loads[3], 1);
    for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(rec.loaded(k), loads[k] == 1);
    const std::vector<int> before = loads;
    const RecognitionResult again = rec.recognize(scene.points, scene.resolution_m);
    EXPECT_EQ(loads, before);
    expect_same_detections(r, again);
    // A header without a loader is refused, and a loader without a source.
    EXPECT_THROW(Recognizer(headers, {}, source), InputError);
    EXPECT_THROW(Recognizer(headers, {}, nullptr, [&](std::size_t k) { return built(names[k]).model; }),
                 InputError);
}

TEST(Recognize, BadInputsAreRefusedWithClearErrors) {
    EXPECT_THROW(Recognizer(std::vector<RecognitionModel>{}), InputError);
    RecognitionModel m = built("elbow").model;
    m.stack.conservativeResize(m.stack.rows() - 1, Eigen::NoChange);
    try {
        Recognizer bad({m});
        FAIL() << "a stack with a missing row was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("elbow"), std::string::npos);
    }
    m = built("elbow").model;
    m.faces(0, 0) = int(m.points.size());
    EXPECT_THROW(Recognizer({m}), InputError);
    const Recognizer rec(models({"elbow"}));
    OrientedPoints few;
    few.points = Points3::Random(5, 3);
    few.normals = Normals3::Random(5, 3);
    EXPECT_THROW(rec.recognize(few, 0.01), InputError);
    few.points = Points3::Random(50, 3);
    few.normals = Normals3::Random(50, 3);
    EXPECT_THROW(rec.recognize(few, 0.0), InputError);
    // A scene detail is checked too (the scene itself is acceptable).
    EXPECT_NO_THROW(rec.recognize(few, 0.01));
    auto detail_error = [&](const SceneDetail& d) {
        try {
            rec.recognize(few, 0.01, &d);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    SceneDetail detail{.points = Points3::Random(5, 3), .resolution_m = 0.01};
    EXPECT_NE(detail_error(detail).find("scene detail"), std::string::npos)
        << detail_error(detail);
    detail.points = Points3::Random(50, 3);
    EXPECT_EQ(detail_error(detail), "no error");
    detail.resolution_m = 0;
    EXPECT_NE(detail_error(detail).find("scene detail"), std::string::npos);
    detail.resolution_m = 0.01;
    detail.points(3, 1) = std::nan("");
    EXPECT_NE(detail_error(detail).find("not finite"), std::string::npos);
    RecognizeParams bad_share;
    bad_share.turns.min_matched_share = 1.5;
    EXPECT_THROW(Recognizer(models({"elbow"}), bad_share), InputError);
}

TEST(PoseError, SymmetryOfTheModelIsNotAnError) {
    // A pose turned by a symmetry (here the identity test plus a real turn of
    // a symmetric shape) gives zero error; a turn of a non-symmetric shape
    // does not.
    const Points3& P = built("pump").model.points.points;
    const double res = built("pump").model.resolution_m;
    const Eigen::Isometry3d T =
        Eigen::Translation3d(0.1, 0.2, 2.0) * Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d turned =
        T * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    const PoseError e = pose_error(turned, T, P, res);
    EXPECT_NEAR(e.rotation_deg, 0.3 * 180 / M_PI, 0.01);
    EXPECT_FALSE(e.symmetric);
    // A box of 1 x 2 x 3 has a 180 degree symmetry about each axis.
    Points3 B(0, 3);
    std::vector<Eigen::Vector3d> pts;
    for (double x = -0.5; x <= 0.5001; x += 0.05)
        for (double y = -1.0; y <= 1.0001; y += 0.05)
            for (double z : {-1.5, 1.5}) pts.push_back({x, y, z});
    B.resize(Eigen::Index(pts.size()), 3);
    for (std::size_t i = 0; i < pts.size(); ++i)
        B.row(Eigen::Index(i)) = pts[i].transpose();
    const Eigen::Isometry3d flipped =
        T * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
    const PoseError s = pose_error(flipped, T, B, 0.05);
    EXPECT_TRUE(s.symmetric);
    EXPECT_LT(s.rotation_deg, 0.1);
    EXPECT_LT(s.translation_m, 1e-4);
}

}  // namespace
}  // namespace artisan
