#pragma once
/// \file
/// `artisan recognize --workspace W`: a recognition run recorded in the
/// operator's workspace (the scan, its region of interest, the run's
/// parameters and report, every detection pending a decision).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "artisan/modeldb/workspace.h"
#include "artisan/scene/grid_mesh.h"

namespace artisan::tools {

/// Where and how to record.
struct RunToRecord {
    std::filesystem::path workspace;  ///< the workspace file (created when missing)
    /// A run already begun (by `artisan serve`) to complete; 0 = record a new one.
    std::int64_t run_id = 0;
};

/// Records the report of `artisan recognize --json` (its "detections" and
/// "ambiguous" entries, each with "model", "pose" and "score"; an ambiguous
/// one is marked "turn_ambiguous" in its details) for `scene` (a file inside
/// the workspace directory) with its region of interest (none = the whole
/// scan; x1 or y1 = 0: to the edge) and `params`. Returns the run.
/// \throws InputError for a scene outside the workspace directory or a begun
/// run of another scan
modeldb::RunRecord record_run(const RunToRecord& where, const std::string& scene,
                              const std::optional<PixelRect>& roi, const std::string& db,
                              const std::string& models, const nlohmann::json& params,
                              const nlohmann::json& report);

/// The detections of a recognize report as found objects.
std::vector<modeldb::FoundObject> found_objects(const nlohmann::json& report);

}  // namespace artisan::tools
