#pragma once
/// \file
/// Vertex normals by a plane fit to each vertex and its one-ring (Johnson and
/// Hebert's oriented points), oriented by the face winding.
#include "artisan/mesh/mesh.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan {

/// For every vertex, the normal of the least-squares plane through the vertex
/// and its one-ring neighbours (eigenvector of the smallest eigenvalue of their
/// scatter matrix), flipped to agree with the area-weighted normal of the
/// incident faces, so the orientation follows the winding. A vertex with fewer
/// than two neighbours, or whose neighbours are collinear, takes the
/// area-weighted face normal.
/// \returns #V by 3 unit normals in vertex order
/// \throws NumericalError if a vertex has neither a plane fit nor a
/// non-degenerate face
Normals3 compute_vertex_normals(const Mesh& mesh);

/// The mesh's vertices with compute_vertex_normals(): the oriented points of a
/// model.
OrientedPoints make_oriented_points(const Mesh& mesh);

}  // namespace artisan
