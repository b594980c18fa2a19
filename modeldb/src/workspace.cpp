// The operator's workspace file (artisan/modeldb/workspace.h); schema in
// modeldb/schema/workspace/*.sql, docs/modules/workspace.md.
#include "artisan/modeldb/workspace.h"

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "sqlite_store.h"
#include "workspace_migrations.h"

namespace artisan::modeldb {
namespace {

using namespace sqlite;

/// PRAGMA application_id of every workspace file: 'ARTW' in ASCII.
constexpr std::int32_t kWorkspaceApplicationId = 0x41525457;
static_assert(static_cast<int>(detail::kWorkspaceMigrations.size()) == kWorkspaceSchemaVersion,
              "modeldb/CMakeLists.txt must list exactly kWorkspaceSchemaVersion workspace "
              "migration scripts");
const Schema kWorkspaceSchema{kWorkspaceApplicationId, kWorkspaceSchemaVersion,
                              detail::kWorkspaceMigrations, "Artisan workspace"};

constexpr std::string_view kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

/// A pose as its stored blob: row-major, little-endian float64.
struct PoseBlob {
    std::array<double, 16> v{};
    LeBytes bytes;
    PoseBlob(const PoseBlob&) = delete;  // `bytes` points into `v`
    PoseBlob& operator=(const PoseBlob&) = delete;
    explicit PoseBlob(const Eigen::Matrix4d& m) {
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) v[std::size_t(r * 4 + c)] = m(r, c);
        bytes = le_bytes(v.data(), 16);
    }
};

Eigen::Matrix4d read_pose(const Statement& st, int c, std::string_view what) {
    std::array<double, 16> v{};
    from_le_bytes(st.column_blob(c, 16 * sizeof(double), what), 16, v.data());
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) m(r, k) = v[std::size_t(r * 4 + k)];
    return m;
}

constexpr std::string_view kScanColumns =
    "id, path, sha256, width, height, sensor_to_world, added_utc";
ScanRecord read_scan(const Statement& st) {
    ScanRecord s{st.column_int64(0), st.column_text(1), st.column_text(2),
                 int(st.column_int64(3)), int(st.column_int64(4))};
    s.sensor_to_world = read_pose(st, 5, fmt::format("scan {} sensor_to_world", s.id));
    s.added_utc = st.column_text(6);
    return s;
}

constexpr std::string_view kRoiColumns = "id, scan_id, x0, y0, x1, y1, created_utc";
RoiRecord read_roi(const Statement& st) {
    return RoiRecord{st.column_int64(0),      st.column_int64(1),      int(st.column_int64(2)),
                     int(st.column_int64(3)), int(st.column_int64(4)), int(st.column_int64(5)),
                     st.column_text(6)};
}

constexpr std::string_view kRunColumns =
    "id, scan_id, roi_id, db_path, models, params_json, status, message, result_json, "
    "started_utc, coalesce(finished_utc, '')";
RunRecord read_run(const Statement& st) {
    RunRecord r;
    r.id = st.column_int64(0);
    r.scan_id = st.column_int64(1);
    if (!st.column_is_null(2)) r.roi_id = st.column_int64(2);
    r.db_path = st.column_text(3);
    r.models = st.column_text(4);
    r.params_json = st.column_text(5);
    r.status = st.column_text(6);
    r.message = st.column_text(7);
    r.result_json = st.column_text(8);
    r.started_utc = st.column_text(9);
    r.finished_utc = st.column_text(10);
    return r;
}

constexpr std::string_view kDetectionColumns =
    "id, run_id, rank, model, found_pose, score, details_json, decision, adjusted_pose, "
    "adjusted_how, fit_json, version, changed_utc";
DetectionRecord read_detection(const Statement& st) {
    DetectionRecord d;
    d.id = st.column_int64(0);
    d.run_id = st.column_int64(1);
    d.rank = int(st.column_int64(2));
    d.found.model = st.column_text(3);
    d.found.pose = read_pose(st, 4, fmt::format("detection {} found_pose", d.id));
    d.found.score = st.column_double(5);
    d.found.details_json = st.column_text(6);
    d.decision = parse_decision(st.column_text(7));
    if (!st.column_is_null(8))
        d.adjusted_pose = read_pose(st, 8, fmt::format("detection {} adjusted_pose", d.id));
    d.adjusted_how = st.column_text(9);
    d.fit_json = st.column_text(10);
    d.version = st.column_int64(11);
    d.changed_utc = st.column_text(12);
    return d;
}

constexpr std::string_view kHistoryColumns =
    "id, at_utc, action, detection_id, summary, undone";
HistoryEntry read_history(const Statement& st) {
    return HistoryEntry{st.column_int64(0), st.column_text(1), st.column_text(2),
                        st.column_int64(3), st.column_text(4), st.column_int64(5) != 0};
}

/// A relative path that stays inside the workspace directory.
bool inside(const std::filesystem::path& p) {
    if (p.empty() || p.is_absolute() || p.has_root_name()) return false;
    for (const auto& part : p.lexically_normal())
        if (part == "..") return false;
    return true;
}

void check_rigid(const Eigen::Matrix4d& m, const std::string& file) {
    if (!m.allFinite())
        throw InputError(file + ": a pose must be finite");
    const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
    const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orth > 1e-6 || R.determinant() < 0 ||
        (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 0)
        throw InputError(fmt::format(
            "{}: a pose must be a rigid transform (rotation orthonormal to 1e-6, here {:.2g}; "
            "determinant +1; last row 0 0 0 1)",
            file, orth));
}

}  // namespace

const char* to_string(Decision d) {
    switch (d) {
        case Decision::pending: return "pending";
        case Decision::accepted: return "accepted";
        case Decision::rejected: return "rejected";
    }
    return "pending";
}

Decision parse_decision(const std::string& text) {
    if (text == "pending") return Decision::pending;
    if (text == "accepted") return Decision::accepted;
    if (text == "rejected") return Decision::rejected;
    throw InputError("decision '" + text + "': expected pending, accepted or rejected");
}

struct Workspace::Impl {
    std::filesystem::path path;
    Connection conn;
    bool read_only = false;

    void require_writable(std::string_view what) const {
        if (read_only)
            throw DatabaseError(
                fmt::format("{}: opened read-only; cannot {}", conn.file, what));
    }

    std::optional<DetectionRecord> detection(std::int64_t id) const {
        Statement st(conn, fmt::format("SELECT {} FROM detection WHERE id = ?", kDetectionColumns),
                     "reading a detection");
        st.bind(1, id);
        if (!st.step()) return std::nullopt;
        return read_detection(st);
    }

    /// The detection a change applies to, checked against `if_version`.
    DetectionRecord current(std::int64_t id, std::optional<std::int64_t> if_version) const {
        std::optional<DetectionRecord> d = detection(id);
        if (!d) throw InputError(fmt::format("{}: no detection {}", conn.file, id));
        if (if_version && *if_version != d->version)
            throw VersionConflict(fmt::format(
                "{}: detection {} is at version {}, not {} (changed by another client)",
                conn.file, id, d->version, *if_version));
        return *d;
    }

    /// Writes a detection's decision, adjusted pose and fit and raises its
    /// version, in the caller's transaction.
    void write_state(const DetectionRecord& d, std::string_view context) const {
        Statement st(conn,
                     fmt::format("UPDATE detection SET decision = ?, adjusted_pose = ?, "
                                 "adjusted_how = ?, fit_json = ?, version = version + 1, "
                                 "changed_utc = {} WHERE id = ?",
                                 kNow),
                     context);
        st.bind(1, std::string_view(to_string(d.decision)));
        std::optional<PoseBlob> pose;
        if (d.adjusted_pose) {
            pose.emplace(*d.adjusted_pose);
            st.bind_blob(2, pose->bytes);
        }  // unbound = NULL
        st.bind(3, std::string_view(d.adjusted_how));
        st.bind(4, std::string_view(d.fit_json));
        st.bind(5, d.id);
        st.run();
    }

    /// Writes the detection's new state and a history entry holding the old
    /// one, in the caller's transaction.
    void change(const DetectionRecord& before, const DetectionRecord& after,
                std::string_view action, const std::string& summary) const {
        write_state(after, "changing a detection");
        Statement st(conn,
                     fmt::format("INSERT INTO history (at_utc, action, detection_id, summary, "
                                 "before_decision, before_adjusted_pose, before_adjusted_how, "
                                 "before_fit_json) VALUES ({}, ?, ?, ?, ?, ?, ?, ?)",
                                 kNow),
                     "recording the change");
        st.bind(1, action);
        st.bind(2, before.id);
        st.bind(3, std::string_view(summary));
        st.bind(4, std::string_view(to_string(before.decision)));
        std::optional<PoseBlob> pose;
        if (before.adjusted_pose) {
            pose.emplace(*before.adjusted_pose);
            st.bind_blob(5, pose->bytes);
        }
        st.bind(6, std::string_view(before.adjusted_how));
        st.bind(7, std::string_view(before.fit_json));
        st.run();
    }

    template <class Edit>
    DetectionRecord apply(std::int64_t id, std::optional<std::int64_t> if_version,
                          std::string_view action, Edit edit) {
        require_writable(fmt::format("change detection {}", id));
        Transaction tx(conn, Transaction::Kind::write, fmt::format("changing detection {}", id));
        const DetectionRecord before = current(id, if_version);
        DetectionRecord after = before;
        const std::string summary = edit(after);
        change(before, after, action, summary);
        DetectionRecord out = *detection(id);
        tx.commit();
        return out;
    }
};

Workspace::Workspace(const std::filesystem::path& path, const OpenOptions& options)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = path;
    m.read_only = options.read_only;
    Connection& conn = m.conn;
    conn.file = path.string();
    conn.busy_timeout_ms = std::max(0, options.busy_timeout_ms);
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) {
        if (options.read_only || !options.create)
            throw DatabaseError(conn.file + ": no such workspace file");
    } else if (std::filesystem::is_directory(status)) {
        throw DatabaseError(conn.file + ": is a directory, not a workspace file");
    }
    const int flags = options.read_only
                          ? SQLITE_OPEN_READONLY
                          : SQLITE_OPEN_READWRITE | (options.create ? SQLITE_OPEN_CREATE : 0);
    const int rc = sqlite3_open_v2(conn.file.c_str(), &conn.db, flags, nullptr);
    if (rc != SQLITE_OK) conn.fail("cannot open", rc);
    sqlite3_extended_result_codes(conn.db, 1);
    sqlite3_busy_timeout(conn.db, conn.busy_timeout_ms);
    const FileState state = read_state(conn);
    classify(conn, state, kWorkspaceSchema);
    conn.exec("PRAGMA foreign_keys = ON", "enabling foreign keys");
    if (options.read_only) {
        if (state.user_version < kWorkspaceSchemaVersion)
            throw DatabaseError(fmt::format(
                "{}: workspace schema version {} is older than this build's ({}); open it "
                "once read-write to migrate it",
                conn.file, state.user_version, kWorkspaceSchemaVersion));
        return;
    }
    enable_wal(conn);
    // synchronous = FULL: a committed decision survives a power cut, not
    // only a killed process (WAL's default, NORMAL, may lose the last ones).
    conn.exec("PRAGMA synchronous = FULL", "setting PRAGMA synchronous");
    if (state.user_version < kWorkspaceSchemaVersion) migrate(conn, kWorkspaceSchema);
}

Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

const std::filesystem::path& Workspace::path() const { return impl_->path; }

std::filesystem::path Workspace::directory() const {
    const std::filesystem::path abs = std::filesystem::absolute(impl_->path);
    return abs.parent_path();
}

ScanRecord Workspace::add_scan(const ScanRecord& scan) {
    const Connection& conn = impl_->conn;
    if (!inside(scan.path))
        throw InputError(fmt::format(
            "{}: scan path '{}' must be relative to the workspace directory and stay inside it",
            conn.file, scan.path));
    impl_->require_writable("add a scan");
    check_rigid(scan.sensor_to_world, conn.file);
    const PoseBlob sensor(scan.sensor_to_world);
    const std::string rel = std::filesystem::path(scan.path).lexically_normal().generic_string();
    Transaction tx(conn, Transaction::Kind::write, "adding a scan");
    {
        Statement st(conn,
                     fmt::format("INSERT INTO scan (path, sha256, width, height, "
                                 "sensor_to_world, added_utc) VALUES (?, ?, ?, ?, ?, {}) "
                                 "ON CONFLICT(path) DO NOTHING",
                                 kNow),
                     "adding a scan");
        st.bind(1, std::string_view(rel));
        st.bind(2, std::string_view(scan.sha256));
        st.bind(3, std::int64_t(scan.width));
        st.bind(4, std::int64_t(scan.height));
        st.bind_blob(5, sensor.bytes);
        st.run();
    }
    auto stored = [&] {
        Statement st(conn, fmt::format("SELECT {} FROM scan WHERE path = ?", kScanColumns),
                     "reading a scan");
        st.bind(1, std::string_view(rel));
        if (!st.step()) throw DatabaseError(conn.file + ": the scan just added is missing");
        return read_scan(st);
    };
    ScanRecord out = stored();
    if (out.sha256 != scan.sha256 || out.width != scan.width || out.height != scan.height ||
        out.sensor_to_world != scan.sensor_to_world) {
        // The file changed since it was added: the record follows it while no
        // run refers to it; a run's scan is kept as it was recognized.
        Statement used(conn, "SELECT count(*) FROM run WHERE scan_id = ?", "counting runs");
        used.bind(1, out.id);
        used.step();
        if (used.column_int64(0) > 0)
            throw InputError(fmt::format(
                "{}: scan {} has changed since it was added (SHA-256 {} is now {}) and runs "
                "refer to it; give the new scan another file name",
                conn.file, rel, out.sha256, scan.sha256));
        Statement up(conn,
                     "UPDATE scan SET sha256 = ?, width = ?, height = ?, sensor_to_world = ? "
                     "WHERE id = ?",
                     "updating a changed scan");
        up.bind(1, std::string_view(scan.sha256));
        up.bind(2, std::int64_t(scan.width));
        up.bind(3, std::int64_t(scan.height));
        up.bind_blob(4, sensor.bytes);
        up.bind(5, out.id);
        up.run();
        out = stored();
    }
    tx.commit();
    return out;
}

std::vector<ScanRecord> Workspace::scans() const {
    Statement st(impl_->conn, fmt::format("SELECT {} FROM scan ORDER BY id", kScanColumns),
                 "listing scans");
    std::vector<ScanRecord> out;
    while (st.step()) out.push_back(read_scan(st));
    return out;
}

std::optional<ScanRecord> Workspace::scan(std::int64_t id) const {
    Statement st(impl_->conn, fmt::format("SELECT {} FROM scan WHERE id = ?", kScanColumns),
                 "reading a scan");
    st.bind(1, id);
    if (!st.step()) return std::nullopt;
    return read_scan(st);
}

RoiRecord Workspace::add_roi(const RoiRecord& roi) {
    const Connection& conn = impl_->conn;
    impl_->require_writable("add a region of interest");
    const std::optional<ScanRecord> s = scan(roi.scan_id);
    if (!s) throw InputError(fmt::format("{}: no scan {}", conn.file, roi.scan_id));
    if (roi.x0 < 0 || roi.y0 < 0 || roi.x1 <= roi.x0 || roi.y1 <= roi.y0 ||
        (s->width > 0 && (roi.x1 > s->width || roi.y1 > s->height)))
        throw InputError(fmt::format(
            "{}: region {},{},{},{} is not a non-empty rectangle on scan {}'s {} x {} grid",
            conn.file, roi.x0, roi.y0, roi.x1, roi.y1, s->id, s->width, s->height));
    Transaction tx(conn, Transaction::Kind::write, "adding a region of interest");
    Statement st(conn,
                 fmt::format("INSERT INTO roi (scan_id, x0, y0, x1, y1, created_utc) VALUES "
                             "(?, ?, ?, ?, ?, {}) RETURNING {}",
                             kNow, kRoiColumns),
                 "adding a region of interest");
    st.bind(1, roi.scan_id);
    st.bind(2, std::int64_t(roi.x0));
    st.bind(3, std::int64_t(roi.y0));
    st.bind(4, std::int64_t(roi.x1));
    st.bind(5, std::int64_t(roi.y1));
    if (!st.step()) throw DatabaseError(conn.file + ": adding a region of interest: no row");
    RoiRecord out = read_roi(st);
    st.run();
    tx.commit();
    return out;
}

std::optional<RoiRecord> Workspace::roi(std::int64_t id) const {
    Statement st(impl_->conn, fmt::format("SELECT {} FROM roi WHERE id = ?", kRoiColumns),
                 "reading a region of interest");
    st.bind(1, id);
    if (!st.step()) return std::nullopt;
    return read_roi(st);
}

std::vector<RoiRecord> Workspace::rois(std::int64_t scan_id) const {
    Statement st(impl_->conn,
                 fmt::format("SELECT {} FROM roi WHERE scan_id = ? ORDER BY id", kRoiColumns),
                 "listing regions of interest");
    st.bind(1, scan_id);
    std::vector<RoiRecord> out;
    while (st.step()) out.push_back(read_roi(st));
    return out;
}

RunRecord Workspace::begin_run(const RunRecord& run) {
    const Connection& conn = impl_->conn;
    impl_->require_writable("record a run");
    if (!scan(run.scan_id)) throw InputError(fmt::format("{}: no scan {}", conn.file, run.scan_id));
    if (run.roi_id) {
        const std::optional<RoiRecord> r = roi(*run.roi_id);
        if (!r || r->scan_id != run.scan_id)
            throw InputError(fmt::format("{}: region {} is not one of scan {}'s", conn.file,
                                         *run.roi_id, run.scan_id));
    }
    Transaction tx(conn, Transaction::Kind::write, "recording a run");
    Statement st(conn,
                 fmt::format("INSERT INTO run (scan_id, roi_id, db_path, models, params_json, "
                             "status, started_utc) VALUES (?, ?, ?, ?, ?, 'running', {}) "
                             "RETURNING {}",
                             kNow, kRunColumns),
                 "recording a run");
    st.bind(1, run.scan_id);
    if (run.roi_id) st.bind(2, *run.roi_id);
    st.bind(3, std::string_view(run.db_path));
    st.bind(4, std::string_view(run.models));
    st.bind(5, std::string_view(run.params_json));
    if (!st.step()) throw DatabaseError(conn.file + ": recording a run: no row");
    RunRecord out = read_run(st);
    st.run();
    tx.commit();
    return out;
}

RunRecord Workspace::finish_run(std::int64_t run_id, const std::string& result_json,
                                const std::vector<FoundObject>& found) {
    const Connection& conn = impl_->conn;
    impl_->require_writable("finish a run");
    Transaction tx(conn, Transaction::Kind::write, fmt::format("finishing run {}", run_id));
    const std::optional<RunRecord> r = run(run_id);
    if (!r || r->status != "running")
        throw InputError(fmt::format("{}: run {} is not running", conn.file, run_id));
    for (std::size_t k = 0; k < found.size(); ++k) {
        const FoundObject& f = found[k];
        check_rigid(f.pose, conn.file);
        if (!std::isfinite(f.score))
            throw InputError(fmt::format("{}: detection {} of run {}: score is not finite",
                                         conn.file, k, run_id));
        const PoseBlob pose(f.pose);
        Statement st(conn,
                     fmt::format("INSERT INTO detection (run_id, rank, model, found_pose, score, "
                                 "details_json, changed_utc) VALUES (?, ?, ?, ?, ?, ?, {})",
                                 kNow),
                     "storing a detection");
        st.bind(1, run_id);
        st.bind(2, std::int64_t(k));
        st.bind(3, std::string_view(f.model));
        st.bind_blob(4, pose.bytes);
        st.bind(5, f.score);
        st.bind(6, std::string_view(f.details_json));
        st.run();
    }
    {
        Statement st(conn,
                     fmt::format("UPDATE run SET status = 'done', result_json = ?, "
                                 "finished_utc = {} WHERE id = ?",
                                 kNow),
                     "finishing a run");
        st.bind(1, std::string_view(result_json));
        st.bind(2, run_id);
        st.run();
    }
    RunRecord out = *run(run_id);
    tx.commit();
    return out;
}

void Workspace::fail_run(std::int64_t run_id, const std::string& message) {
    const Connection& conn = impl_->conn;
    impl_->require_writable("record a failed run");
    Transaction tx(conn, Transaction::Kind::write, fmt::format("failing run {}", run_id));
    Statement st(conn,
                 fmt::format("UPDATE run SET status = 'failed', message = ?, finished_utc = {} "
                             "WHERE id = ? AND status = 'running'",
                             kNow),
                 "recording a failed run");
    st.bind(1, std::string_view(message));
    st.bind(2, run_id);
    st.run();
    tx.commit();
}

int Workspace::fail_running_runs(const std::string& message) {
    const Connection& conn = impl_->conn;
    impl_->require_writable("record interrupted runs");
    Transaction tx(conn, Transaction::Kind::write, "recording interrupted runs");
    Statement st(conn,
                 fmt::format("UPDATE run SET status = 'failed', message = ?, finished_utc = {} "
                             "WHERE status = 'running'",
                             kNow),
                 "recording interrupted runs");
    st.bind(1, std::string_view(message));
    st.run();
    const int n = sqlite3_changes(conn.db);
    tx.commit();
    return n;
}

std::vector<RunRecord> Workspace::runs() const {
    Statement st(impl_->conn, fmt::format("SELECT {} FROM run ORDER BY id", kRunColumns),
                 "listing runs");
    std::vector<RunRecord> out;
    while (st.step()) out.push_back(read_run(st));
    return out;
}

std::optional<RunRecord> Workspace::run(std::int64_t id) const {
    Statement st(impl_->conn, fmt::format("SELECT {} FROM run WHERE id = ?", kRunColumns),
                 "reading a run");
    st.bind(1, id);
    if (!st.step()) return std::nullopt;
    return read_run(st);
}

std::vector<DetectionRecord> Workspace::detections(std::optional<std::int64_t> run_id) const {
    Statement st(impl_->conn,
                 fmt::format("SELECT {} FROM detection {} ORDER BY run_id, rank",
                             kDetectionColumns, run_id ? "WHERE run_id = ?" : ""),
                 "listing detections");
    if (run_id) st.bind(1, *run_id);
    std::vector<DetectionRecord> out;
    while (st.step()) out.push_back(read_detection(st));
    return out;
}

std::optional<DetectionRecord> Workspace::detection(std::int64_t id) const {
    return impl_->detection(id);
}

std::vector<DetectionRecord> Workspace::accepted() const {
    std::vector<DetectionRecord> out = detections();
    std::erase_if(out, [](const DetectionRecord& d) { return d.decision != Decision::accepted; });
    return out;
}

DetectionRecord Workspace::decide(std::int64_t detection_id, Decision decision,
                                  std::optional<std::int64_t> if_version) {
    return impl_->apply(detection_id, if_version, "decide", [&](DetectionRecord& d) {
        const std::string summary =
            fmt::format("{} (was {})", to_string(decision), to_string(d.decision));
        d.decision = decision;
        return summary;
    });
}

DetectionRecord Workspace::adjust_pose(std::int64_t detection_id, const Eigen::Matrix4d& pose,
                                       const std::string& how,
                                       std::optional<std::int64_t> if_version) {
    check_rigid(pose, impl_->conn.file);
    return impl_->apply(detection_id, if_version, "adjust", [&](DetectionRecord& d) {
        // The model's origin moved by this much and its axes turned by this
        // angle.
        const Eigen::Matrix3d turn =
            pose.topLeftCorner<3, 3>() * d.pose().topLeftCorner<3, 3>().transpose();
        const double deg = Eigen::AngleAxisd(turn).angle() * 180 / M_PI;
        const double moved = (pose.topRightCorner<3, 1>() - d.pose().topRightCorner<3, 1>()).norm();
        const std::string summary =
            fmt::format("pose by {}: moved {:.4f} m, turned {:.3f} deg", how, moved, deg);
        d.adjusted_pose = pose;
        d.adjusted_how = how;
        return summary;
    });
}

DetectionRecord Workspace::set_fit(std::int64_t detection_id, const std::string& fit_json,
                                   std::optional<std::int64_t> if_version) {
    return impl_->apply(detection_id, if_version, "fit", [&](DetectionRecord& d) {
        d.fit_json = fit_json;
        return fit_json.empty() ? std::string("fit cleared") : std::string("fit stored");
    });
}

std::optional<HistoryEntry> Workspace::undo() {
    const Connection& conn = impl_->conn;
    impl_->require_writable("undo");
    Transaction tx(conn, Transaction::Kind::write, "undoing the last change");
    Statement st(conn,
                 fmt::format("SELECT {}, before_decision, before_adjusted_pose, "
                             "before_adjusted_how, before_fit_json FROM history WHERE undone = 0 "
                             "ORDER BY id DESC LIMIT 1",
                             kHistoryColumns),
                 "finding the last change");
    if (!st.step()) return std::nullopt;
    HistoryEntry h = read_history(st);
    DetectionRecord restored = *impl_->detection(h.detection_id);
    restored.decision = parse_decision(st.column_text(6));
    restored.adjusted_pose.reset();
    if (!st.column_is_null(7))
        restored.adjusted_pose = read_pose(st, 7, fmt::format("history {} before_adjusted_pose", h.id));
    restored.adjusted_how = st.column_text(8);
    restored.fit_json = st.column_text(9);
    impl_->write_state(restored, "restoring a detection");
    {
        Statement up(conn, "UPDATE history SET undone = 1 WHERE id = ?", "marking a change undone");
        up.bind(1, h.id);
        up.run();
    }
    h.undone = true;
    tx.commit();
    return h;
}

std::vector<HistoryEntry> Workspace::history(int limit) const {
    Statement st(impl_->conn,
                 fmt::format("SELECT {} FROM history ORDER BY id DESC LIMIT ?", kHistoryColumns),
                 "reading the history");
    st.bind(1, std::int64_t(std::max(0, limit)));
    std::vector<HistoryEntry> out;
    while (st.step()) out.push_back(read_history(st));
    return out;
}

}  // namespace artisan::modeldb
