-- Workspace schema version 1: the operator's session beside a model database
-- (docs/modules/workspace.md). Paths are relative to the workspace file's
-- directory; times are ISO 8601 UTC; poses are 16 float64 little-endian,
-- row-major, model -> scan sensor frame, metres.

-- A scan brought into the workspace.
CREATE TABLE scan (
    id          INTEGER PRIMARY KEY,
    path        TEXT NOT NULL UNIQUE,          -- relative to the workspace directory
    sha256      TEXT NOT NULL,
    width       INTEGER NOT NULL CHECK (width >= 0),
    height      INTEGER NOT NULL CHECK (height >= 0),
    sensor_to_world BLOB NOT NULL CHECK (length(sensor_to_world) = 128),  -- the scan's pose
    added_utc   TEXT NOT NULL
);

-- A region of interest drawn on a scan, pixels, x1 and y1 exclusive.
CREATE TABLE roi (
    id          INTEGER PRIMARY KEY,
    scan_id     INTEGER NOT NULL REFERENCES scan(id),
    x0          INTEGER NOT NULL CHECK (x0 >= 0),
    y0          INTEGER NOT NULL CHECK (y0 >= 0),
    x1          INTEGER NOT NULL,
    y1          INTEGER NOT NULL,
    created_utc TEXT NOT NULL,
    CHECK (x1 > x0 AND y1 > y0)
);

-- A recognition run: its inputs, parameters and outcome.
CREATE TABLE run (
    id           INTEGER PRIMARY KEY,
    scan_id      INTEGER NOT NULL REFERENCES scan(id),
    roi_id       INTEGER REFERENCES roi(id),    -- NULL = the whole scan
    db_path      TEXT NOT NULL,                 -- the model database, absolute
    models       TEXT NOT NULL,                 -- comma-separated names, or '*' = all
    params_json  TEXT NOT NULL,                 -- the run's parameters (free form JSON)
    status       TEXT NOT NULL CHECK (status IN ('running', 'done', 'failed')),
    message      TEXT NOT NULL DEFAULT '',      -- why a run failed
    result_json  TEXT NOT NULL DEFAULT '{}',    -- the recognizer's report
    started_utc  TEXT NOT NULL,
    finished_utc TEXT
);

-- A model found by a run, with the operator's decision on it.
CREATE TABLE detection (
    id            INTEGER PRIMARY KEY,
    run_id        INTEGER NOT NULL REFERENCES run(id),
    rank          INTEGER NOT NULL,             -- order in the run's report
    model         TEXT NOT NULL,
    found_pose    BLOB NOT NULL CHECK (length(found_pose) = 128),
    score         REAL NOT NULL,
    details_json  TEXT NOT NULL DEFAULT '{}',
    decision      TEXT NOT NULL DEFAULT 'pending'
                  CHECK (decision IN ('pending', 'accepted', 'rejected')),
    adjusted_pose BLOB CHECK (adjusted_pose IS NULL OR length(adjusted_pose) = 128),
    adjusted_how  TEXT NOT NULL DEFAULT '',     -- 'nudge', 'icp', ...
    fit_json      TEXT NOT NULL DEFAULT '',     -- a dimension fit, '' = none
    version       INTEGER NOT NULL DEFAULT 1,   -- raised by every change
    changed_utc   TEXT NOT NULL,
    UNIQUE (run_id, rank)
);

-- Every change of a decision, pose or fit, with the state before it, so that
-- the last changes can be undone in turn.
CREATE TABLE history (
    id            INTEGER PRIMARY KEY,
    at_utc        TEXT NOT NULL,
    action        TEXT NOT NULL,                -- 'decide', 'adjust', 'fit'
    detection_id  INTEGER NOT NULL REFERENCES detection(id),
    summary       TEXT NOT NULL,
    before_decision      TEXT NOT NULL,
    before_adjusted_pose BLOB,
    before_adjusted_how  TEXT NOT NULL,
    before_fit_json      TEXT NOT NULL,
    undone        INTEGER NOT NULL DEFAULT 0 CHECK (undone IN (0, 1))  -- 1 = reversed by undo
);
CREATE INDEX detection_run ON detection(run_id);
CREATE INDEX history_live ON history(undone, id);
