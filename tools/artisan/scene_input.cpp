#include "artisan/scene_input.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <sstream>

#include "artisan/core/error.h"
#include "artisan/sensor/range_image_io.h"
#include "common/cli.h"

namespace artisan::tools {

SceneInput read_scene_input(const std::string& path) {
    SceneInput in;
    in.path = path;
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (!std::filesystem::exists(path))
        throw FormatError(path + ": no such file");
    if (ext == ".arimg") {
        in.format = "arimg";
        in.image = read_range_image(path);
        in.cloud = to_organized_cloud(*in.image);
    } else if (ext == ".pcd") {
        in.format = "pcd";
        in.cloud = read_pcd(path);
        if (in.cloud->height <= 1)
            throw FormatError(
                path +
                ": an unorganized point cloud (HEIGHT 1) has no pixel grid to "
                "mesh; "
                "give an organized PCD, an .arimg range image or a PLY mesh");
    } else if (ext == ".ply") {
        in.format = "ply";
        PlyScene ply = read_ply_scene(path);
        if (ply.grid) {  // a Stanford range grid: an organized scan
            in.cloud = std::move(*ply.grid);
            return in;
        }
        if (ply.faces.rows() == 0)
            throw FormatError(
                path +
                ": a PLY point cloud without faces or a range_grid has no "
                "pixel grid to mesh; give a PLY mesh, a Stanford range-grid "
                "PLY, an organized PCD or an .arimg range image");
        SceneSurface s;
        s.points = ply.points;
        s.faces = ply.faces;
        s.pixel.resize(std::size_t(ply.points.rows()));
        for (std::size_t i = 0; i < s.pixel.size(); ++i) s.pixel[i] = int(i);
        in.mesh = std::move(s);
    } else {
        throw FormatError(path + ": unknown scene format '" + ext +
                          "' (use .arimg, .pcd or .ply)");
    }
    return in;
}

void add_process_options(CLI::App* app, ProcessOptions& o,
                         bool automatic_subsample) {
    app->add_option(
        "--roi", o.roi,
        "region of interest in pixels: x0,y0,x1,y1 (x1, y1 exclusive)");
    if (automatic_subsample) {
        // auto (0): the command chooses from the scan's measured range
        // noise and the models' resolution (scene/choose_subsample.h).
        o.params.grid.subsample = 0;
        app->add_option_function<std::string>(
               "--subsample",
               [&o](const std::string& v) {
                   if (v == "auto") {
                       o.params.grid.subsample = 0;
                       return;
                   }
                   std::size_t used = 0;
                   int k = 0;
                   try {
                       k = std::stoi(v, &used);
                   } catch (const std::exception&) {
                       used = 0;
                   }
                   if (used != v.size() || k < 1 || k > 64)
                       throw CLI::ValidationError(
                           "--subsample", "expected auto or a whole number in "
                                          "1..64, got '" + v + "'");
                   o.params.grid.subsample = k;
               },
               "keep every k-th row and column; auto: the smallest k that brings "
               "the scan's measured range noise to --max-noise-ratio of its sample spacing, "
               "but no coarser than the models' median mesh resolution (a quiet "
               "laser scan stays at 1, a depth camera's is sub-sampled)")
            ->default_str("auto");
        app->add_option("--max-noise-ratio", o.subsample_auto.max_noise_ratio,
                        "with --subsample auto: the range noise, in sample spacings, "
                        "up to which the scan is not sub-sampled (0 = sub-sample as far "
                        "as the models allow)")
            ->capture_default_str()
            ->check(CLI::Range(0.0, 100.0));
    } else {
        app->add_option("--subsample", o.params.grid.subsample,
                        "keep every k-th row and column")
            ->capture_default_str()
            ->check(CLI::Range(1, 64));
    }
    app->add_option("--max-edge-ratio", o.params.grid.max_edge_ratio,
                    "longest grid edge, in multiples of range x ray angle "
                    "(longer = discontinuity)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app->add_option("--max-incidence", o.params.max_incidence_deg,
                    "remove vertices seen at more than this incidence angle, "
                    "degrees (90 = off)")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 90.0));
    app->add_option("--min-patch", o.params.min_component_vertices,
                    "remove isolated patches with fewer vertices (0 = off)")
        ->capture_default_str()
        ->check(CLI::Range(0, 10000000));
    app->add_option("--smooth-iterations", o.params.taubin.iterations,
                    "Taubin lambda/mu iterations (0 = off)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000));
}

ProcessSceneParams resolve(const ProcessOptions& o) {
    ProcessSceneParams p = o.params;
    if (!o.roi.empty()) {
        std::stringstream ss(o.roi);
        std::string tok;
        std::vector<int> v;
        while (std::getline(ss, tok, ',')) {
            try {
                std::size_t used = 0;
                v.push_back(std::stoi(tok, &used));
                if (used != tok.size()) throw std::invalid_argument(tok);
            } catch (const std::exception&) {
                throw UsageError("--roi must be x0,y0,x1,y1 (integers), got '" +
                                 o.roi + "'");
            }
        }
        if (v.size() != 4)
            throw UsageError("--roi must be x0,y0,x1,y1 (4 integers), got '" +
                             o.roi + "'");
        p.grid.roi = {v[0], v[1], v[2], v[3]};
    }
    return p;
}

ProcessedScene process_input(const SceneInput& in,
                             const ProcessSceneParams& params) {
    if (in.mesh) return process_surface(*in.mesh, params);
    return process_scene(*in.cloud, params);
}

void check_same_sensor(const SceneInput& first, const SceneInput& other) {
    const int w0 = first.cloud ? first.cloud->width : 0, h0 = first.cloud ? first.cloud->height : 0;
    const int w = other.cloud ? other.cloud->width : 0, h = other.cloud ? other.cloud->height : 0;
    if (other.format != first.format || w != w0 || h != h0)
        throw InputError(fmt::format(
            "{} ({} {} x {}) and {} ({} {} x {}) are scans of different sensors", first.path,
            first.format, w0, h0, other.path, other.format, w, h));
    if (first.image && other.image) {
        const SensorModel &a = first.image->sensor, &b = other.image->sensor;
        bool same = a.kind() == b.kind();
        if (same && a.kind() == SensorModel::Kind::laser_scanner)
            same = a.laser_params().fov_h_deg == b.laser_params().fov_h_deg &&
                   a.laser_params().fov_v_deg == b.laser_params().fov_v_deg;
        if (same && a.kind() == SensorModel::Kind::pinhole)
            same = a.pinhole_params().fx_px == b.pinhole_params().fx_px &&
                   a.pinhole_params().fy_px == b.pinhole_params().fy_px &&
                   a.pinhole_params().cx_px == b.pinhole_params().cx_px &&
                   a.pinhole_params().cy_px == b.pinhole_params().cy_px;
        if (!same)
            throw InputError(fmt::format(
                "{} ({}) and {} ({}) are scans of different sensors (their rays differ)",
                first.path, a.kind_name(), other.path, b.kind_name()));
    }
}

std::vector<SceneInput> read_scene_inputs(const std::vector<std::string>& paths) {
    std::vector<SceneInput> inputs;
    for (const std::string& p : paths) {
        inputs.push_back(read_scene_input(p));
        if (inputs.size() > 1) check_same_sensor(inputs.front(), inputs.back());
    }
    return inputs;
}

}  // namespace artisan::tools
