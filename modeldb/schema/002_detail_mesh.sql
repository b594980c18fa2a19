-- artisan model database, migration 002: schema version 1 -> 2.
--
-- Run inside the same transaction as 001 (see there). Every column is
-- documented in docs/modules/modeldb.md.

-- The detailed surface a model was remeshed from: the imported and cleaned
-- CAD mesh, before remeshing (at most one per model; a model without a row
-- has none, e.g. one written by schema version 1). The model's exact shape:
-- a remesh to a uniform edge length smooths away parts smaller than the edge
-- (a fan's 24 mm struts and 14 mm bolt holes under a 27 mm edge). Same vertex
-- order as the imported mesh; no relation to the oriented points.
CREATE TABLE detail_mesh (
    model_id     INTEGER PRIMARY KEY REFERENCES model (id) ON DELETE CASCADE,
    vertex_count INTEGER NOT NULL CHECK (vertex_count >= 3),
    face_count   INTEGER NOT NULL CHECK (face_count >= 1),
    vertices     BLOB    NOT NULL,  -- float64 LE, vertex_count x 3 row-major, m
    faces        BLOB    NOT NULL,  -- int32 LE, face_count x 3 row-major, 0-based
    CHECK (length(vertices) = 24 * vertex_count),
    CHECK (length(faces) = 12 * face_count)
) STRICT;
