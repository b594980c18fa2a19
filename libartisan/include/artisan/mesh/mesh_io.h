#pragma once
/// \file
/// Writing and reading meshes as PLY (binary little-endian), the project's
/// interchange format.
#include <filesystem>
#include <vector>

#include "artisan/mesh/mesh.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// Writes a binary little-endian PLY: #V by 3 points (double x y z, metres),
/// optional #V by 3 normals (double nx ny nz), optional #V intensities (float),
/// and #F by 3 triangles (uchar/int lists; the face element is omitted when
/// there are none). \throws InputError if a size or a face index does not fit,
/// FormatError naming `path` if the
///         file cannot be written
void write_ply(const std::filesystem::path& path, const Points3& points,
               const Faces3& faces, const Normals3& normals = {},
               const std::vector<float>& intensity = {});

/// Writes `mesh` as binary PLY (x y z as double, optional nx ny nz, faces as
/// uchar/int lists). \param normals #V by 3 normals to write with the vertices,
/// or empty for none \throws FormatError naming `path` if the file cannot be
/// written
void write_mesh_ply(const std::filesystem::path& path, const Mesh& mesh,
                    const Normals3& normals = {});

}  // namespace artisan
