-- artisan model database, migration 001: schema version 0 (empty file) -> 1.
--
-- Run by ModelDatabase inside the BEGIN IMMEDIATE transaction that also sets
-- PRAGMA user_version = 1 and PRAGMA application_id = 0x41525449 ('ARTI').
-- Do not put BEGIN/COMMIT or PRAGMAs here. Never edit a released migration:
-- add 002_<topic>.sql, list it in modeldb/CMakeLists.txt and bump kSchemaVersion.
-- Every column (with its unit) is documented in docs/modules/modeldb.md.
--
-- Conventions: lengths in metres (_m), areas in m^2 (_sq_m), angles in degrees
-- (_deg); times are ISO 8601 UTC text; arrays are little-endian BLOBs whose
-- byte length is fixed by the row's counts (enforced by CHECK constraints).

-- One row per model: metadata of the imported and remeshed CAD model.
CREATE TABLE model (
    id                INTEGER PRIMARY KEY AUTOINCREMENT,  -- never reused
    name              TEXT    NOT NULL UNIQUE CHECK (length(name) > 0),
    source_path       TEXT    NOT NULL,
    source_sha256     TEXT    NOT NULL,
    unit              TEXT    NOT NULL,
    unit_source       TEXT    NOT NULL,
    metres_per_unit   REAL    NOT NULL,
    resolution_m      REAL    NOT NULL,
    target_edge_m     REAL    NOT NULL,
    bbox_min_x_m      REAL    NOT NULL,
    bbox_min_y_m      REAL    NOT NULL,
    bbox_min_z_m      REAL    NOT NULL,
    bbox_max_x_m      REAL    NOT NULL,
    bbox_max_y_m      REAL    NOT NULL,
    bbox_max_z_m      REAL    NOT NULL,
    diameter_m        REAL    NOT NULL,
    surface_area_sq_m REAL    NOT NULL,
    hausdorff_m       REAL    NOT NULL,
    vertices          INTEGER NOT NULL CHECK (vertices >= 0),
    faces             INTEGER NOT NULL CHECK (faces >= 0),
    created_utc       TEXT    NOT NULL,
    report_json       TEXT    NOT NULL
) STRICT;

-- The remeshed triangle mesh of a model (exactly one per model).
CREATE TABLE mesh (
    model_id     INTEGER PRIMARY KEY REFERENCES model (id) ON DELETE CASCADE,
    vertex_count INTEGER NOT NULL CHECK (vertex_count >= 0),
    face_count   INTEGER NOT NULL CHECK (face_count >= 0),
    vertices     BLOB    NOT NULL,  -- float64 LE, vertex_count x 3 row-major, m
    faces        BLOB    NOT NULL,  -- int32 LE, face_count x 3 row-major, 0-based
    CHECK (length(vertices) = 24 * vertex_count),
    CHECK (length(faces) = 12 * face_count)
) STRICT;

-- The oriented points of a model: one per mesh vertex, same order.
CREATE TABLE oriented_points (
    model_id    INTEGER PRIMARY KEY REFERENCES model (id) ON DELETE CASCADE,
    point_count INTEGER NOT NULL CHECK (point_count >= 0),
    points      BLOB    NOT NULL,  -- float64 LE, point_count x 3 row-major, m
    normals     BLOB    NOT NULL,  -- float64 LE, point_count x 3 row-major, unit
    CHECK (length(points) = 24 * point_count),
    CHECK (length(normals) = 24 * point_count)
) STRICT;

-- Spin stacks of a model, one per resolved parameter set.
CREATE TABLE spin_stack (
    id                INTEGER PRIMARY KEY,
    model_id          INTEGER NOT NULL REFERENCES model (id) ON DELETE CASCADE,
    params_key        TEXT    NOT NULL,  -- artisan::params_key(params)
    bin_size_m        REAL    NOT NULL CHECK (bin_size_m > 0),
    image_width_bins  INTEGER NOT NULL CHECK (image_width_bins BETWEEN 2 AND 256),
    support_angle_deg REAL    NOT NULL
        CHECK (support_angle_deg > 0 AND support_angle_deg <= 180),
    row_count         INTEGER NOT NULL CHECK (row_count >= 0),
    col_count         INTEGER NOT NULL,
    images            BLOB    NOT NULL,  -- float32 LE, row_count x col_count row-major
    created_utc       TEXT    NOT NULL,
    UNIQUE (model_id, params_key),
    CHECK (col_count = image_width_bins * image_width_bins),
    CHECK (length(images) = 4 * row_count * col_count)
) STRICT;

-- Reserved (written by a later issue; empty in schema version 1): one
-- PCA-compressed stack combining the spin stacks of many models that share
-- one parameter set, with an optional FLANN index over the coefficients.
CREATE TABLE library_stack (
    id                INTEGER PRIMARY KEY,
    params_key        TEXT    NOT NULL,
    bin_size_m        REAL    NOT NULL,
    image_width_bins  INTEGER NOT NULL,
    support_angle_deg REAL    NOT NULL,
    n_components      INTEGER NOT NULL CHECK (n_components > 0),
    row_count         INTEGER NOT NULL CHECK (row_count >= 0),
    col_count         INTEGER NOT NULL CHECK (col_count > 0),
    created_utc       TEXT    NOT NULL,
    mean              BLOB    NOT NULL,  -- float32 LE, col_count
    basis             BLOB    NOT NULL,  -- float32 LE, n_components x col_count row-major
    coefficients      BLOB    NOT NULL,  -- float32 LE, row_count x n_components row-major
    flann_index       BLOB               -- NULL or a serialised FLANN index
) STRICT;

-- Reserved: which rows of a library_stack belong to which model.
CREATE TABLE library_stack_member (
    library_stack_id INTEGER NOT NULL REFERENCES library_stack (id) ON DELETE CASCADE,
    model_id         INTEGER NOT NULL REFERENCES model (id) ON DELETE CASCADE,
    first_row        INTEGER NOT NULL CHECK (first_row >= 0),
    row_count        INTEGER NOT NULL CHECK (row_count >= 0),
    PRIMARY KEY (library_stack_id, model_id)
) STRICT;

-- Foreign-key child lookups (ON DELETE CASCADE of a model) must not scan.
CREATE INDEX library_stack_member_model_id ON library_stack_member (model_id);
