#pragma once
/// \file
/// Writing and reading meshes as PLY (binary little-endian), the project's
/// interchange format.
#include <filesystem>

#include "artisan/mesh/mesh.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// Writes `mesh` as binary PLY (x y z as double, optional nx ny nz, faces as
/// uchar/int lists). \param normals #V by 3 normals to write with the vertices,
/// or empty for none \throws FormatError naming `path` if the file cannot be
/// written
void write_mesh_ply(const std::filesystem::path& path, const Mesh& mesh,
                    const Normals3& normals = {});

}  // namespace artisan
