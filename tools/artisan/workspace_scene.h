#pragma once
/// \file
/// A workspace's scans as files and processed scenes: the scan file of a
/// record, a record made from a file, and the scene a run recognized in (its
/// region of interest and sub-sampling), for pose refinement and dimension
/// fits after recognition.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "artisan/modeldb/workspace.h"
#include "artisan/scene/process_scene.h"
#include "artisan/scene_input.h"

namespace artisan::tools {

/// The scan's file: the workspace directory joined with its relative path.
std::filesystem::path scan_file(const modeldb::Workspace& ws, const modeldb::ScanRecord& scan);

/// The path of `file` (relative to the current directory, or absolute)
/// relative to the workspace directory. \throws InputError naming both when
/// the file lies outside it (after resolving symbolic links)
std::string workspace_relative(const std::filesystem::path& directory,
                               const std::filesystem::path& file);
inline std::string workspace_relative(const modeldb::Workspace& ws,
                                      const std::filesystem::path& file) {
    return workspace_relative(ws.directory(), file);
}

/// A scan record for a file inside the workspace directory (its grid size,
/// SHA-256 and sensor pose read from the file). \throws InputError outside the
/// directory; FormatError for a file that cannot be read as a scan
modeldb::ScanRecord scan_record(const std::filesystem::path& directory,
                                const std::filesystem::path& file, SceneInput* input = nullptr);

/// The scene processing of a run as recorded in its parameters ("process"):
/// sub-sampling, edge ratio, incidence, patch size, smoothing.
nlohmann::json process_params_json(const ProcessSceneParams& p);

/// A run's scan file and the processing it was recognized with: its region,
/// and the processing recorded with it (process_params_json()), else its
/// report's sub-sampling and the defaults.
struct RunSceneSpec {
    std::filesystem::path file;
    ProcessSceneParams params;
};
RunSceneSpec run_scene_spec(const modeldb::Workspace& ws, const modeldb::RunRecord& run);

/// The scene a run recognized in (run_scene_spec(), processed).
ProcessedScene process_run_scene(const RunSceneSpec& spec);
inline ProcessedScene run_scene(const modeldb::Workspace& ws, const modeldb::RunRecord& run) {
    return process_run_scene(run_scene_spec(ws, run));
}

}  // namespace artisan::tools
