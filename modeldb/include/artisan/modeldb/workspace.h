#pragma once
/// \file
/// The operator's workspace: an SQLite file of its own beside the model
/// database, holding the scans brought in, the regions of interest drawn on
/// them, the recognition runs with their parameters, every detection with
/// the operator's decision (pending, accepted, rejected), pose adjustment and
/// dimension fit, and a history of those changes that can be undone in turn.
/// One transaction per change, WAL journal: a killed process leaves the file
/// at its last committed change. Schema: modeldb/schema/workspace/*.sql,
/// documented in docs/modules/workspace.md. SQLite's types never appear here.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "artisan/core/error.h"

namespace artisan::modeldb {

/// Schema version of the workspace file this build writes and reads.
inline constexpr int kWorkspaceSchemaVersion = 1;

/// A scan of the workspace (table scan).
struct ScanRecord {
    std::int64_t id = 0;
    std::string path;  ///< relative to the workspace directory
    std::string sha256;
    int width = 0, height = 0;  ///< pixel grid (0 x 0 for a mesh)
    /// The scan's sensor frame in the world (the frame of the world model).
    Eigen::Matrix4d sensor_to_world = Eigen::Matrix4d::Identity();
    std::string added_utc;
};

/// A region of interest, pixels; x1 and y1 exclusive.
struct RoiRecord {
    std::int64_t id = 0;
    std::int64_t scan_id = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    std::string created_utc;
};

/// A recognition run.
struct RunRecord {
    std::int64_t id = 0;
    std::int64_t scan_id = 0;
    std::optional<std::int64_t> roi_id;  ///< none = the whole scan
    std::string db_path;                 ///< the model database
    std::string models = "*";            ///< comma-separated names, "*" = all
    std::string params_json = "{}";
    std::string status = "running";  ///< "running", "done" or "failed"
    std::string message;             ///< why it failed
    std::string result_json = "{}";  ///< the recognizer's report
    std::string started_utc, finished_utc;
};

enum class Decision { pending, accepted, rejected };
/// "pending", "accepted", "rejected".
const char* to_string(Decision d);
/// \throws InputError naming the text unless it is one of to_string()'s
Decision parse_decision(const std::string& text);

/// A model found by a run, as the recognizer reported it.
struct FoundObject {
    std::string model;
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  ///< model -> scan sensor, m
    double score = 0;
    std::string details_json = "{}";
};

/// A detection with the operator's decision on it.
struct DetectionRecord {
    std::int64_t id = 0;
    std::int64_t run_id = 0;
    int rank = 0;  ///< order in the run's report
    FoundObject found;
    Decision decision = Decision::pending;
    std::optional<Eigen::Matrix4d> adjusted_pose;  ///< set by adjust_pose()
    std::string adjusted_how;                      ///< "nudge", "icp", ...
    std::string fit_json;  ///< a dimension fit (JSON text), empty = none
    std::int64_t version = 1;  ///< raised by every change (optimistic locking)
    std::string changed_utc;
    /// The pose in force: the adjusted one, else the one found.
    const Eigen::Matrix4d& pose() const { return adjusted_pose ? *adjusted_pose : found.pose; }
};

/// One change of the history.
struct HistoryEntry {
    std::int64_t id = 0;
    std::string at_utc;
    std::string action;  ///< "decide", "adjust", "fit"
    std::int64_t detection_id = 0;
    std::string summary;  ///< e.g. "accepted (was pending)"
    bool undone = false;
};

/// Thrown when a change names a version that is no longer the detection's
/// (another client changed it first); the message names both versions.
class VersionConflict : public DatabaseError {
public:
    using DatabaseError::DatabaseError;
};

class Workspace {
public:
    struct OpenOptions {
        bool create = true;   ///< create a missing file
        bool read_only = false;
        int busy_timeout_ms = 10000;  ///< wait this long for another writer
    };

    /// Opens or creates a workspace file (migrating an older schema).
    /// \throws DatabaseError naming the file: a missing file without
    ///   `create`, a file that is not a workspace, a newer schema
    explicit Workspace(const std::filesystem::path& path, const OpenOptions& options);
    explicit Workspace(const std::filesystem::path& path) : Workspace(path, OpenOptions{}) {}
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;

    const std::filesystem::path& path() const;
    /// The directory scan paths are relative to (the file's own).
    std::filesystem::path directory() const;

    // Scans and regions of interest.
    /// Adds a scan (its path relative to directory()); an already present
    /// path is returned, its record updated when the file changed (SHA-256,
    /// grid, pose) and no run refers to it yet. \throws InputError for an
    /// absolute path, one leaving the directory (`..`), or a changed file that
    /// runs refer to
    ScanRecord add_scan(const ScanRecord& scan);
    std::vector<ScanRecord> scans() const;
    std::optional<ScanRecord> scan(std::int64_t id) const;
    /// \throws InputError for an unknown scan or a region off its grid
    RoiRecord add_roi(const RoiRecord& roi);
    std::optional<RoiRecord> roi(std::int64_t id) const;
    std::vector<RoiRecord> rois(std::int64_t scan_id) const;

    // Recognition runs.
    /// Records a run as "running"; returns it with its id and start time.
    RunRecord begin_run(const RunRecord& run);
    /// Marks a run done and stores its detections (all pending), in one
    /// transaction. \throws InputError unless the run is running
    RunRecord finish_run(std::int64_t run_id, const std::string& result_json,
                         const std::vector<FoundObject>& found);
    /// Marks a running run failed with `message`.
    void fail_run(std::int64_t run_id, const std::string& message);
    /// Marks every run still "running" failed with `message` (a server that
    /// starts: no run of an earlier process can still finish); returns how many.
    int fail_running_runs(const std::string& message);
    std::vector<RunRecord> runs() const;
    std::optional<RunRecord> run(std::int64_t id) const;

    // Detections and decisions. Each change below is one transaction and one
    // history entry; `if_version`, when given, must be the detection's
    // current version (\throws VersionConflict otherwise).
    std::vector<DetectionRecord> detections(std::optional<std::int64_t> run_id = {}) const;
    std::optional<DetectionRecord> detection(std::int64_t id) const;
    /// Detections accepted, in run and rank order: the world model.
    std::vector<DetectionRecord> accepted() const;
    DetectionRecord decide(std::int64_t detection_id, Decision decision,
                           std::optional<std::int64_t> if_version = {});
    /// Replaces the pose in force. \throws InputError unless `pose` is a
    /// finite rigid transform (orthonormal rotation, last row 0 0 0 1)
    DetectionRecord adjust_pose(std::int64_t detection_id, const Eigen::Matrix4d& pose,
                                const std::string& how,
                                std::optional<std::int64_t> if_version = {});
    /// Stores a dimension fit (JSON text; empty clears it).
    DetectionRecord set_fit(std::int64_t detection_id, const std::string& fit_json,
                            std::optional<std::int64_t> if_version = {});
    /// Reverses the latest change not yet undone, restoring the detection's
    /// decision, pose and fit as they were before it; none when there is
    /// nothing left to undo.
    std::optional<HistoryEntry> undo();
    /// The latest `limit` changes, newest first.
    std::vector<HistoryEntry> history(int limit = 100) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan::modeldb
