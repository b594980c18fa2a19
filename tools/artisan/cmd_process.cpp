// artisan process SCENE-FILE: range image -> clean scene mesh, printing what
// each step removed;
// --png shows the range and intensity images side by side with the region of
// interest, as the operator sees the scan in the Artisan paper.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/scene/estimate_range_noise.h"
#include "artisan/scene_input.h"
#include "artisan/sensor/range_image_io.h"
#include "common/cli.h"
#include "artisan/scan_pictures.h"
#include "common/png_canvas.h"

namespace artisan::tools {
namespace {

struct ProcessCmd {
    std::string scene, out, png;
    bool json = false;
    ProcessOptions process;
};

/// Range (near = bright) and intensity side by side; no return = dark blue; the
/// ROI in red.
void write_preview(const std::string& png, const SceneInput& in,
                   const ProcessSceneParams& p) {
    if (!in.cloud)
        throw InputError(
            "--png needs a range image or organized cloud (not a PLY mesh)");
    const OrganizedCloud& c = *in.cloud;
    const int W = c.width, H = c.height, s = std::max(1, 384 / std::max(W, H)),
              pad = 8;
    PngCanvas img(pad * 3 + 2 * W * s, pad * 2 + H * s, 255);
    const ScanPictures pictures = scan_pictures(c);
    for (int panel = 0; panel < 2; ++panel) {
        const PngCanvas& from = panel == 0 ? pictures.range : pictures.intensity;
        const int ox = pad + panel * (pad + W * s);
        for (int v = 0; v < H; ++v)
            for (int u = 0; u < W; ++u) {
                const auto [r, g, b] = from.at(u, v);
                img.fill_rect(ox + u * s, pad + v * s, ox + (u + 1) * s, pad + (v + 1) * s, r, g,
                              b);
            }
    }
    PixelRect roi = p.grid.roi;
    if (roi.x1 == 0) roi.x1 = W;
    if (roi.y1 == 0) roi.y1 = H;
    for (int panel = 0; panel < 2; ++panel) {
        const int ox = pad + panel * (pad + W * s), x0 = ox + roi.x0 * s,
                  x1 = ox + roi.x1 * s - 1, y0 = pad + roi.y0 * s,
                  y1 = pad + roi.y1 * s - 1;
        for (int t = 0; t < 2; ++t) {
            img.line(x0 - t, y0 - t, x1 + t, y0 - t, 230, 0, 0);
            img.line(x0 - t, y1 + t, x1 + t, y1 + t, 230, 0, 0);
            img.line(x0 - t, y0 - t, x0 - t, y1 + t, 230, 0, 0);
            img.line(x1 + t, y0 - t, x1 + t, y1 + t, 230, 0, 0);
        }
    }
    img.write(png);
}

int run_process(const ProcessCmd& o) {
    const ProcessSceneParams params = resolve(o.process);
    const SceneInput in = read_scene_input(o.scene);
    ProcessedScene p =
        process_input(in, params);  // validates the region of interest first
    if (!o.png.empty()) write_preview(o.png, in, params);
    // A range grid's noise against its pixel spacing (what --subsample auto
    // of `recognize` reads); a mesh has no grid.
    std::optional<RangeNoise> noise;
    if (!in.mesh) noise = estimate_range_noise(*in.cloud, {.roi = params.grid.roi});
    if (!o.out.empty())
        write_ply_scene(o.out, {p.surface.points, p.surface.faces, {}});
    if (o.json) {
        nlohmann::json steps = nlohmann::json::array();
        for (const auto& s : p.steps)
            steps.push_back({{"step", s.name},
                             {"vertices_removed", s.vertices_removed},
                             {"vertices", s.vertices},
                             {"faces", s.faces},
                             {"ms", s.seconds * 1e3}});
        std::cout << nlohmann::json{{"scene", o.scene},
                                    {"format", in.format},
                                    {"input_valid_points", p.input_valid},
                                    {"vertices", p.surface.vertex_count()},
                                    {"faces", p.surface.face_count()},
                                    {"resolution_m", p.resolution_m},
                                    {"range_noise",
                                     noise ? nlohmann::json{{"sigma_m", noise->sigma_m},
                                                            {"pixel_spacing_m",
                                                             noise->spacing_m},
                                                            {"ratio", noise->ratio},
                                                            {"triples", noise->triples}}
                                           : nlohmann::json(nullptr)},
                                    {"steps", steps},
                                    {"mesh", o.out.empty()
                                                 ? nlohmann::json(nullptr)
                                                 : nlohmann::json(o.out)},
                                    {"png", o.png.empty()
                                                ? nlohmann::json(nullptr)
                                                : nlohmann::json(o.png)}}
                         .dump(2)
                  << "\n";
        return 0;
    }
    std::cout << fmt::format("{}: {} points with a return\n", o.scene,
                             p.input_valid);
    for (const auto& s : p.steps)
        std::cout << fmt::format(
            "  {:<14} removed {:>7} vertices -> {:>7} vertices, {:>7} faces  "
            "({:.1f} ms)\n",
            s.name, s.vertices_removed, s.vertices, s.faces, s.seconds * 1e3);
    std::cout << fmt::format("mesh resolution (median edge) {}\n",
                             format_length(p.resolution_m));
    if (noise && noise->triples > 0)
        std::cout << fmt::format(
            "range noise {} along the lines of sight, {:.2f} x the {} pixel spacing\n",
            format_length(noise->sigma_m), noise->ratio, format_length(noise->spacing_m));
    if (!o.out.empty()) std::cout << "wrote " << o.out << "\n";
    if (!o.png.empty()) std::cout << "wrote " << o.png << "\n";
    return 0;
}

}  // namespace

void add_process_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<ProcessCmd>();
    CLI::App* s = app.add_subcommand("process",
                                     "range image -> clean scene mesh (grid "
                                     "mesh, incidence, patches, Taubin)");
    s->add_option(
         "SCENE", o->scene,
         "scene file: .arimg range image, organized .pcd, .ply mesh or "
         "Stanford range-grid .ply")
        ->required();
    add_process_options(s, o->process);
    s->add_option(
        "--out", o->out,
        "write the processed mesh as PLY (the frame of the scan's points, m)");
    s->add_option(
        "--png", o->png,
        "write a preview: range and intensity with the region of interest");
    s->add_flag("--json", o->json, "print the report as JSON");
    actions.emplace_back(s, [o] { return run_process(*o); });
}

}  // namespace artisan::tools
