// The SQLite model database. SQLite is reached only here, in workspace.cpp and
// in sqlite_store.h; the schema is in modeldb/schema/*.sql (embedded as
// modeldb_migrations.h) and docs/modules/modeldb.md.
#include "artisan/modeldb/model_database.h"

#include "sqlite_store.h"

#include <Eigen/LU>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <system_error>
#include <thread>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "artisan/core/error.h"
#include "modeldb_migrations.h"

namespace artisan::modeldb {
namespace {

using namespace sqlite;

/// PRAGMA application_id of every artisan model database: 'ARTI' in ASCII.
constexpr std::int32_t kApplicationId = 0x41525449;

static_assert(static_cast<int>(detail::kMigrations.size()) == kSchemaVersion,
              "modeldb/CMakeLists.txt must list exactly kSchemaVersion "
              "migration scripts");
static_assert(std::numeric_limits<double>::is_iec559 &&
                  std::numeric_limits<float>::is_iec559,
              "blobs store IEEE 754 float64/float32");
static_assert(sizeof(int) == 4, "Faces3 indices are stored as int32");
static_assert(std::endian::native == std::endian::little ||
                  std::endian::native == std::endian::big,
              "mixed-endian hosts are not supported");

/// The model database's kind of file.
const Schema kModelSchema{kApplicationId, kSchemaVersion, detail::kMigrations,
                          "Artisan model database"};

// ---- rows
// -----------------------------------------------------------------------------------

/// Columns of `model` in the order read_info() expects.
constexpr std::string_view kModelColumns =
    "id, name, source_path, source_sha256, unit, unit_source, metres_per_unit, "
    "resolution_m, "
    "target_edge_m, bbox_min_x_m, bbox_min_y_m, bbox_min_z_m, bbox_max_x_m, "
    "bbox_max_y_m, "
    "bbox_max_z_m, diameter_m, surface_area_sq_m, hausdorff_m, vertices, "
    "faces, created_utc, "
    "report_json, source_kind, "
    "(SELECT vertex_count FROM detail_mesh d WHERE d.model_id = model.id), "
    "(SELECT face_count FROM detail_mesh d WHERE d.model_id = model.id)";

ModelInfo read_info(const Statement& st) {
    ModelInfo m;
    int c = 0;
    m.id = st.column_int64(c++);
    m.name = st.column_text(c++);
    m.source_path = st.column_text(c++);
    m.source_sha256 = st.column_text(c++);
    m.unit = st.column_text(c++);
    m.unit_source = st.column_text(c++);
    m.metres_per_unit = st.column_double(c++);
    m.resolution_m = st.column_double(c++);
    m.target_edge_m = st.column_double(c++);
    for (int k = 0; k < 3; ++k) m.bbox.min[k] = st.column_double(c++);
    for (int k = 0; k < 3; ++k) m.bbox.max[k] = st.column_double(c++);
    m.diameter_m = st.column_double(c++);
    m.surface_area_sq_m = st.column_double(c++);
    m.hausdorff_m = st.column_double(c++);
    m.vertices = st.column_int64(c++);
    m.faces = st.column_int64(c++);
    m.created_utc = st.column_text(c++);
    m.report_json = st.column_text(c++);
    m.source_kind = st.column_text(c++);
    m.detail_vertices = st.column_is_null(c) ? 0 : st.column_int64(c);
    ++c;
    m.detail_faces = st.column_is_null(c) ? 0 : st.column_int64(c);
    return m;
}

std::vector<std::string> read_stack_keys(const Connection& conn,
                                         std::int64_t model_id) {
    Statement st(
        conn,
        "SELECT params_key FROM spin_stack WHERE model_id = ? ORDER BY id",
        "reading stack keys");
    st.bind(1, model_id);
    std::vector<std::string> keys;
    while (st.step()) keys.push_back(st.column_text(0));
    return keys;
}

/// The source_scan rows of every model, by model id.
std::unordered_map<std::int64_t, std::vector<SourceScan>> read_source_scans(
    const Connection& conn, std::optional<std::int64_t> only_model) {
    Statement st(conn,
                 std::string("SELECT model_id, path, sha256, roi, scan_to_model "
                             "FROM source_scan") +
                     (only_model ? " WHERE model_id = ?" : "") +
                     " ORDER BY model_id, ordinal",
                 "reading source scans");
    if (only_model) st.bind(1, *only_model);
    std::unordered_map<std::int64_t, std::vector<SourceScan>> out;
    while (st.step()) {
        SourceScan s;
        s.path = st.column_text(1);
        s.sha256 = st.column_text(2);
        s.roi = st.column_text(3);
        Eigen::Matrix<double, 4, 4, Eigen::RowMajor> m;
        from_le_bytes(st.column_blob(4, 16 * sizeof(double),
                                     "source_scan.scan_to_model of " + s.path),
                      16, m.data());
        s.scan_to_model = m;
        out[st.column_int64(0)].push_back(std::move(s));
    }
    return out;
}

std::optional<ModelInfo> find_info(const Connection& conn,
                                   std::string_view name) {
    Statement st(
        conn, fmt::format("SELECT {} FROM model WHERE name = ?", kModelColumns),
        fmt::format("looking up model '{}'", name));
    st.bind(1, name);
    if (!st.step()) return std::nullopt;
    ModelInfo info = read_info(st);
    info.stack_keys = read_stack_keys(conn, info.id);
    if (auto scans = read_source_scans(conn, info.id); !scans.empty())
        info.scans = std::move(scans.begin()->second);
    return info;
}

/// Stack of `key` as stored in row columns (rows, cols, images) starting at
/// `first`.
SpinStack read_stack_images(const Statement& st, int first,
                            std::string_view what) {
    const std::int64_t rows = st.column_int64(first);
    const std::int64_t cols = st.column_int64(first + 1);
    const auto n =
        static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
    const void* blob = st.column_blob(first + 2, n * sizeof(float), what);
    SpinStack images(rows, cols);
    from_le_bytes(blob, n, images.data());
    return images;
}

void insert_stack(const Connection& conn, std::int64_t model_id,
                  const StackRecord& stack, bool upsert,
                  std::string_view context) {
    std::string sql =
        "INSERT INTO spin_stack (model_id, params_key, bin_size_m, "
        "image_width_bins, "
        "support_angle_deg, row_count, col_count, images, created_utc) VALUES "
        "(?, ?, ?, ?, ?, ?, ?, ?, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))";
    if (upsert)
        sql +=
            " ON CONFLICT (model_id, params_key) DO UPDATE SET bin_size_m = "
            "excluded.bin_size_m, "
            "image_width_bins = excluded.image_width_bins, "
            "support_angle_deg = excluded.support_angle_deg, row_count = "
            "excluded.row_count, "
            "col_count = excluded.col_count, images = excluded.images, "
            "created_utc = excluded.created_utc";
    const LeBytes images = le_bytes(
        stack.images.data(), static_cast<std::size_t>(stack.images.size()));
    Statement st(conn, sql, context);
    st.bind(1, model_id);
    st.bind(2, params_key(stack.params));
    st.bind(3, stack.params.bin_size_m);
    st.bind(4, static_cast<std::int64_t>(stack.params.image_width_bins));
    st.bind(5, stack.params.support_angle_deg);
    st.bind(6, static_cast<std::int64_t>(stack.images.rows()));
    st.bind(7, static_cast<std::int64_t>(stack.images.cols()));
    st.bind_blob(8, images);
    st.run();
}

// ---- validation
// -----------------------------------------------------------------------------

/// Checks a stack against the number of oriented points; `where` prefixes the
/// message.
void validate_stack(const StackRecord& stack, Eigen::Index points,
                    const std::string& where) {
    try {
        validate(stack.params);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", where, e.what()));
    }
    const Eigen::Index w = stack.params.image_width_bins;
    if (stack.images.rows() != points)
        throw InputError(fmt::format(
            "{} ({}) has {} rows, expected {} (one image per oriented point)",
            where, params_key(stack.params), stack.images.rows(), points));
    if (stack.images.cols() != w * w)
        throw InputError(fmt::format(
            "{} ({}) has {} columns, expected {} (image_width_bins^2)", where,
            params_key(stack.params), stack.images.cols(), w * w));
}

/// The triangle mesh stored in a row of `table` (mesh, detail_mesh), read
/// as the columns (vertex_count, face_count, vertices, faces).
/// \throws DatabaseError naming the file, model and table when a blob's size
///         is wrong or OpenMesh cannot rebuild the mesh
Mesh read_mesh_row(const Connection& conn, const Statement& st,
                   std::string_view table, std::string_view name,
                   std::string_view what) {
    const auto nv = static_cast<std::size_t>(st.column_int64(0));
    const auto nf = static_cast<std::size_t>(st.column_int64(1));
    const void* vb =
        st.column_blob(2, nv * 3 * sizeof(double),
                       fmt::format("model '{}': {}.vertices", name, table));
    const void* fb =
        st.column_blob(3, nf * 3 * sizeof(std::int32_t),
                       fmt::format("model '{}': {}.faces", name, table));
    Points3 V(static_cast<Eigen::Index>(nv), 3);
    Faces3 F(static_cast<Eigen::Index>(nf), 3);
    from_le_bytes(vb, nv * 3, V.data());
    from_le_bytes(fb, nf * 3, F.data());
    try {
        return mesh_from_arrays(V, F);
    } catch (const InputError& e) {
        throw DatabaseError(
            fmt::format("{}: model '{}': the stored {} is "
                        "invalid: {}",
                        conn.file, name, what, e.what()));
    }
}

/// Writes one row of `table` (mesh, detail_mesh) for model `id`.
void insert_mesh_row(const Connection& conn, std::string_view table,
                     std::int64_t id, const Points3& V, const Faces3& F,
                     const LeBytes& vertex_bytes, const LeBytes& face_bytes,
                     std::string_view context) {
    Statement st(conn,
                 fmt::format("INSERT INTO {} (model_id, vertex_count, "
                             "face_count, vertices, faces) "
                             "VALUES (?, ?, ?, ?, ?)",
                             table),
                 context);
    st.bind(1, id);
    st.bind(2, static_cast<std::int64_t>(V.rows()));
    st.bind(3, static_cast<std::int64_t>(F.rows()));
    st.bind_blob(4, vertex_bytes);
    st.bind_blob(5, face_bytes);
    st.run();
}

/// check()'s blob sizes of a mesh row against its counts.
void check_mesh_blobs(std::vector<std::string>& problems,
                      const std::string& name, std::string_view table,
                      std::int64_t nv, std::int64_t nf, std::int64_t v_bytes,
                      std::int64_t f_bytes) {
    if (v_bytes != 24 * nv)
        problems.push_back(
            fmt::format("model '{}': {}.vertices has {} bytes, expected {} "
                        "(vertex_count {} x 3 x 8)",
                        name, table, v_bytes, 24 * nv, nv));
    if (f_bytes != 12 * nf)
        problems.push_back(
            fmt::format("model '{}': {}.faces has {} bytes, expected {} "
                        "(face_count {} x 3 x 4)",
                        name, table, f_bytes, 12 * nf, nf));
}

void validate_record(const ModelRecord& r) {
    const ModelInfo& i = r.info;
    if (i.name.empty()) throw InputError("ModelInfo.name must not be empty");
    const std::string model = fmt::format("model '{}'", i.name);
    if (i.source_kind != "cad" && i.source_kind != "scans")
        throw InputError(fmt::format(
            "{}: source_kind must be 'cad' or 'scans', got '{}'", model,
            i.source_kind));
    if ((i.source_kind == "scans") != !i.scans.empty())
        throw InputError(fmt::format(
            "{}: source_kind '{}' with {} source scans (a captured model lists "
            "its scans, a CAD model none)",
            model, i.source_kind, i.scans.size()));
    for (const SourceScan& sc : i.scans) {
        if (sc.path.empty() || sc.sha256.size() != 64)
            throw InputError(fmt::format(
                "{}: a source scan needs a path and a 64-digit SHA-256 (got "
                "'{}', '{}')",
                model, sc.path, sc.sha256));
        const Eigen::Matrix3d R = sc.scan_to_model.topLeftCorner<3, 3>();
        if (!sc.scan_to_model.allFinite() ||
            (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
            R.determinant() < 0 ||
            (sc.scan_to_model.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
            throw InputError(fmt::format(
                "{}: the pose of source scan '{}' is not a finite rigid "
                "transform (orthonormal rotation, last row 0 0 0 1)",
                model, sc.path));
    }
    const std::pair<const char*, double> reals[] = {
        {"metres_per_unit", i.metres_per_unit},
        {"resolution_m", i.resolution_m},
        {"target_edge_m", i.target_edge_m},
        {"bbox.min.x", i.bbox.min.x()},
        {"bbox.min.y", i.bbox.min.y()},
        {"bbox.min.z", i.bbox.min.z()},
        {"bbox.max.x", i.bbox.max.x()},
        {"bbox.max.y", i.bbox.max.y()},
        {"bbox.max.z", i.bbox.max.z()},
        {"diameter_m", i.diameter_m},
        {"surface_area_sq_m", i.surface_area_sq_m},
        {"hausdorff_m", i.hausdorff_m}};
    for (const auto& [field, value] : reals)
        if (!std::isfinite(value))
            throw InputError(
                fmt::format("{}: ModelInfo.{} must be finite, got {}", model,
                            field, value));
    const auto n_vertices = static_cast<Eigen::Index>(r.mesh.n_vertices());
    if (n_vertices == 0)
        throw InputError(fmt::format("{}: the mesh has no vertices", model));
    if (r.points.points.rows() != n_vertices)
        throw InputError(
            fmt::format("{}: OrientedPoints has {} points but the mesh has {} "
                        "vertices (one oriented point "
                        "per mesh vertex, same order)",
                        model, r.points.points.rows(), n_vertices));
    if (r.points.normals.rows() != r.points.points.rows())
        throw InputError(fmt::format(
            "{}: OrientedPoints has {} points but {} normals", model,
            r.points.points.rows(), r.points.normals.rows()));
    if (r.detail.n_vertices() != 0 || r.detail.n_faces() != 0) {
        if (r.detail.n_vertices() < 3 || r.detail.n_faces() < 1)
            throw InputError(fmt::format(
                "{}: the detailed surface has {} vertices and {} faces (at "
                "least 3 and 1, or none)",
                model, r.detail.n_vertices(), r.detail.n_faces()));
        if (!mesh_vertices(r.detail).allFinite())
            throw InputError(fmt::format(
                "{}: a detailed surface vertex is not finite", model));
    }
    if (r.stacks.empty())
        throw InputError(
            fmt::format("{}: no spin stack (at least one is required)", model));
    for (std::size_t k = 0; k < r.stacks.size(); ++k) {
        validate_stack(r.stacks[k], n_vertices,
                       fmt::format("{}: stack {}", model, k));
        for (std::size_t j = 0; j < k; ++j)
            if (params_key(r.stacks[j].params) ==
                params_key(r.stacks[k].params))
                throw InputError(fmt::format(
                    "{}: stacks {} and {} have the same parameters ({})", model,
                    j, k, params_key(r.stacks[k].params)));
    }
}

}  // namespace

// ---- ModelDatabase
// --------------------------------------------------------------------------

struct ModelDatabase::Impl {
    std::filesystem::path path;
    Connection conn;
    bool read_only = false;
    int schema_version = 0;
    int schema_version_found = 0;

    /// Throws DatabaseError if the connection is read-only.
    void require_writable(std::string_view what) const {
        if (read_only)
            throw DatabaseError(fmt::format("{}: opened read-only; cannot {}",
                                            conn.file, what));
    }
};

ModelDatabase::ModelDatabase(const std::filesystem::path& path,
                             const OpenOptions& options)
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
        if (options.read_only)
            throw DatabaseError(
                conn.file +
                ": does not exist (cannot open a missing database "
                "read-only)");
        if (!options.create)
            throw DatabaseError(
                conn.file + ": does not exist (OpenOptions.create is false)");
    } else if (std::filesystem::is_directory(status)) {
        throw DatabaseError(conn.file +
                            ": is a directory, not a model database file");
    }

    const int flags =
        options.read_only
            ? SQLITE_OPEN_READONLY
            : SQLITE_OPEN_READWRITE | (options.create ? SQLITE_OPEN_CREATE : 0);
    const int rc = sqlite3_open_v2(conn.file.c_str(), &conn.db, flags, nullptr);
    if (rc != SQLITE_OK) conn.fail("cannot open", rc);
    sqlite3_extended_result_codes(conn.db, 1);
    sqlite3_busy_timeout(conn.db, conn.busy_timeout_ms);

    // Classify before changing anything, so a foreign file is left untouched.
    const FileState state = read_state(conn);
    classify(conn, state, kModelSchema);

    conn.exec("PRAGMA foreign_keys = ON", "enabling foreign keys");
    if (query_int(conn, "PRAGMA foreign_keys", "reading PRAGMA foreign_keys") !=
        1)
        throw DatabaseError(conn.file +
                            ": SQLite refused PRAGMA foreign_keys = ON (built "
                            "without foreign-key support?)");
    if (options.read_only) {
        if (state.user_version < kSchemaVersion)
            throw DatabaseError(fmt::format(
                "{}: schema version {} is older than this build "
                "({}) and the database was opened "
                "read-only; open it once read-write to migrate it "
                "(artisan db migrate --db {})",
                conn.file, state.user_version, kSchemaVersion, conn.file));
        m.schema_version = static_cast<int>(state.user_version);
        m.schema_version_found = m.schema_version;
        return;
    }
    enable_wal(conn);
    m.schema_version_found = static_cast<int>(state.user_version);
    if (state.user_version < kSchemaVersion) migrate(conn, kModelSchema);
    m.schema_version = kSchemaVersion;
}

ModelDatabase::~ModelDatabase() = default;
ModelDatabase::ModelDatabase(ModelDatabase&&) noexcept = default;
ModelDatabase& ModelDatabase::operator=(ModelDatabase&&) noexcept = default;

const std::filesystem::path& ModelDatabase::path() const { return impl_->path; }

int ModelDatabase::schema_version() const { return impl_->schema_version; }

int ModelDatabase::schema_version_found() const {
    return impl_->schema_version_found;
}

std::vector<ModelInfo> ModelDatabase::list() const {
    const Connection& conn = impl_->conn;
    Transaction tx(conn, Transaction::Kind::read, "listing models");
    std::unordered_map<std::int64_t, std::vector<std::string>> keys;
    {
        Statement st(
            conn,
            "SELECT model_id, params_key FROM spin_stack ORDER BY model_id, id",
            "listing stacks");
        while (st.step()) keys[st.column_int64(0)].push_back(st.column_text(1));
    }
    auto scans = read_source_scans(conn, std::nullopt);
    std::vector<ModelInfo> models;
    {
        Statement st(
            conn,
            fmt::format("SELECT {} FROM model ORDER BY name", kModelColumns),
            "listing models");
        while (st.step()) {
            models.push_back(read_info(st));
            if (auto it = keys.find(models.back().id); it != keys.end())
                models.back().stack_keys = std::move(it->second);
            if (auto it = scans.find(models.back().id); it != scans.end())
                models.back().scans = std::move(it->second);
        }
    }
    tx.commit();
    return models;
}

std::optional<ModelInfo> ModelDatabase::find(std::string_view name) const {
    const Connection& conn = impl_->conn;
    Transaction tx(conn, Transaction::Kind::read,
                   fmt::format("looking up model '{}'", name));
    auto info = find_info(conn, name);
    tx.commit();
    return info;
}

ModelRecord ModelDatabase::load(std::string_view name, bool with_stacks) const {
    const Connection& conn = impl_->conn;
    const std::string context = fmt::format("loading model '{}'", name);
    Transaction tx(conn, Transaction::Kind::read,
                   context);  // one consistent snapshot
    ModelRecord r;
    auto info = find_info(conn, name);
    if (!info)
        throw InputError(
            fmt::format("model '{}' is not in {}", name, conn.file));
    r.info = std::move(*info);
    const std::int64_t id = r.info.id;
    {
        Statement st(conn,
                     "SELECT vertex_count, face_count, vertices, faces FROM "
                     "mesh WHERE model_id = ?",
                     context);
        st.bind(1, id);
        if (!st.step())
            throw DatabaseError(fmt::format(
                "{}: model '{}' has no mesh row (run check)", conn.file, name));
        r.mesh = read_mesh_row(conn, st, "mesh", name, "mesh");
    }
    {
        Statement st(conn,
                     "SELECT point_count, points, normals FROM oriented_points "
                     "WHERE model_id = ?",
                     context);
        st.bind(1, id);
        if (!st.step())
            throw DatabaseError(fmt::format(
                "{}: model '{}' has no oriented_points row (run check)",
                conn.file, name));
        const auto n = static_cast<std::size_t>(st.column_int64(0));
        const void* pb = st.column_blob(
            1, n * 3 * sizeof(double),
            fmt::format("model '{}': oriented_points.points", name));
        const void* nb = st.column_blob(
            2, n * 3 * sizeof(double),
            fmt::format("model '{}': oriented_points.normals", name));
        r.points.points.resize(static_cast<Eigen::Index>(n), 3);
        r.points.normals.resize(static_cast<Eigen::Index>(n), 3);
        from_le_bytes(pb, n * 3, r.points.points.data());
        from_le_bytes(nb, n * 3, r.points.normals.data());
    }
    {
        Statement st(conn,
                     "SELECT vertex_count, face_count, vertices, faces FROM "
                     "detail_mesh WHERE model_id = ?",
                     context);
        st.bind(1, id);
        if (st.step())
            r.detail = read_mesh_row(conn, st, "detail_mesh", name,
                                     "detailed surface");
    }
    if (with_stacks) {
        Statement st(
            conn,
            "SELECT bin_size_m, image_width_bins, support_angle_deg, "
            "row_count, col_count, "
            "images, params_key FROM spin_stack WHERE model_id = ? ORDER BY id",
            context);
        st.bind(1, id);
        while (st.step()) {
            StackRecord s;
            s.params.bin_size_m = st.column_double(0);
            s.params.image_width_bins = static_cast<int>(st.column_int64(1));
            s.params.support_angle_deg = st.column_double(2);
            s.images = read_stack_images(
                st, 3,
                fmt::format("model '{}': stack '{}'", name, st.column_text(6)));
            r.stacks.push_back(std::move(s));
        }
    }
    tx.commit();
    return r;
}

std::optional<SpinStack> ModelDatabase::load_stack(
    std::string_view name, const SpinImageParams& params) const {
    const Connection& conn = impl_->conn;
    const std::string key = params_key(params);
    const std::string context =
        fmt::format("loading stack '{}' of model '{}'", key, name);
    Statement st(conn,
                 "SELECT s.row_count, s.col_count, s.images FROM spin_stack s "
                 "JOIN model m ON m.id = s.model_id WHERE m.name = ? AND "
                 "s.params_key = ?",
                 context);
    st.bind(1, name);
    st.bind(2, std::string_view(key));
    if (!st.step()) return std::nullopt;
    return read_stack_images(st, 0,
                             fmt::format("model '{}': stack '{}'", name, key));
}

std::int64_t ModelDatabase::insert(const ModelRecord& record,
                                   const InsertOptions& options) {
    const Connection& conn = impl_->conn;
    const ModelInfo& info = record.info;
    const std::string context = fmt::format("inserting model '{}'", info.name);
    impl_->require_writable(fmt::format("insert model '{}'", info.name));
    validate_record(record);

    // Arrays in storage order, prepared before the write lock is taken.
    const Points3 V = mesh_vertices(record.mesh);
    const Faces3 F = mesh_faces(record.mesh);
    const Eigen::Index n_points = record.points.size();
    const LeBytes vertex_bytes =
        le_bytes(V.data(), static_cast<std::size_t>(V.size()));
    const LeBytes face_bytes =
        le_bytes(F.data(), static_cast<std::size_t>(F.size()));
    const LeBytes point_bytes =
        le_bytes(record.points.points.data(),
                 static_cast<std::size_t>(record.points.points.size()));
    const LeBytes normal_bytes =
        le_bytes(record.points.normals.data(),
                 static_cast<std::size_t>(record.points.normals.size()));
    const Points3 DV = mesh_vertices(record.detail);
    const Faces3 DF = mesh_faces(record.detail);
    const LeBytes detail_vertex_bytes =
        le_bytes(DV.data(), static_cast<std::size_t>(DV.size()));
    const LeBytes detail_face_bytes =
        le_bytes(DF.data(), static_cast<std::size_t>(DF.size()));
    auto stage = [&](std::string_view name) {
        if (options.on_stage) options.on_stage(name);
    };

    Transaction tx(conn, Transaction::Kind::write, context);
    {
        Statement st(conn, "SELECT id FROM model WHERE name = ?", context);
        st.bind(1, std::string_view(info.name));
        if (st.step()) {
            if (!options.replace)
                throw InputError(fmt::format(
                    "model '{}' already exists in {} (use --replace)",
                    info.name, conn.file));
            Statement del(conn, "DELETE FROM model WHERE id = ?",
                          context + " (replacing)");
            del.bind(1, st.column_int64(0));
            del.run();  // ON DELETE CASCADE removes its mesh, points and stacks
        }
    }
    std::int64_t id = 0;
    {
        Statement st(
            conn,
            "INSERT INTO model (name, source_path, source_sha256, unit, "
            "unit_source, "
            "metres_per_unit, resolution_m, target_edge_m, bbox_min_x_m, "
            "bbox_min_y_m, "
            "bbox_min_z_m, bbox_max_x_m, bbox_max_y_m, bbox_max_z_m, "
            "diameter_m, "
            "surface_area_sq_m, hausdorff_m, vertices, faces, created_utc, "
            "report_json, source_kind) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
            "strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), ?, ?)",
            context);
        int c = 1;
        st.bind(c++, std::string_view(info.name));
        st.bind(c++, std::string_view(info.source_path));
        st.bind(c++, std::string_view(info.source_sha256));
        st.bind(c++, std::string_view(info.unit));
        st.bind(c++, std::string_view(info.unit_source));
        st.bind(c++, info.metres_per_unit);
        st.bind(c++, info.resolution_m);
        st.bind(c++, info.target_edge_m);
        for (int k = 0; k < 3; ++k) st.bind(c++, info.bbox.min[k]);
        for (int k = 0; k < 3; ++k) st.bind(c++, info.bbox.max[k]);
        st.bind(c++, info.diameter_m);
        st.bind(c++, info.surface_area_sq_m);
        st.bind(c++, info.hausdorff_m);
        st.bind(c++, static_cast<std::int64_t>(V.rows()));
        st.bind(c++, static_cast<std::int64_t>(F.rows()));
        st.bind(c++, std::string_view(info.report_json));
        st.bind(c++, std::string_view(info.source_kind));
        st.run();
        id = sqlite3_last_insert_rowid(conn.db);
    }
    for (std::size_t k = 0; k < info.scans.size(); ++k) {
        const SourceScan& sc = info.scans[k];
        const Eigen::Matrix<double, 4, 4, Eigen::RowMajor> m = sc.scan_to_model;
        Statement st(conn,
                     "INSERT INTO source_scan (model_id, ordinal, path, sha256, "
                     "roi, scan_to_model) VALUES (?, ?, ?, ?, ?, ?)",
                     context);
        st.bind(1, id);
        st.bind(2, static_cast<std::int64_t>(k));
        st.bind(3, std::string_view(sc.path));
        st.bind(4, std::string_view(sc.sha256));
        st.bind(5, std::string_view(sc.roi));
        const LeBytes pose_bytes = le_bytes(m.data(), 16);
        st.bind_blob(6, pose_bytes);
        st.run();
    }
    stage("model");
    insert_mesh_row(conn, "mesh", id, V, F, vertex_bytes, face_bytes, context);
    stage("mesh");
    {
        Statement st(conn,
                     "INSERT INTO oriented_points (model_id, point_count, "
                     "points, normals) "
                     "VALUES (?, ?, ?, ?)",
                     context);
        st.bind(1, id);
        st.bind(2, static_cast<std::int64_t>(n_points));
        st.bind_blob(3, point_bytes);
        st.bind_blob(4, normal_bytes);
        st.run();
    }
    stage("points");
    if (record.detail.n_vertices() != 0) {
        insert_mesh_row(conn, "detail_mesh", id, DV, DF, detail_vertex_bytes,
                        detail_face_bytes, context);
        stage("detail");
    }
    for (const StackRecord& s : record.stacks) {
        insert_stack(conn, id, s, false, context);
        stage("stack");
    }
    tx.commit();
    return id;
}

void ModelDatabase::put_stack(std::string_view name, const StackRecord& stack) {
    const Connection& conn = impl_->conn;
    const std::string context = fmt::format("storing stack '{}' of model '{}'",
                                            params_key(stack.params), name);
    impl_->require_writable(context);
    Transaction tx(conn, Transaction::Kind::write, context);
    std::int64_t id = 0;
    {
        Statement st(
            conn,
            "SELECT m.id, p.point_count FROM model m "
            "LEFT JOIN oriented_points p ON p.model_id = m.id WHERE m.name = ?",
            context);
        st.bind(1, name);
        if (!st.step())
            throw InputError(
                fmt::format("model '{}' is not in {}", name, conn.file));
        if (st.column_is_null(1))
            throw DatabaseError(fmt::format(
                "{}: model '{}' has no oriented_points row (run check)",
                conn.file, name));
        id = st.column_int64(0);
        validate_stack(stack, st.column_int64(1),
                       fmt::format("model '{}': new stack", name));
    }
    insert_stack(conn, id, stack, true, context);
    tx.commit();
}

bool ModelDatabase::remove(std::string_view name) {
    const Connection& conn = impl_->conn;
    const std::string context = fmt::format("removing model '{}'", name);
    impl_->require_writable(context);
    Transaction tx(conn, Transaction::Kind::write, context);
    Statement st(conn, "DELETE FROM model WHERE name = ?", context);
    st.bind(1, name);
    st.run();  // ON DELETE CASCADE removes its mesh, points, stacks and library
               // memberships
    const bool removed = sqlite3_changes(conn.db) > 0;
    tx.commit();
    return removed;
}

CheckReport ModelDatabase::check() const {
    const Connection& conn = impl_->conn;
    CheckReport report;
    Transaction tx(conn, Transaction::Kind::read, "checking");
    report.schema_version = static_cast<int>(
        query_int(conn, "PRAGMA user_version", "reading PRAGMA user_version"));
    if (report.schema_version != kSchemaVersion)
        report.problems.push_back(
            fmt::format("schema version {} (PRAGMA user_version), expected {}",
                        report.schema_version, kSchemaVersion));
    {
        Statement st(conn, "PRAGMA integrity_check", "PRAGMA integrity_check");
        while (st.step()) {
            const std::string line = st.column_text(0);
            if (line != "ok")
                report.problems.push_back("integrity_check: " + line);
        }
    }
    {
        Statement st(conn, "PRAGMA foreign_key_check",
                     "PRAGMA foreign_key_check");
        while (st.step())
            report.problems.push_back(fmt::format(
                "foreign_key_check: row {} of table {} references a missing "
                "row of {}",
                st.column_is_null(1) ? "?" : std::to_string(st.column_int64(1)),
                st.column_text(0), st.column_text(2)));
    }
    report.models =
        query_int(conn, "SELECT count(*) FROM model", "counting models");
    report.stacks =
        query_int(conn, "SELECT count(*) FROM spin_stack", "counting stacks");
    {
        static constexpr std::pair<const char*, const char*> kOwned[] = {
            {"mesh", "a mesh"},
            {"oriented_points", "oriented points"},
            {"spin_stack", "a spin stack"}};
        for (const auto& [table, what] : kOwned) {
            Statement st(
                conn,
                fmt::format(
                    "SELECT name FROM model m WHERE NOT EXISTS "
                    "(SELECT 1 FROM {} WHERE model_id = m.id) ORDER BY name",
                    table),
                "checking models");
            while (st.step())
                report.problems.push_back(
                    fmt::format("model '{}' has no {} (table {})",
                                st.column_text(0), what, table));
        }
    }
    {
        Statement st(
            conn,
            "SELECT m.name, m.source_kind, "
            "(SELECT count(*) FROM source_scan s WHERE s.model_id = m.id) "
            "FROM model m ORDER BY m.name",
            "checking model sources");
        while (st.step()) {
            const std::string kind = st.column_text(1);
            const std::int64_t n = st.column_int64(2);
            if ((kind == "scans") != (n > 0))
                report.problems.push_back(fmt::format(
                    "model '{}': source_kind '{}' but {} source_scan rows (a "
                    "captured model lists its scans, a CAD model none)",
                    st.column_text(0), kind, n));
        }
    }
    {
        Statement st(
            conn,
            "SELECT m.name, x.vertex_count, x.face_count, length(x.vertices), "
            "length(x.faces), m.vertices, m.faces FROM mesh x "
            "JOIN model m ON m.id = x.model_id ORDER BY m.name",
            "checking meshes");
        while (st.step()) {
            const std::string name = st.column_text(0);
            const std::int64_t nv = st.column_int64(1), nf = st.column_int64(2);
            check_mesh_blobs(report.problems, name, "mesh", nv, nf,
                             st.column_int64(3), st.column_int64(4));
            if (st.column_int64(5) != nv || st.column_int64(6) != nf)
                report.problems.push_back(fmt::format(
                    "model '{}': model.vertices/faces = {}/{} but the mesh has "
                    "{}/{}",
                    name, st.column_int64(5), st.column_int64(6), nv, nf));
        }
    }
    {
        Statement st(
            conn,
            "SELECT m.name, x.vertex_count, x.face_count, length(x.vertices), "
            "length(x.faces) FROM detail_mesh x "
            "JOIN model m ON m.id = x.model_id ORDER BY m.name",
            "checking detailed surfaces");
        while (st.step()) {
            check_mesh_blobs(report.problems, st.column_text(0), "detail_mesh",
                             st.column_int64(1), st.column_int64(2),
                             st.column_int64(3), st.column_int64(4));
        }
    }
    {
        // A stale index is no problem (recognition does not use it); blobs
        // that do not fit their counts are.
        Statement st(conn,
                     "SELECT params_key, n_components, row_count, col_count, length(mean), "
                     "length(basis), length(coefficients), length(entry_points), "
                     "length(member_offsets) FROM library_stack ORDER BY id",
                     "checking library indexes");
        while (st.step()) {
            const std::int64_t S = st.column_int64(1), n = st.column_int64(2),
                               D = st.column_int64(3);
            if (st.column_int64(4) != 4 * D || st.column_int64(5) != 4 * S * D ||
                st.column_int64(6) != 4 * n * S || st.column_int64(7) != 4 * n ||
                st.column_int64(8) != 8 * (n + 1))
                report.problems.push_back(fmt::format(
                    "library index '{}': a blob does not fit {} rows of {} components of {} bins",
                    st.column_text(0), n, S, D));
        }
    }
    {
        Statement st(
            conn,
            "SELECT m.name, p.point_count, length(p.points), "
            "length(p.normals), "
            "x.vertex_count FROM oriented_points p JOIN model m ON m.id = "
            "p.model_id "
            "LEFT JOIN mesh x ON x.model_id = p.model_id ORDER BY m.name",
            "checking oriented points");
        while (st.step()) {
            const std::string name = st.column_text(0);
            const std::int64_t n = st.column_int64(1);
            if (st.column_int64(2) != 24 * n || st.column_int64(3) != 24 * n)
                report.problems.push_back(fmt::format(
                    "model '{}': oriented_points.points/normals have {}/{} "
                    "bytes, expected {} "
                    "(point_count {} x 3 x 8)",
                    name, st.column_int64(2), st.column_int64(3), 24 * n, n));
            if (!st.column_is_null(4) && st.column_int64(4) != n)
                report.problems.push_back(
                    fmt::format("model '{}': {} oriented points but the mesh "
                                "has {} vertices",
                                name, n, st.column_int64(4)));
        }
    }
    {
        Statement st(
            conn,
            "SELECT m.name, s.params_key, s.bin_size_m, s.image_width_bins, "
            "s.support_angle_deg, s.row_count, s.col_count, length(s.images), "
            "p.point_count FROM spin_stack s JOIN model m ON m.id = s.model_id "
            "LEFT JOIN oriented_points p ON p.model_id = s.model_id "
            "ORDER BY m.name, s.id",
            "checking spin stacks");
        while (st.step()) {
            const std::string where = fmt::format(
                "model '{}': stack '{}'", st.column_text(0), st.column_text(1));
            SpinImageParams params;
            params.bin_size_m = st.column_double(2);
            params.image_width_bins = static_cast<int>(st.column_int64(3));
            params.support_angle_deg = st.column_double(4);
            const std::int64_t rows = st.column_int64(5),
                               cols = st.column_int64(6);
            const std::int64_t w = params.image_width_bins;
            try {
                validate(params);
                if (params_key(params) != st.column_text(1))
                    report.problems.push_back(fmt::format(
                        "{}: params_key does not match its parameters ('{}')",
                        where, params_key(params)));
            } catch (const InputError& e) {
                report.problems.push_back(
                    fmt::format("{}: {}", where, e.what()));
            }
            if (cols != w * w)
                report.problems.push_back(fmt::format(
                    "{}: {} columns, expected {} (image_width_bins^2)", where,
                    cols, w * w));
            if (st.column_int64(7) != 4 * rows * cols)
                report.problems.push_back(fmt::format(
                    "{}: images has {} bytes, expected {} ({} rows x {} cols x "
                    "4)",
                    where, st.column_int64(7), 4 * rows * cols, rows, cols));
            if (!st.column_is_null(8) && rows != st.column_int64(8))
                report.problems.push_back(fmt::format(
                    "{}: {} rows but the model has {} oriented points", where,
                    rows, st.column_int64(8)));
        }
    }
    tx.commit();
    report.ok = report.problems.empty();
    return report;
}

// ---- library index
// ---------------------------------------------------------------------------

std::int64_t ModelDatabase::library_revision() const {
    return query_int(impl_->conn, "SELECT revision FROM library_revision WHERE id = 1",
                     "reading the library revision");
}

namespace {

void validate_index(const LibraryIndexRecord& r) {
    const auto rows = r.projections.rows();
    const auto fail = [](const std::string& what) {
        throw InputError("library index: " + what);
    };
    validate(r.params);
    const Eigen::Index D = Eigen::Index(r.params.image_width_bins) * r.params.image_width_bins;
    if (r.pca.mean.size() != D || r.pca.basis.cols() != D || r.pca.basis.rows() < 1)
        fail(fmt::format("a basis of {} x {} with a mean of {} for images of {} bins",
                         r.pca.basis.rows(), r.pca.basis.cols(), r.pca.mean.size(), D));
    if (rows > 0 && r.projections.cols() != r.pca.basis.rows())
        fail("projections and basis differ in dimension");
    if (r.models.empty() || r.models.size() != r.model_rows.size())
        fail("one row count per model is needed");
    std::int64_t total = 0;
    for (auto n : r.model_rows) total += n;
    if (total != rows) fail(fmt::format("the models' rows add to {}, not {}", total, rows));
    if (Eigen::Index(r.entry_points.size()) != rows ||
        Eigen::Index(r.member_offsets.size()) != rows + 1 || r.member_offsets.front() != 0 ||
        r.member_offsets.back() != std::int64_t(r.members.size()))
        fail("entry points, member offsets and members do not fit the rows");
}

}  // namespace

void ModelDatabase::put_index(const LibraryIndexRecord& r) {
    const Connection& conn = impl_->conn;
    const std::string key = params_key(r.params);
    const std::string context = fmt::format("storing the library index '{}'", key);
    impl_->require_writable(context);
    validate_index(r);
    Transaction tx(conn, Transaction::Kind::write, context);
    const std::int64_t now = library_revision();
    if (now != r.built_at_revision)
        throw DatabaseError(fmt::format(
            "{}: the library changed while its index was built (revision {}, now {}); "
            "build it again",
            conn.file, r.built_at_revision, now));
    std::vector<std::int64_t> ids;
    for (const auto& name : r.models) {
        Statement st(conn, "SELECT id FROM model WHERE name = ?", context);
        st.bind(1, std::string_view(name));
        if (!st.step())
            throw InputError(fmt::format("library index: model '{}' is not in {}", name,
                                         conn.file));
        ids.push_back(st.column_int64(0));
    }
    {
        Statement st(conn, "DELETE FROM library_stack WHERE params_key = ?", context);
        st.bind(1, std::string_view(key));
        st.run();
    }
    const auto S = static_cast<std::size_t>(r.pca.basis.rows());
    const auto D = static_cast<std::size_t>(r.pca.basis.cols());
    const auto rows = static_cast<std::size_t>(r.projections.rows());
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basis =
        r.pca.basis;
    const LeBytes mean = le_bytes(r.pca.mean.data(), D);
    const LeBytes basis_b = le_bytes(basis.data(), S * D);
    const LeBytes coeff = le_bytes(r.projections.data(), rows * S);
    const LeBytes points = le_bytes(r.entry_points.data(), r.entry_points.size());
    const LeBytes offsets = le_bytes(r.member_offsets.data(), r.member_offsets.size());
    const LeBytes members = le_bytes(r.members.data(), r.members.size());
    LeBytes forest;
    forest.data = r.forest.data();
    forest.size = r.forest.size();
    std::int64_t stack_id = 0;
    {
        Statement st(conn,
                     "INSERT INTO library_stack (params_key, bin_size_m, image_width_bins, "
                     "support_angle_deg, n_components, row_count, col_count, created_utc, "
                     "mean, basis, coefficients, flann_index, energy, built_at_revision, "
                     "build_json, entry_points, member_offsets, member_points) VALUES "
                     "(?, ?, ?, ?, ?, ?, ?, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), ?, ?, ?, "
                     "?, ?, ?, ?, ?, ?, ?)",
                     context);
        st.bind(1, std::string_view(key));
        st.bind(2, r.params.bin_size_m);
        st.bind(3, std::int64_t(r.params.image_width_bins));
        st.bind(4, r.params.support_angle_deg);
        st.bind(5, std::int64_t(S));
        st.bind(6, std::int64_t(rows));
        st.bind(7, std::int64_t(D));
        st.bind_blob(8, mean);
        st.bind_blob(9, basis_b);
        st.bind_blob(10, coeff);
        st.bind_blob(11, forest);
        st.bind(12, r.pca.energy);
        st.bind(13, r.built_at_revision);
        st.bind(14, std::string_view(r.build_json));
        st.bind_blob(15, points);
        st.bind_blob(16, offsets);
        st.bind_blob(17, members);
        st.run();
        stack_id = sqlite3_last_insert_rowid(conn.db);
    }
    std::int64_t first = 0;
    for (std::size_t k = 0; k < ids.size(); ++k) {
        Statement st(conn,
                     "INSERT INTO library_stack_member (library_stack_id, model_id, first_row, "
                     "row_count) VALUES (?, ?, ?, ?)",
                     context);
        st.bind(1, stack_id);
        st.bind(2, ids[k]);
        st.bind(3, first);
        st.bind(4, r.model_rows[k]);
        st.run();
        first += r.model_rows[k];
    }
    tx.commit();
}

std::optional<LibraryIndexRecord> ModelDatabase::load_index(
    const std::optional<SpinImageParams>& params, bool* stale) const {
    const Connection& conn = impl_->conn;
    const std::string context = "loading the library index";
    Transaction tx(conn, Transaction::Kind::read, context);
    Statement st(conn,
                 "SELECT id, bin_size_m, image_width_bins, support_angle_deg, n_components, "
                 "row_count, col_count, created_utc, mean, basis, coefficients, flann_index, "
                 "energy, built_at_revision, build_json, entry_points, member_offsets, "
                 "member_points, params_key FROM library_stack "
                 "WHERE (?1 IS NULL OR params_key = ?1) ORDER BY id LIMIT 1",
                 context);
    if (params) st.bind(1, std::string_view(params_key(*params)));
    if (!st.step()) return std::nullopt;
    LibraryIndexRecord r;
    const std::int64_t id = st.column_int64(0);
    r.params.bin_size_m = st.column_double(1);
    r.params.image_width_bins = int(st.column_int64(2));
    r.params.support_angle_deg = st.column_double(3);
    const auto S = std::size_t(st.column_int64(4)), rows = std::size_t(st.column_int64(5)),
               D = std::size_t(st.column_int64(6));
    const std::string what = "library index '" + st.column_text(18) + "'";
    r.created_utc = st.column_text(7);
    r.pca.mean.resize(Eigen::Index(D));
    from_le_bytes(st.column_blob(8, D * 4, what + " mean"), D, r.pca.mean.data());
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basis(
        static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(D));
    from_le_bytes(st.column_blob(9, S * D * 4, what + " basis"), S * D, basis.data());
    r.pca.basis = basis;
    r.projections.resize(Eigen::Index(rows), Eigen::Index(S));
    from_le_bytes(st.column_blob(10, rows * S * 4, what + " coefficients"), rows * S,
                  r.projections.data());
    if (!st.column_is_null(11)) {
        const auto [data, n] = st.column_blob_any(11);
        const auto* b = static_cast<const std::uint8_t*>(data);
        r.forest.assign(b, b + n);
    }
    r.pca.energy = st.column_double(12);
    r.built_at_revision = st.column_int64(13);
    r.build_json = st.column_text(14);
    r.entry_points.resize(rows);
    from_le_bytes(st.column_blob(15, rows * 4, what + " entry points"), rows,
                  r.entry_points.data());
    r.member_offsets.resize(rows + 1);
    from_le_bytes(st.column_blob(16, (rows + 1) * 8, what + " member offsets"), rows + 1,
                  r.member_offsets.data());
    for (std::size_t i = 0; i < rows; ++i)
        if (r.member_offsets[i + 1] <= r.member_offsets[i] || r.member_offsets[0] != 0)
            throw DatabaseError(fmt::format("{}: {} member offsets do not increase (run check)",
                                            conn.file, what));
    const auto members = std::size_t(r.member_offsets.back());
    r.members.resize(members);
    from_le_bytes(st.column_blob(17, members * 4, what + " members"), members,
                  r.members.data());
    Statement ms(conn,
                 "SELECT m.name, s.row_count FROM library_stack_member s JOIN model m ON "
                 "m.id = s.model_id WHERE s.library_stack_id = ? ORDER BY s.first_row",
                 context);
    ms.bind(1, id);
    while (ms.step()) {
        r.models.push_back(ms.column_text(0));
        r.model_rows.push_back(ms.column_int64(1));
    }
    const bool is_stale_now = r.built_at_revision != library_revision();
    // A stale index may have lost a removed model's members: only a current
    // one must fit together.
    if (!is_stale_now) {
        try {
            validate_index(r);
        } catch (const InputError& e) {
            throw DatabaseError(fmt::format("{}: {} (run check)", conn.file, e.what()));
        }
    }
    const bool is_stale = r.built_at_revision != library_revision();
    if (stale) *stale = is_stale;
    tx.commit();
    return r;
}

std::vector<IndexSummary> ModelDatabase::list_indexes() const {
    const Connection& conn = impl_->conn;
    Transaction tx(conn, Transaction::Kind::read, "listing the library indexes");
    const std::int64_t now = library_revision();
    Statement st(conn,
                 "SELECT params_key, row_count, n_components, col_count, energy, "
                 "built_at_revision, created_utc, length(mean) + length(basis) + "
                 "length(coefficients) + ifnull(length(flann_index), 0) + length(entry_points) "
                 "+ length(member_offsets) + length(member_points), (SELECT count(*) FROM "
                 "library_stack_member m WHERE m.library_stack_id = library_stack.id) "
                 "FROM library_stack ORDER BY id",
                 "listing the library indexes");
    std::vector<IndexSummary> out;
    while (st.step()) {
        IndexSummary s;
        s.params_key = st.column_text(0);
        s.rows = st.column_int64(1);
        s.dims = int(st.column_int64(2));
        s.bins = int(st.column_int64(3));
        s.energy = st.column_double(4);
        s.built_at_revision = st.column_int64(5);
        s.stale = s.built_at_revision != now;
        s.created_utc = st.column_text(6);
        s.bytes = st.column_int64(7);
        s.models = st.column_int64(8);
        out.push_back(std::move(s));
    }
    tx.commit();
    return out;
}

int ModelDatabase::drop_all_indexes() {
    const Connection& conn = impl_->conn;
    const std::string context = "removing the library indexes";
    impl_->require_writable(context);
    Transaction tx(conn, Transaction::Kind::write, context);
    Statement st(conn, "DELETE FROM library_stack", context);
    st.run();
    const int removed = sqlite3_changes(conn.db);
    tx.commit();
    return removed;
}

bool ModelDatabase::drop_index(const SpinImageParams& params) {
    const Connection& conn = impl_->conn;
    const std::string context = "removing the library index";
    impl_->require_writable(context);
    Transaction tx(conn, Transaction::Kind::write, context);
    Statement st(conn, "DELETE FROM library_stack WHERE params_key = ?", context);
    st.bind(1, std::string_view(params_key(params)));
    st.run();
    const bool removed = sqlite3_changes(conn.db) > 0;
    tx.commit();
    return removed;
}

// ---- near-symmetries
// ---------------------------------------------------------------------------

void ModelDatabase::put_near_symmetries(std::string_view name, std::string_view key,
                                        std::string_view json) {
    const Connection& conn = impl_->conn;
    const std::string context = fmt::format("storing the near-symmetries of '{}'", name);
    impl_->require_writable(context);
    Transaction tx(conn, Transaction::Kind::write, context);
    Statement st(conn,
                 "INSERT INTO near_symmetry (model_id, params_key, symmetries) SELECT id, ?, ? "
                 "FROM model WHERE name = ? ON CONFLICT (model_id, params_key) DO UPDATE SET "
                 "symmetries = excluded.symmetries",
                 context);
    st.bind(1, key);
    st.bind(2, json);
    st.bind(3, name);
    st.run();
    if (sqlite3_changes(conn.db) == 0)
        throw InputError(fmt::format("model '{}' is not in {}", name, conn.file));
    tx.commit();
}

std::optional<std::string> ModelDatabase::load_near_symmetries(std::string_view name,
                                                               std::string_view key) const {
    const Connection& conn = impl_->conn;
    Statement st(conn,
                 "SELECT s.symmetries FROM near_symmetry s JOIN model m ON m.id = s.model_id "
                 "WHERE m.name = ? AND s.params_key = ?",
                 fmt::format("loading the near-symmetries of '{}'", name));
    st.bind(1, name);
    st.bind(2, key);
    if (!st.step()) return std::nullopt;
    return st.column_text(0);
}

}  // namespace artisan::modeldb
