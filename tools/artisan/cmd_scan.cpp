// artisan scan SCENE.json --db DB --out DIR: simulate the laser rangefinder (or
// a depth camera) on a scene of library models; artisan scan --random composes
// a cluttered scene from a seed.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/core/units.h"
#include "artisan/import/import_mesh.h"
#include "artisan/mesh/mesh.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/sensor/median_of_frames.h"
#include "artisan/sensor/range_image_io.h"
#include "artisan/sensor/scanner_presets.h"
#include "artisan/sensor/simulate_scan.h"
#include "common/cli.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

using nlohmann::json;

struct ScanOptions {
    std::string scene, db, out;
    bool random = false;
    int frames = 10;
    std::uint64_t seed = 1;
    int models = 3;
    int clutter = 4;
    std::string sensor = "laser";
    std::string scanner;  ///< a scanner preset name; empty = none
    bool pcd = false;
    int turntable = 0;  ///< views around the scene; 0 = one scan
};

Eigen::Isometry3d scene_pose_from_json(const json& j, const std::string& where) {
    auto vec3 = [&](const json& v, const char* name) {
        if (!v.is_array() || v.size() != 3)
            throw InputError(where + "." + name + " needs 3 numbers");
        return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(),
                               v[2].get<double>());
    };
    if (j.is_array()) return tools::pose_from_json(j, where);  // 4x4 row-major, rigid
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (j.contains("look_at")) {  // sensor: position, look_at, up (world)
        const Eigen::Vector3d p = vec3(j.at("position"), "position");
        const Eigen::Vector3d a = vec3(j.at("look_at"), "look_at");
        const Eigen::Vector3d u =
            j.contains("up") ? vec3(j["up"], "up") : Eigen::Vector3d::UnitZ();
        if ((a - p).norm() < 1e-9)
            throw InputError(where + ": position and look_at coincide");
        const Eigen::Vector3d z = (a - p).normalized();
        if (z.cross(u).norm() < 1e-6 * u.norm())
            throw InputError(where +
                             ": the viewing direction is parallel to up; give "
                             "another up vector");
        const Eigen::Vector3d x = z.cross(u).normalized(),
                              y = z.cross(x);  // image rows go down
        T.linear().col(0) = x;
        T.linear().col(1) = y;
        T.linear().col(2) = z;
        T.translation() = p;
        return T;
    }
    const Eigen::Vector3d t = j.contains("translation_m")
                                  ? vec3(j["translation_m"], "translation_m")
                                  : Eigen::Vector3d::Zero();
    const Eigen::Vector3d r = j.contains("rotation_deg")
                                  ? vec3(j["rotation_deg"], "rotation_deg")
                                  : Eigen::Vector3d::Zero();
    T.linear() =
        (Eigen::AngleAxisd(deg_to_rad(r[2]), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(deg_to_rad(r[1]), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(deg_to_rad(r[0]), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    T.translation() = t;
    return T;
}

/// Closed box mesh of the given size, centred at the origin (clutter and
/// floors).
Mesh box_mesh(const Eigen::Vector3d& size) {
    Points3 V(8, 3);
    for (int i = 0; i < 8; ++i)
        V.row(i) << ((i & 1) ? 0.5 : -0.5) * size.x(),
            ((i & 2) ? 0.5 : -0.5) * size.y(),
            ((i & 4) ? 0.5 : -0.5) * size.z();
    Faces3 F(12, 3);
    F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7,
        0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
    return mesh_from_arrays(V, F);
}

/// Closed cylinder along z, radius r, height h, n segments, base at z = 0.
Mesh cylinder_mesh(double r, double h, int n) {
    Points3 V(2 * n + 2, 3);
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        V.row(i) << r * std::cos(a), r * std::sin(a), 0;
        V.row(n + i) << r * std::cos(a), r * std::sin(a), h;
    }
    V.row(2 * n) << 0, 0, 0;
    V.row(2 * n + 1) << 0, 0, h;
    Faces3 F(4 * n, 3);
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        F.row(4 * i) << i, j, n + j;
        F.row(4 * i + 1) << i, n + j, n + i;
        F.row(4 * i + 2) << 2 * n, j, i;
        F.row(4 * i + 3) << 2 * n + 1, n + i, n + j;
    }
    return mesh_from_arrays(V, F);
}

std::string kind_of(const SensorModel& sensor) {
    return sensor.kind() == SensorModel::Kind::pinhole ? "pinhole"
                                                       : "laser_scanner";
}

/// The sensor of a scene's "sensor" object. A scanner preset (may be null)
/// gives every value the object does not set; when the object's "kind" is
/// the other kind, the preset's sensor is used as it is (the object's other
/// fields are for the other kind) and a note says so.
SensorModel sensor_from_json(const json& s, const ScannerPreset* preset) {
    std::string kind = s.value("kind", preset ? kind_of(preset->sensor)
                                              : std::string("laser_scanner"));
    if (kind == "laser") kind = "laser_scanner";
    if (kind != "laser_scanner" && kind != "pinhole")
        throw InputError(
            "sensor.kind must be \"laser_scanner\" or \"pinhole\", got \"" +
            kind + "\"");
    if (preset && kind != kind_of(preset->sensor)) {
        std::cerr << fmt::format(
            "note: scanner '{}' is a {}: the scene's {} sensor fields are not "
            "used\n",
            preset->name, kind_of(preset->sensor), kind);
        return preset->sensor;
    }
    if (kind == "laser_scanner") {
        LaserScannerParams p =
            preset ? preset->sensor.laser_params() : LaserScannerParams{};
        p.width_px = s.value("width_px", p.width_px);
        p.height_px = s.value("height_px", p.height_px);
        p.fov_h_deg = s.value("fov_h_deg", p.fov_h_deg);
        p.fov_v_deg = s.value("fov_v_deg", p.fov_v_deg);
        p.range_bits = s.value("range_bits", p.range_bits);
        p.ambiguity_m = s.value("ambiguity_m", p.ambiguity_m);
        p.standoff_m = s.value("standoff_m", p.standoff_m);
        return SensorModel::laser_scanner(p);
    }
    {
        PinholeParams p =
            preset ? preset->sensor.pinhole_params() : PinholeParams{};
        p.width_px = s.value("width_px", p.width_px);
        p.height_px = s.value("height_px", p.height_px);
        p.fx_px = s.value("fx_px", p.fx_px);
        p.fy_px = s.value("fy_px", p.fy_px);
        p.cx_px = s.value("cx_px", p.cx_px);
        p.cy_px = s.value("cy_px", p.cy_px);
        p.min_range_m = s.value("min_range_m", p.min_range_m);
        p.max_range_m = s.value("max_range_m", p.max_range_m);
        return SensorModel::pinhole(p);
    }
}

/// The scene's "noise" object over `base` (a preset's error model, or the
/// defaults): each field it sets replaces the base's.
ScanNoiseParams noise_from_json(const json& n, const ScanNoiseParams& base) {
    ScanNoiseParams p = base;
    if (n.is_null()) return p;
    p.range_sigma_m = n.value("range_sigma_m", p.range_sigma_m);
    p.incidence_sigma_gain =
        n.value("incidence_sigma_gain", p.incidence_sigma_gain);
    p.shiny_angle_deg = n.value("shiny_angle_deg", p.shiny_angle_deg);
    p.shiny_bias_m_per_rad =
        n.value("shiny_bias_m_per_rad", p.shiny_bias_m_per_rad);
    p.dropout_angle_deg = n.value("dropout_angle_deg", p.dropout_angle_deg);
    p.dropout_probability =
        n.value("dropout_probability", p.dropout_probability);
    p.mixed_pixels = n.value("mixed_pixels", p.mixed_pixels);
    p.mixed_pixel_subsamples =
        n.value("mixed_pixel_subsamples", p.mixed_pixel_subsamples);
    p.mixed_pixel_gap_m = n.value("mixed_pixel_gap_m", p.mixed_pixel_gap_m);
    p.quantize = n.value("quantize", p.quantize);
    p.depth_sigma_coeff_per_m =
        n.value("depth_sigma_coeff_per_m", p.depth_sigma_coeff_per_m);
    p.disparity_step_per_m =
        n.value("disparity_step_per_m", p.disparity_step_per_m);
    p.mixed_pixel_footprint_px =
        n.value("mixed_pixel_footprint_px", p.mixed_pixel_footprint_px);
    return p;
}

/// A random cluttered scene: `models` library models and `clutter` boxes and
/// cylinders standing on a 2 x 2 m floor, seen by the sensor from its
/// stand-off (1.5 m, the Perceptron's, without a preset) plus 0.6 m to the
/// scene's centre. A laser's field of view is widened to at least 40 degrees
/// to take in the scene. With a preset the scene names it ("scanner").
json random_scene(const std::vector<modeldb::ModelInfo>& library,
                  const ScanOptions& o, const ScannerPreset* preset) {
    if (library.empty())
        throw InputError(o.db + ": the database has no models to place");
    std::mt19937_64 rng(o.seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    json objects = json::array();
    std::vector<std::pair<Eigen::Vector2d, double>>
        placed;  // centre, radius on the floor
    auto place = [&](double radius) -> std::optional<Eigen::Vector2d> {
        for (int attempt = 0; attempt < 200; ++attempt) {
            Eigen::Vector2d c((u01(rng) - 0.5) * 1.0, (u01(rng) - 0.5) * 1.0);
            bool ok = true;
            for (const auto& [pc, pr] : placed)
                ok = ok && (c - pc).norm() > 0.9 * (radius + pr);
            if (ok) {
                placed.emplace_back(c, radius);
                return c;
            }
        }
        return std::nullopt;
    };
    for (int i = 0; i < o.models; ++i) {
        const auto& m = library[std::size_t(rng() % library.size())];
        const double radius = 0.5 * std::hypot(m.bbox.max.x() - m.bbox.min.x(),
                                               m.bbox.max.y() - m.bbox.min.y());
        auto c = place(radius);
        if (!c) continue;
        const double yaw = 360.0 * u01(rng);
        // Stand the model on the floor: lift it by -bbox.min.z.
        objects.push_back(
            {{"model", m.name},
             {"pose",
              {{"translation_m", {c->x(), c->y(), -m.bbox.min.z()}},
               {"rotation_deg", {0, 0, yaw}}}},
             {"shiny", u01(rng) < 0.3}});
    }
    for (int i = 0; i < o.clutter; ++i) {
        const bool box = u01(rng) < 0.5;
        const double a = 0.05 + 0.2 * u01(rng), b = 0.05 + 0.2 * u01(rng),
                     h = 0.05 + 0.3 * u01(rng);
        auto c = place(box ? 0.5 * std::hypot(a, b) : a);
        if (!c) continue;
        json shape =
            box ? json{{"box_m", {a, b, h}}} : json{{"cylinder_m", {a, h}}};
        objects.push_back(
            {{"clutter", true},
             {"name", fmt::format("clutter{}", i)},
             {"shape", shape},
             {"pose",
              {{"translation_m", {c->x(), c->y(), box ? h / 2 : 0.0}},
               {"rotation_deg", {0, 0, 360.0 * u01(rng)}}}}});
    }
    objects.push_back(
        {{"clutter", true},
         {"name", "floor"},
         {"shape", {{"box_m", {3.0, 3.0, 0.02}}}},
         {"pose",
          {{"translation_m", {0, 0, -0.01}}, {"rotation_deg", {0, 0, 0}}}}});
    const bool pinhole =
        preset ? preset->sensor.kind() == SensorModel::Kind::pinhole
               : o.sensor == "pinhole";
    json sensor =
        pinhole ? json{{"kind", "pinhole"}} : json{{"kind", "laser_scanner"}};
    const double standoff_m =
        preset ? preset->standoff_m : LaserScannerParams{}.standoff_m;
    const double az = deg_to_rad(360.0 * u01(rng)),
                 el = deg_to_rad(30.0 + 25.0 * u01(rng)), d = standoff_m + 0.6;
    sensor["pose"] = {{"position",
                       {d * std::cos(el) * std::cos(az),
                        d * std::cos(el) * std::sin(az), d * std::sin(el)}},
                      {"look_at", {0, 0, 0.1}},
                      {"up", {0, 0, 1}}};
    if (!pinhole) {
        const LaserScannerParams lp =
            preset ? preset->sensor.laser_params() : LaserScannerParams{};
        sensor["fov_h_deg"] = std::max(40.0, lp.fov_h_deg);
        sensor["fov_v_deg"] = std::max(40.0, lp.fov_v_deg);
    }
    json scene = {
        {"sensor", sensor}, {"objects", objects}, {"random_seed", o.seed}};
    if (preset) scene["scanner"] = preset->name;
    return scene;
}

/// A scene as read: its sensor, pose, objects and error model.
struct ParsedScene {
    json scene;
    std::optional<ScannerPreset> preset;
    SensorModel sensor;
    Eigen::Isometry3d sensor_to_world = Eigen::Isometry3d::Identity();
    std::vector<SceneObject> objects;
    ScanNoiseParams noise;
};

/// Stage "scene": the scene file (or the random scene) with its models.
ParsedScene read_scene(const ScanOptions& o, const modeldb::ModelDatabase& db,
                       const std::string& where) {
    ParsedScene ps;
    // --scanner, else (below) the scene file's "scanner"
    if (!o.scanner.empty()) ps.preset = scanner_preset(o.scanner);
    if (o.random) {
        ps.scene = random_scene(db.list(), o, ps.preset ? &*ps.preset : nullptr);
    } else {
        std::ifstream is(o.scene);
        if (!is) throw FormatError(o.scene + ": cannot open the scene file");
        try {
            ps.scene = json::parse(is);
        } catch (const json::exception& e) {
            throw FormatError(o.scene + ": not valid JSON: " + e.what());
        }
    }
    const json& scene = ps.scene;
    if (!ps.preset && scene.contains("scanner")) {
        const std::string name = scene["scanner"].get<std::string>();
        try {
            ps.preset = scanner_preset(name);
        } catch (const InputError& e) {
            throw InputError(where + ": scanner: " + e.what());
        }
    }
    const ScannerPreset* base = ps.preset ? &*ps.preset : nullptr;
    ps.sensor = sensor_from_json(scene.at("sensor"), base);
    ps.sensor_to_world =
        scene_pose_from_json(scene.at("sensor").at("pose"), where + ": sensor.pose");
    for (std::size_t i = 0; i < scene.at("objects").size(); ++i) {
        const json& j = scene["objects"][i];
        const std::string at = fmt::format("{}: objects[{}]", where, i);
        SceneObject obj;
        obj.model_to_world = scene_pose_from_json(j.at("pose"), at + ".pose");
        obj.shiny = j.value("shiny", false);
        obj.clutter = j.value("clutter", false);
        if (j.contains("model")) {
            obj.name = j["model"].get<std::string>();
            if (!db.find(obj.name))
                throw InputError(fmt::format("{}: model '{}' is not in {}", at,
                                             obj.name, o.db));
            obj.mesh = db.load(obj.name).mesh;
        } else if (j.contains("file")) {
            obj.name = j.value(
                "name",
                std::filesystem::path(j["file"].get<std::string>()).stem().string());
            // A relative path is relative to the scene file's folder.
            std::filesystem::path file = j["file"].get<std::string>();
            if (file.is_relative() && !o.scene.empty())
                file = std::filesystem::path(o.scene).parent_path() / file;
            obj.mesh = import::import_mesh(
                           file, {.unit = j.value("unit", std::string("m")),
                                  .unit_is_explicit = j.contains("unit")})
                           .mesh;
        } else if (j.contains("shape")) {
            obj.name = j.value("name", fmt::format("object{}", i));
            const json& sh = j["shape"];
            if (sh.contains("box_m")) {
                const auto b = sh["box_m"].get<std::vector<double>>();
                obj.mesh = box_mesh({b.at(0), b.at(1), b.at(2)});
            } else if (sh.contains("cylinder_m")) {
                const auto c = sh["cylinder_m"].get<std::vector<double>>();
                obj.mesh = cylinder_mesh(c.at(0), c.at(1), 48);
            } else {
                throw InputError(at +
                                 ".shape: needs box_m [x,y,z] or "
                                 "cylinder_m [radius,height]");
            }
        } else {
            throw InputError(at +
                             ": needs \"model\" (a library model), "
                             "\"file\" (a CAD file) or \"shape\"");
        }
        ps.objects.push_back(std::move(obj));
    }
    ps.noise = noise_from_json(scene.value("noise", json()),
                               base ? base->noise : ScanNoiseParams{});
    return ps;
}

/// Stage "scan": one simulated scan from `sensor_to_world`, written to `out`
/// (scan.arimg, the frames, truth.json, scene.json) and summarized on stdout.
void write_scan(const ParsedScene& ps, const Eigen::Isometry3d& sensor_to_world,
                std::uint64_t seed, const ScanOptions& o,
                const std::filesystem::path& out) {
    const ScannerPreset* base = ps.preset ? &*ps.preset : nullptr;
    std::cerr << fmt::format(
        "scanning {} objects with a {}x{} {} sensor{}, {} frames, seed {}...\n",
        ps.objects.size(), ps.sensor.width(), ps.sensor.height(),
        ps.sensor.kind_name(),
        base ? " (scanner " + base->name + ")" : std::string(), o.frames, seed);
    SimulatedScan scan = simulate_scan(ps.objects, ps.sensor, sensor_to_world,
                                       o.frames, ps.noise, seed);
    RangeImage image = median_of_frames(scan.frames);
    std::filesystem::create_directories(out);
    write_range_image(out / "scan.arimg", image);
    if (o.pcd)
        write_pcd(out / "scan.pcd", to_organized_cloud(image),
                  PcdEncoding::binary_compressed);
    for (std::size_t f = 0; f < scan.frames.size(); ++f)
        write_range_image(out / fmt::format("frame{:02}.arimg", f), scan.frames[f]);
    json truth = {{"scene", o.random ? "random" : o.scene},
                  {"seed", seed},
                  {"frames", o.frames},
                  {"sensor", ps.sensor.kind_name()},
                  {"sensor_to_world", pose_to_json(sensor_to_world)},
                  {"objects", json::array()}};
    if (base) truth["scanner"] = base->name;
    for (const auto& t : scan.truth)
        truth["objects"].push_back(
            {{"model", t.name},
             {"clutter", t.clutter},
             {"model_to_sensor", pose_to_json(t.model_to_sensor)},
             {"occlusion", t.occlusion},
             {"visible_area_sq_m", t.visible_area_sq_m},
             {"total_area_sq_m", t.total_area_sq_m},
             {"pixels", t.pixels}});
    std::ofstream(out / "truth.json") << truth.dump(2) << "\n";
    json scene = ps.scene;  // as scanned: with this scan's sensor pose
    scene["sensor"]["pose"] = pose_to_json(sensor_to_world);
    std::ofstream(out / "scene.json") << scene.dump(2) << "\n";
    int valid = 0;
    for (float r : image.range_m) valid += std::isfinite(r);
    std::cout << fmt::format(
        "wrote {} ({}x{}, {} of {} pixels with a return, median of {} "
        "frames), truth.json, scene.json\n",
        (out / "scan.arimg").string(), image.width(), image.height(), valid,
        image.width() * image.height(), o.frames);
    for (const auto& t : scan.truth)
        if (!t.clutter)
            std::cout << fmt::format("  {:<12} {:>6} pixels, occlusion {:.2f}\n",
                                     t.name, t.pixels, t.occlusion);
}

/// Stage "turntable": views from the sensor moved around the vertical axis
/// (world z) through its look_at point, 360 / N degrees apart, each in
/// out/viewKK with seed + K; views.json gives each view's pose into the
/// first view's frame (p_view0 = pose p_viewK), as `artisan register` writes
/// them.
void write_turntable(const ParsedScene& ps, const ScanOptions& o,
                     const std::string& where) {
    const json& pose = ps.scene.at("sensor").at("pose");
    if (!pose.is_object() || !pose.contains("look_at"))
        throw InputError(where +
                         ": --turntable turns the sensor about the vertical "
                         "through sensor.pose.look_at; give the pose as "
                         "position / look_at / up");
    const auto c = pose["look_at"].get<std::vector<double>>();
    const Eigen::Vector3d centre(c.at(0), c.at(1), c.at(2));
    const std::filesystem::path out(o.out);
    json views = json::array();
    for (int k = 0; k < o.turntable; ++k) {
        const double turn = 2.0 * std::numbers::pi * k / o.turntable;
        const Eigen::Isometry3d about =
            Eigen::Translation3d(centre) *
            Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) *
            Eigen::Translation3d(-centre);
        const Eigen::Isometry3d sensor_to_world = about * ps.sensor_to_world;
        const std::string dir = fmt::format("view{:02}", k);
        write_scan(ps, sensor_to_world, o.seed + std::uint64_t(k), o, out / dir);
        views.push_back(
            {{"file", dir + "/scan.arimg"},
             {"turn_deg", turn * 180.0 / std::numbers::pi},
             {"pose", pose_to_json(ps.sensor_to_world.inverse() * sensor_to_world)}});
    }
    std::ofstream(out / "views.json")
        << json{{"views", views}, {"axis_through_m", {c[0], c[1], c[2]}}}.dump(2)
        << "\n";
    std::cout << fmt::format("wrote {} views and {}\n", o.turntable,
                             (out / "views.json").string());
}

int run_scan(const ScanOptions& o) {
    if (o.random == !o.scene.empty())
        throw UsageError("scan: give either SCENE.json or --random");
    if (o.frames < 1) throw UsageError("--frames must be >= 1");
    modeldb::ModelDatabase db(o.db, {.create = false, .read_only = true});
    const std::string where = o.random ? std::string("random scene") : o.scene;
    try {
        const ParsedScene ps = read_scene(o, db, where);
        if (o.turntable > 0)
            write_turntable(ps, o, where);
        else
            write_scan(ps, ps.sensor_to_world, o.seed, o, o.out);
    } catch (const json::exception& e) {
        throw FormatError(where + ": " + e.what());
    }
    return 0;
}

}  // namespace

void add_scan_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<ScanOptions>();
    CLI::App* s =
        app.add_subcommand("scan",
                           "simulate a range scan of a scene of library models "
                           "(writes scan.arimg, truth.json)");
    s->add_option("SCENE", o->scene,
                  "scene description (JSON; see samples/scenes/README.md)");
    s->add_option("--db", o->db, "model database with the scene's models")
        ->required();
    s->add_option("--out", o->out, "output directory")->required();
    s->add_option("--frames", o->frames,
                  "frames with independent noise (median-filtered)")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    s->add_option("--seed", o->seed,
                  "random seed (noise, and the scene with --random)")
        ->capture_default_str();
    s->add_flag("--random", o->random,
                "compose a random cluttered scene instead of reading SCENE");
    s->add_option("--models", o->models,
                  "with --random: library models to place")
        ->capture_default_str()
        ->check(CLI::Range(1, 20));
    s->add_option("--clutter", o->clutter,
                  "with --random: clutter objects (boxes, cylinders)")
        ->capture_default_str()
        ->check(CLI::Range(0, 50));
    CLI::Option* sensor =
        s->add_option("--sensor", o->sensor,
                      "with --random: laser or pinhole, with the default "
                      "error model (or give --scanner)")
            ->capture_default_str()
            ->check(CLI::IsMember({"laser", "pinhole"}));
    std::string scanners =
        "named scanner, sensor and error model (default: the scene file's "
        "\"scanner\", else the perceptron's values; a scene file's own sensor "
        "and noise fields win):";
    for (const std::string& name : scanner_preset_names())
        scanners += "\n  " + name + ": " + scanner_preset(name).description;
    s->add_option("--scanner", o->scanner, scanners)
        ->check(CLI::IsMember(scanner_preset_names()))
        ->excludes(sensor);
    s->add_flag("--pcd", o->pcd,
                "also write scan.pcd (organized, binary_compressed)");
    s->add_option("--turntable", o->turntable,
                  "N views from the sensor moved around the vertical through "
                  "its look_at point, 360/N degrees apart: DIR/viewKK/ and "
                  "DIR/views.json with each view's true pose into the first's")
        ->check(CLI::Range(2, 360));
    actions.emplace_back(s, [o] { return run_scan(*o); });
}

}  // namespace artisan::tools
