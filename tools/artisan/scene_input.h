#pragma once
/// \file
/// Reading a scene for `artisan process` and `recognize`: .arimg, organized
/// .pcd, a .ply mesh or a Stanford range-grid .ply, with the options that
/// shape its processing.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "artisan/scene/choose_subsample.h"
#include "artisan/scene/process_scene.h"
#include "artisan/sensor/range_image.h"

namespace artisan::tools {

/// A scene file as read.
struct SceneInput {
    std::string path;
    std::string format;                   ///< "arimg", "pcd", "ply"
    std::optional<RangeImage> image;      ///< .arimg (sensor model known)
    std::optional<OrganizedCloud> cloud;  ///< .arimg, .pcd, range-grid .ply
    std::optional<SceneSurface> mesh;     ///< .ply with faces (no range grid)
};

/// Reads by extension. \throws FormatError naming the file (an unorganized PLY
/// point cloud or PCD with HEIGHT 1 has no pixel grid to mesh)
SceneInput read_scene_input(const std::string& path);

/// Scans of one object from several views must come from one sensor: the
/// same format and pixel grid, and for range images the same rays (kind,
/// field of view or intrinsics). \throws InputError naming both files when
/// `other` differs from `first`
void check_same_sensor(const SceneInput& first, const SceneInput& other);

/// Reads every scan of `paths` (read_scene_input()) and checks that they come
/// from one sensor (check_same_sensor()) before any is processed.
std::vector<SceneInput> read_scene_inputs(const std::vector<std::string>& paths);

/// Options shared by `process` and `recognize`: --roi, --subsample,
/// --max-incidence,
/// --min-patch, --smooth-iterations.
struct ProcessOptions {
    std::string roi;  ///< "x0,y0,x1,y1"
    ProcessSceneParams params;
    SubsampleParams subsample_auto;  ///< --max-noise-ratio (with --subsample auto)
};
/// With `automatic_subsample`, --subsample also takes "auto", the default:
/// params.grid.subsample is then 0, for the command to choose
/// (choose_subsample(), from the scan's range noise and the models'
/// resolution).
void add_process_options(CLI::App* app, ProcessOptions& o,
                         bool automatic_subsample = false);
/// Parses --roi into params. \throws UsageError on a malformed --roi
ProcessSceneParams resolve(const ProcessOptions& o);

/// Runs process_scene / process_surface on the input.
ProcessedScene process_input(const SceneInput& in,
                             const ProcessSceneParams& params);

}  // namespace artisan::tools
