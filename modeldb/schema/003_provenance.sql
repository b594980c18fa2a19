-- artisan model database, migration 003: schema version 2 -> 3.
--
-- Run inside the same transaction as 001 (see there). Every column is
-- documented in docs/modules/modeldb.md.

-- Where a model came from: 'cad' (imported from the CAD file named by
-- model.source_path) or 'scans' (captured from the scans listed in
-- source_scan; model.source_path and source_sha256 are then the first scan's).
-- Models written by schema version 2 or older were all imported from CAD.
ALTER TABLE model ADD COLUMN source_kind TEXT NOT NULL DEFAULT 'cad'
    CHECK (source_kind IN ('cad', 'scans'));

-- The scans a captured model was made from, in order (ordinal 0 first).
CREATE TABLE source_scan (
    model_id      INTEGER NOT NULL REFERENCES model (id) ON DELETE CASCADE,
    ordinal       INTEGER NOT NULL CHECK (ordinal >= 0),
    path          TEXT    NOT NULL CHECK (length(path) > 0),
    sha256        TEXT    NOT NULL CHECK (length(sha256) = 64),
    roi           TEXT    NOT NULL,  -- "x0,y0,x1,y1" pixels, or '' = the whole scan
    scan_to_model BLOB    NOT NULL,  -- float64 LE, 4 x 4 row-major: scan frame -> model frame, m
    PRIMARY KEY (model_id, ordinal),
    CHECK (length(scan_to_model) = 128)
) STRICT;
