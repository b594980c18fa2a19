#pragma once
/// \file
/// The SQLite model database: one file holding each model's metadata, remeshed
/// mesh, oriented points and spin stacks (several parameter sets per model).
/// SQLite's types never appear here. Schema: modeldb/schema/*.sql, documented
/// in docs/modules/modeldb.md.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "artisan/core/types.h"
#include "artisan/mesh/mesh.h"
#include "artisan/mesh/oriented_points.h"
#include "artisan/spin/spin_image_params.h"
#include "artisan/spin/spin_pca.h"

namespace artisan::modeldb {

/// Schema version this build writes and reads (PRAGMA user_version).
inline constexpr int kSchemaVersion = 4;

/// One scan a captured model was made from (a row of table source_scan).
struct SourceScan {
    std::string path;    ///< absolute path of the scan file
    std::string sha256;  ///< SHA-256 of its bytes, lowercase hex
    std::string roi;     ///< "x0,y0,x1,y1" pixels, or empty = the whole scan
    /// Maps the scan's points (its own frame, m) into the model's frame.
    Eigen::Matrix4d scan_to_model = Eigen::Matrix4d::Identity();
};

/// Metadata of one model (one row of table `model`).
struct ModelInfo {
    std::int64_t id = 0;        ///< row id (assigned by insert)
    std::string name;           ///< unique model name
    /// "cad" (imported from source_path) or "scans" (captured from `scans`;
    /// source_path and source_sha256 are then the first scan's).
    std::string source_kind = "cad";
    std::string source_path;    ///< absolute path of the imported file
    std::string source_sha256;  ///< SHA-256 of the file's bytes, lowercase hex
    std::string unit;           ///< unit of the source file ("mm", ...)
    std::string
        unit_source;  ///< "file" (declared by the file) or "option" (--unit)
    double metres_per_unit = 1.0;  ///< scale applied on import
    double resolution_m = 0;  ///< mesh resolution (median edge) after remeshing
    double target_edge_m = 0;      ///< remeshing target edge length
    Box3 bbox;                     ///< bounding box, m
    double diameter_m = 0;         ///< largest vertex distance, m
    double surface_area_sq_m = 0;  ///< area, m^2
    double hausdorff_m =
        0;  ///< approx. Hausdorff distance remeshed <-> original, m
    std::int64_t vertices = 0;  ///< vertices of the remeshed mesh
    std::int64_t faces = 0;     ///< faces of the remeshed mesh
    std::string created_utc;    ///< ISO 8601 UTC creation time, set by insert
    std::string
        report_json;  ///< import/clean/remesh report as JSON text (free form)
    std::vector<std::string>
        stack_keys;  ///< params_key() of each stored stack (filled on read)
    /// Vertices and faces of the stored detailed surface (table
    /// detail_mesh; filled on read, 0 = none). insert() ignores them.
    std::int64_t detail_vertices = 0;
    std::int64_t detail_faces = 0;
    /// The scans of a captured model, in order (source_kind "scans"); empty
    /// for a CAD model.
    std::vector<SourceScan> scans;
};

/// One spin stack of a model.
struct StackRecord {
    SpinImageParams params;  ///< resolved parameters (bin_size_m > 0)
    SpinStack images;        ///< #points by w*w float32
};

/// Everything stored for one model.
struct ModelRecord {
    ModelInfo info;
    Mesh mesh;              ///< the remeshed mesh (vertex order = point order)
    OrientedPoints points;  ///< one oriented point per mesh vertex
    std::vector<StackRecord> stacks;  ///< at least one
    /// The detailed surface the model was remeshed from (the imported,
    /// cleaned CAD mesh, m: its exact shape); empty = none stored (e.g. a
    /// model written by schema version 1). Stored for what needs the exact
    /// shape; `artisan recognize` does not read it (docs/modules/modeldb.md).
    Mesh detail;
};

/// A stored library index (table library_stack and its members; see
/// match/library_index.h): everything an artisan::LibraryIndex is made from.
struct LibraryIndexRecord {
    SpinImageParams params;  ///< the shared parameters of every model's images
    SpinPca pca;             ///< mean, basis and energy (variances are not stored)
    Projections projections;             ///< #rows x S
    std::vector<std::string> models;     ///< model names, in index order
    std::vector<std::int64_t> model_rows;  ///< rows of each model (contiguous, in order)
    std::vector<int> entry_points;         ///< per row, the model point it is
    std::vector<std::int64_t> member_offsets;  ///< #rows + 1
    std::vector<int> members;                  ///< the points each row stands for
    std::vector<std::uint8_t> forest;          ///< LibraryIndex::serialize_forest()
    std::string build_json = "{}";  ///< build parameters and report (free form JSON)
    std::int64_t built_at_revision = -1;  ///< ModelDatabase::library_revision() it was built from
    std::string created_utc;              ///< set by put_index
};

/// What list_indexes() tells about each stored index.
struct IndexSummary {
    std::string params_key;
    std::int64_t rows = 0;       ///< stored images (representatives)
    int dims = 0;                ///< S
    int bins = 0;                ///< D
    double energy = 0;
    std::int64_t models = 0;
    std::int64_t built_at_revision = -1;
    bool stale = true;           ///< the library changed since it was built
    std::int64_t bytes = 0;      ///< of its blobs
    std::string created_utc;
};

/// Options of ModelDatabase::insert().
struct InsertOptions {
    bool replace =
        false;  ///< replace a model of the same name instead of failing
    /// Called inside the transaction after each stage ("model", "mesh",
    /// "points", "stack") is written, before commit. If it throws, the
    /// transaction is rolled back and the exception propagates: the database is
    /// left exactly as before. Used for progress and by tests.
    std::function<void(std::string_view stage)> on_stage;
};

/// Result of ModelDatabase::check().
struct CheckReport {
    bool ok = true;           ///< no problem found
    int schema_version = 0;   ///< PRAGMA user_version
    std::int64_t models = 0;  ///< number of models
    std::int64_t stacks = 0;  ///< number of stacks
    std::vector<std::string>
        problems;  ///< integrity_check / foreign_key_check / blob-size findings
};

/// How to open a database.
struct OpenOptions {
    bool create =
        true;  ///< create (and initialise) the file if it does not exist
    bool read_only = false;  ///< open read-only (no migration, no writes)
    int busy_timeout_ms =
        60000;  ///< wait this long for another writer before DatabaseError
};

/// A connection to one model database file. Not thread-safe; open one per
/// thread or process. Several processes may write the same file at once:
/// writers queue on SQLite's lock (WAL mode, busy timeout, BEGIN IMMEDIATE with
/// retries), and every insert is one transaction.
class ModelDatabase {
public:
    /// Opens (and creates/migrates) `path`.
    /// \throws DatabaseError naming the file if it is not an SQLite file, not
    /// an artisan
    ///         database, has a schema newer than kSchemaVersion, or cannot be
    ///         opened
    explicit ModelDatabase(const std::filesystem::path& path,
                           const OpenOptions& options = {});
    ~ModelDatabase();
    ModelDatabase(ModelDatabase&&) noexcept;
    ModelDatabase& operator=(ModelDatabase&&) noexcept;

    const std::filesystem::path& path() const;
    int schema_version() const;
    /// The schema version the file had when it was opened (lower than
    /// schema_version() when opening it migrated it; 0 for a new file).
    int schema_version_found() const;

    /// All models, ordered by name.
    std::vector<ModelInfo> list() const;
    /// Metadata of `name`, or nullopt.
    std::optional<ModelInfo> find(std::string_view name) const;
    /// Everything stored for `name` (without its spin stacks when
    /// `with_stacks` is false). \throws InputError if there is no such model.
    ModelRecord load(std::string_view name, bool with_stacks = true) const;
    /// The stack of `name` stored under params_key(params), or nullopt.
    std::optional<SpinStack> load_stack(std::string_view name,
                                        const SpinImageParams& params) const;

    /// Inserts a whole model in one transaction; returns its id.
    /// \throws InputError if the name exists and !options.replace, or the
    /// record is inconsistent
    ///         (points/mesh vertex counts differ, a stack's rows or columns do
    ///         not fit)
    /// \throws DatabaseError on SQLite failure (nothing is written)
    std::int64_t insert(const ModelRecord& record,
                        const InsertOptions& options = {});
    /// Adds (or replaces) one stack of an existing model.
    void put_stack(std::string_view name, const StackRecord& stack);
    /// Removes `name` and everything it owns; false if there was no such model.
    bool remove(std::string_view name);
    /// PRAGMA integrity_check, foreign_key_check and consistency of blob sizes
    /// with counts.
    CheckReport check() const;

    /// The library's revision: raised by every change to any model.
    std::int64_t library_revision() const;
    /// Stores a library index, replacing one with the same parameters, in one
    /// transaction. \throws InputError if the record is inconsistent or names
    /// a model not in the database; DatabaseError if the library's revision
    /// is no longer record.built_at_revision (a model changed meanwhile)
    void put_index(const LibraryIndexRecord& record);
    /// The stored index of `params` (any stored one when `params` is unset),
    /// or nullopt. `stale` gets whether the library changed since it was
    /// built (the record is then not to be used). \throws DatabaseError
    /// naming the file when a blob does not fit the counts
    std::optional<LibraryIndexRecord> load_index(const std::optional<SpinImageParams>& params,
                                                 bool* stale = nullptr) const;
    std::vector<IndexSummary> list_indexes() const;
    /// Removes the index of `params`; false if there was none.
    bool drop_index(const SpinImageParams& params);
    /// Removes every stored index (a damaged one too); returns how many.
    int drop_all_indexes();

    /// Stores the near-symmetries of `name` (JSON text, written and read by
    /// the recognizer's caller) found with the parameters `key` names
    /// (artisan::near_symmetry_key()), replacing earlier ones.
    /// \throws InputError if there is no such model
    void put_near_symmetries(std::string_view name, std::string_view key,
                             std::string_view json);
    /// The JSON text stored for `name` under `key`, or nullopt.
    std::optional<std::string> load_near_symmetries(std::string_view name,
                                                    std::string_view key) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// SHA-256 of a file's bytes as lowercase hex. \throws FormatError naming the
/// file.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace artisan::modeldb
