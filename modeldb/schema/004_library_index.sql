-- artisan model database, migration 004: schema version 3 -> 4.
--
-- Run inside the same transaction as 001 (see there). Every column is
-- documented in docs/modules/modeldb.md.

-- The library's revision: raised by every change to a model (a model, its
-- oriented points or its spin stacks added, changed or removed). A library
-- index records the revision it was built at; a different one means it is
-- stale.
CREATE TABLE library_revision (
    id       INTEGER PRIMARY KEY CHECK (id = 1),
    revision INTEGER NOT NULL CHECK (revision >= 0)
) STRICT;
INSERT INTO library_revision (id, revision) VALUES (1, 0);

CREATE TRIGGER model_added AFTER INSERT ON model
BEGIN UPDATE library_revision SET revision = revision + 1; END;
CREATE TRIGGER model_changed AFTER UPDATE ON model
BEGIN UPDATE library_revision SET revision = revision + 1; END;
CREATE TRIGGER model_removed AFTER DELETE ON model
BEGIN UPDATE library_revision SET revision = revision + 1; END;
CREATE TRIGGER points_added AFTER INSERT ON oriented_points
BEGIN UPDATE library_revision SET revision = revision + 1; END;
CREATE TRIGGER points_changed AFTER UPDATE ON oriented_points
BEGIN UPDATE library_revision SET revision = revision + 1; END;
CREATE TRIGGER stack_added AFTER INSERT ON spin_stack
BEGIN UPDATE library_revision SET revision = revision + 1; END;
CREATE TRIGGER stack_changed AFTER UPDATE ON spin_stack
BEGIN UPDATE library_revision SET revision = revision + 1; END;
CREATE TRIGGER stack_removed AFTER DELETE ON spin_stack
BEGIN UPDATE library_revision SET revision = revision + 1; END;

-- The library index (match/library_index.h) in the table 001 reserved:
-- library_stack holds the shared parameters, the principal components
-- (mean, basis), the projections of the stored images (coefficients) and
-- the FLANN forest; these columns add the rest. One index per params_key.
ALTER TABLE library_stack ADD COLUMN energy REAL NOT NULL DEFAULT 0;  -- share of the variance kept, 0-1
ALTER TABLE library_stack ADD COLUMN built_at_revision INTEGER NOT NULL DEFAULT -1;
ALTER TABLE library_stack ADD COLUMN build_json TEXT NOT NULL DEFAULT '{}';  -- build parameters and report
-- Per stored row, the model point it is (int32 LE, row_count).
ALTER TABLE library_stack ADD COLUMN entry_points BLOB NOT NULL DEFAULT x'';
-- Per stored row, where its represented points start in member_points
-- (int64 LE, row_count + 1; the first 0, the last the member count).
ALTER TABLE library_stack ADD COLUMN member_offsets BLOB NOT NULL DEFAULT x'';
-- The points each row stands for, the row's own first (int32 LE).
ALTER TABLE library_stack ADD COLUMN member_points BLOB NOT NULL DEFAULT x'';
CREATE UNIQUE INDEX library_stack_params_key ON library_stack (params_key);

-- Each model's near-symmetries (recognition/recognize.h,
-- find_near_symmetries()), found once with the parameters params_key names
-- (near_symmetry_key()), so that recognition need not find them at every
-- scan. `symmetries` is a JSON array of {"transform": 4 x 4 rows, "axis",
-- "centre" (m), "angle_deg", "share", "exact"}. Written by `artisan index
-- build`; a replaced model's rows go with it (ON DELETE CASCADE).
CREATE TABLE near_symmetry (
    model_id   INTEGER NOT NULL REFERENCES model (id) ON DELETE CASCADE,
    params_key TEXT    NOT NULL,
    symmetries TEXT    NOT NULL,
    PRIMARY KEY (model_id, params_key)
) STRICT;
