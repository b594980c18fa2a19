#pragma once
/// \file
/// The world model for robot planners (`artisan world export`): every
/// accepted detection of a workspace as a named node of a glTF 2 scene, the
/// models' meshes stored once and referenced by their nodes, and a JSON
/// summary beside it. See docs/modules/workspace.md.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "artisan/modeldb/workspace.h"

namespace artisan::tools {

struct WorldExportOptions {
    /// The model database the meshes come from; empty = each run's own.
    std::string db;
    /// "cad": the model's detailed surface (the imported CAD mesh) when the
    /// database holds one, else the remeshed mesh; "remeshed": always that.
    std::string surface = "cad";
};

/// What export_world() wrote.
struct WorldExportReport {
    std::filesystem::path gltf, bin, summary;  ///< the three files
    int objects = 0;                           ///< nodes (accepted detections)
    int meshes = 0;                            ///< distinct meshes
    nlohmann::json json;  ///< the summary written to `summary`
};

/// A detection as `artisan world list --json` and the serve API give it:
/// id, run, model, score, found and current pose (4 x 4 row-major, model ->
/// scan sensor), decision, adjustment, fit, recognizer details, version.
nlohmann::json detection_json(const modeldb::DetectionRecord& d);
/// A history entry as `artisan world history --json` and the serve API give it.
nlohmann::json history_json(const modeldb::HistoryEntry& h);

/// The pose of an accepted detection in the world model: the scan's
/// sensor_to_world times the pose in force (model -> sensor).
Eigen::Matrix4d model_to_world(const modeldb::DetectionRecord& d, const modeldb::ScanRecord& s);

/// Writes `out` (.gltf: JSON with its buffer in `out` with extension .bin) and
/// the summary (`out` with extension .json). A detection with a cylinder fit
/// is drawn as the fitted cylinder (a unit cylinder mesh scaled by radius and
/// length). Each file is written beside and renamed into place.
/// \throws InputError for an `out` that does not end in .gltf or a run whose
///   model database lacks an accepted model; DatabaseError / FormatError
///   naming the file that cannot be read or written
WorldExportReport export_world(const modeldb::Workspace& ws, const std::filesystem::path& out,
                               const WorldExportOptions& options = {});

}  // namespace artisan::tools
