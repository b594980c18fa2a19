#pragma once
/// \file
/// What every route of `artisan serve` shares: the options, the workspace
/// (one connection, one change at a time), the model database's list, caches
/// of processed scans and model meshes, and the recognition job queue.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "artisan/mesh/mesh.h"
#include "artisan/modeldb/workspace.h"
#include "artisan/scene/process_scene.h"
#include "serve/recognition_jobs.h"

namespace artisan::tools::serve {

/// Options of `artisan serve`.
struct ServeOptions {
    std::string db;         ///< model database file
    std::string workspace;  ///< workspace file (created when missing)
    std::string host = "127.0.0.1";
    int port = 8080;
    std::filesystem::path web_root;  ///< the page's files (index.html, vendor/)
    std::filesystem::path artisan;   ///< this executable, for recognition runs
    int threads = 64;                ///< request threads (concurrent connections)
    bool quiet = false;              ///< no request log on stderr
};

/// An error answered with an HTTP status and {"error": message}.
struct ApiError : std::runtime_error {
    int status;
    ApiError(int s, const std::string& message) : std::runtime_error(message), status(s) {}
};

/// A scan as the page shows it: PNG pictures and the processed scene mesh.
struct ScanView {
    std::vector<std::uint8_t> range_png, intensity_png;
    std::vector<std::uint8_t> mesh;  ///< binary mesh (see mesh_bytes())
    double resolution_m = 0;
    std::size_t vertices = 0, faces = 0;
};

class ServeContext {
public:
    explicit ServeContext(ServeOptions options);
    ~ServeContext();
    const ServeOptions& options() const { return options_; }

    /// Runs `f(workspace)` with the workspace to itself (changes from
    /// concurrent requests are applied one after the other, each its own
    /// transaction).
    template <class F>
    auto with_workspace(F&& f) {
        std::lock_guard<std::mutex> lock(ws_mutex_);
        return f(*ws_);
    }
    /// The workspace's directory (scan and export paths are relative to it).
    std::filesystem::path directory() const { return directory_; }

    /// The model database's models as the page lists them.
    nlohmann::json models_json() const;
    bool has_model(const std::string& name) const;
    /// A model's outline as edge bytes (edge_bytes() of its CAD surface, else
    /// its remeshed mesh, creases over 25 degrees; cached).
    std::shared_ptr<const std::vector<std::uint8_t>> model_edges(const std::string& name);
    /// The pictures and mesh of a scan (processed once, then cached).
    std::shared_ptr<const ScanView> scan_view(std::int64_t scan_id);
    /// The processed scene of a run (its region and sub-sampling; cached).
    std::shared_ptr<const ProcessedScene> run_scene(std::int64_t run_id);

    RecognitionJobs& jobs() { return *jobs_; }

private:
    ServeOptions options_;
    std::filesystem::path directory_;
    std::mutex ws_mutex_;
    std::unique_ptr<modeldb::Workspace> ws_;
    nlohmann::json models_;
    std::mutex cache_mutex_;
    std::map<std::string, std::shared_ptr<const std::vector<std::uint8_t>>> model_edges_;
    std::map<std::int64_t, std::shared_ptr<const ScanView>> scan_views_;
    std::map<std::int64_t, std::shared_ptr<const ProcessedScene>> run_scenes_;
    std::unique_ptr<RecognitionJobs> jobs_;
};

/// Mesh bytes for the page: "AMSH", uint32 vertex count, uint32 face count,
/// float32 x y z per vertex, float32 normal x y z per vertex, uint32 three
/// indices per face; little-endian.
std::vector<std::uint8_t> mesh_bytes(const Points3& vertices, const Normals3& normals,
                                     const Faces3& faces);

/// The outline of a mesh as line segments for the page's wireframes: its
/// boundary edges and the edges whose faces meet at more than `crease_deg`.
/// "AEDG", uint32 segment count, float32 x y z of both ends per segment.
std::vector<std::uint8_t> edge_bytes(const Mesh& mesh, double crease_deg);

}  // namespace artisan::tools::serve
