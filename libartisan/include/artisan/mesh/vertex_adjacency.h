#pragma once
/// \file
/// Vertex adjacency (the mesh edges) of a triangle array, in compressed form.
/// Used by scene processing (patches, smoothing, normals) and by pose
/// verification (spreading correspondences over a model's surface).
#include <cstdint>
#include <vector>

#include "artisan/core/types.h"

namespace artisan {

/// Compressed vertex adjacency: neighbours of v are
/// index[offset[v]] .. index[offset[v+1]-1], sorted, without v itself.
struct VertexAdjacency {
    std::vector<std::int32_t> offset;  ///< #V + 1
    std::vector<std::int32_t> index;   ///< 2 * #edges
};

/// Adjacency of `vertices` vertices joined by the triangles `faces`. A face
/// with a repeated index adds only its real edges.
/// \throws InputError if a face index is outside [0, vertices)
VertexAdjacency vertex_adjacency(const Faces3& faces, Eigen::Index vertices);

}  // namespace artisan
