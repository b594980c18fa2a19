#pragma once
/// \file
/// The triangle mesh type (OpenMesh half-edge mesh with double-precision
/// points, metres) and conversions to and from plain Eigen arrays.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "artisan/core/types.h"

namespace artisan {

/// OpenMesh traits: double-precision positions (metres) and normals.
struct MeshTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};

/// A manifold triangle mesh in metres. Vertex order is the order of the vertex
/// arrays it was built from; faces are counter-clockwise seen from outside.
using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

/// Vertex positions as #V by 3 (metres).
Points3 mesh_vertices(const Mesh& mesh);
/// Triangles as #F by 3 vertex indices.
Faces3 mesh_faces(const Mesh& mesh);

/// Builds a mesh from #V by 3 positions and #F by 3 triangles.
/// \throws InputError if an index is out of range or a face cannot be added
/// without making the
///         mesh non-manifold (use clean_triangle_soup() for untrusted input).
Mesh mesh_from_arrays(const Points3& vertices, const Faces3& faces);

/// Axis-aligned bounding box of the vertices (metres); zero box for an empty
/// mesh.
Box3 bounding_box(const Mesh& mesh);
/// Total triangle area, m^2.
double surface_area(const Mesh& mesh);
/// Largest distance between two vertices, m (exact for <= 4096 vertices,
/// otherwise the diameter of the convex hull approximated by 64 directions;
/// within 0.2 percent).
double mesh_diameter(const Mesh& mesh);

}  // namespace artisan
