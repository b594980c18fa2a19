#pragma once
/// \file
/// CAD import: any file assimp reads -> one clean manifold Mesh in metres.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "artisan/mesh/clean_triangle_soup.h"
#include "artisan/mesh/mesh.h"

namespace artisan::import {

/// Parameters of import_mesh().
struct ImportParams {
    std::string unit =
        "m";  ///< unit of the file's coordinates: m|cm|mm|in|ft (see units.h)
    bool unit_is_explicit =
        false;  ///< the user chose `unit` (else it is the default); a file that
                ///< declares its own unit overrides it, with a warning if
                ///< explicit
    CleanParams clean;  ///< cleaning after import (exact welding by default)
};

/// What import_mesh() read and did.
struct ImportResult {
    Mesh mesh;                     ///< cleaned surface, metres
    CleanReport clean;             ///< what cleaning removed
    std::string format;            ///< assimp importer that read the file, e.g.
                                   ///< "Stereolithography (STL) Importer"
    std::string unit;              ///< unit of the file ("mm", ...)
    std::string unit_source;       ///< "file" when the file declares it (glTF,
                                   ///< Collada), else "option"
    double metres_per_unit = 1.0;  ///< scale that was applied
    std::size_t meshes = 0;        ///< assimp meshes in the file
    std::size_t nodes =
        0;  ///< scene nodes visited (hierarchy flattened with their transforms)
    std::size_t instances = 0;  ///< mesh instances placed by nodes
    std::size_t non_triangle_primitives = 0;  ///< points and lines dropped
    std::vector<std::string>
        warnings;  ///< e.g. an explicit --unit overridden by the file
};

/// Reads `path` with assimp (triangulating polygons, validating the data
/// structure), flattens the node hierarchy applying each node's transform
/// (mirroring transforms flip the winding back), converts to metres, and cleans
/// the result with clean_triangle_soup(). Units: glTF 2 files are metres by
/// definition; a Collada <unit meter=".."> tag is honoured; for all other
/// formats `params.unit` applies. \throws FormatError naming the file for: a
/// missing, unreadable or empty file, a format assimp
///         does not know, a file assimp cannot parse, no triangles, a
///         non-finite coordinate, or an empty result after cleaning
/// \throws InputError for an unknown unit name
ImportResult import_mesh(const std::filesystem::path& path,
                         const ImportParams& params = {});

/// File extensions assimp can import, e.g. "*.3ds;*.obj;..." (for --help).
std::string supported_extensions();

}  // namespace artisan::import
