// Milliseconds for the whole scene processing (grid mesh, incidence, small
// patches, Taubin, normals) of a simulated 256 x 256 laser scan and a 640 x 480
// depth image, by step, on one core (process_scene is single-threaded). Inputs
// are fixed: sample CAD models at fixed poses on a floor, scanned with seed 1;
// each figure is the median of 15 runs.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <vector>

#include "artisan/import/import_mesh.h"
#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/scene/process_scene.h"
#include "artisan/sensor/median_of_frames.h"
#include "artisan/sensor/simulate_scan.h"

using namespace artisan;

namespace {

Mesh floor_box() {
    Points3 V(8, 3);
    for (int i = 0; i < 8; ++i)
        V.row(i) << ((i & 1) ? 1.5 : -1.5), ((i & 2) ? 1.5 : -1.5),
            ((i & 4) ? 0.0 : -0.02);
    Faces3 F(12, 3);
    F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7,
        0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
    return mesh_from_arrays(V, F);
}

Eigen::Isometry3d at(double x, double y, double z, double yaw_deg) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, z);
    return T;
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& p, const Eigen::Vector3d& a) {
    Eigen::Vector3d z = (a - p).normalized(),
                    x = z.cross(Eigen::Vector3d::UnitZ()).normalized(),
                    y = z.cross(x);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() << x, y, z;
    T.translation() = p;
    return T;
}

void run(const char* label, const std::vector<SceneObject>& scene,
         const SensorModel& sensor) {
    const Eigen::Isometry3d pose = look_at({1.5, -1.3, 1.1}, {0, 0, 0.2});
    SimulatedScan scan = simulate_scan(scene, sensor, pose, 10, {}, 1);
    const OrganizedCloud cloud =
        to_organized_cloud(median_of_frames(scan.frames));
    std::map<std::string, std::vector<double>> ms;
    std::vector<double> total;
    ProcessedScene last;
    for (int rep = 0; rep < 15; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        last = process_scene(cloud);
        total.push_back(std::chrono::duration<double, std::milli>(
                            std::chrono::steady_clock::now() - t0)
                            .count());
        for (const auto& s : last.steps) ms[s.name].push_back(s.seconds * 1e3);
    }
    auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2),
                         v.end());
        return v[v.size() / 2];
    };
    fmt::print(
        "{}: {}x{} pixels, {} with a return -> {} vertices, {} faces, "
        "resolution {:.2f} mm\n",
        label, cloud.width, cloud.height, last.input_valid,
        last.surface.vertex_count(), last.surface.face_count(),
        last.resolution_m * 1e3);
    for (const auto& s : last.steps)
        fmt::print("  {:<14} {:7.2f} ms  (removed {})\n", s.name,
                   median(ms[s.name]), s.vertices_removed);
    fmt::print("  {:<14} {:7.2f} ms\n", "total", median(total));
}

}  // namespace

int main() {
    const std::filesystem::path models = ARTISAN_SAMPLES_DIR "/models";
    std::vector<SceneObject> scene;
    auto add = [&](const char* file, const char* unit,
                   const Eigen::Isometry3d& pose) {
        SceneObject o;
        o.name = std::filesystem::path(file).stem().string();
        o.mesh = import::import_mesh(models / file, {.unit = unit}).mesh;
        o.model_to_world = pose;
        scene.push_back(std::move(o));
    };
    add("valve.stl", "mm", at(0.15, -0.2, 0.11, 30));
    add("pump.dae", "mm", at(-0.35, 0.35, 0.3, -20));
    add("tee.off", "cm", at(0.45, 0.3, 0.12, 70));
    SceneObject floor;
    floor.name = "floor";
    floor.clutter = true;
    floor.mesh = floor_box();
    scene.push_back(std::move(floor));
    run("laser scanner 256x256 (36 deg)", scene,
        SensorModel::laser_scanner({.fov_h_deg = 36, .fov_v_deg = 36}));
    run("depth camera 640x480", scene, SensorModel::pinhole(PinholeParams{}));
    return 0;
}
