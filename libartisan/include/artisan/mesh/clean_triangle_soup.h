#pragma once
/// \file
/// Turns an untrusted triangle soup (as a CAD importer produces) into a clean
/// manifold Mesh.
#include <cstddef>

#include "artisan/core/types.h"
#include "artisan/mesh/mesh.h"

namespace artisan {

/// What clean_triangle_soup() did, for the import report.
struct CleanReport {
    std::size_t input_vertices = 0;   ///< vertices in the soup
    std::size_t input_faces = 0;      ///< triangles in the soup
    std::size_t merged_vertices = 0;  ///< vertices merged into an identical one
    std::size_t degenerate_faces =
        0;  ///< faces dropped: repeated index or zero area
    std::size_t duplicate_faces =
        0;  ///< faces dropped: same three vertices as another
    std::size_t non_manifold_faces =
        0;  ///< faces dropped: would make an edge non-manifold
    std::size_t unreferenced_vertices =
        0;  ///< vertices dropped: used by no kept face
    std::size_t output_vertices = 0;  ///< vertices of the result
    std::size_t output_faces = 0;     ///< faces of the result
};

/// Parameters of clean_triangle_soup().
struct CleanParams {
    double weld_tolerance_m =
        0.0;  ///< vertices closer than this are merged; 0 = identical only
    double min_face_area_sq_m =
        0.0;  ///< faces with area <= this are degenerate; 0 = exactly 0
};

/// Result of clean_triangle_soup().
struct CleanResult {
    Mesh mesh;           ///< the manifold mesh
    CleanReport report;  ///< what was removed
};

/// Merges identical vertices, drops degenerate, duplicate and non-manifold
/// faces and unused vertices. Orientation is kept as given. \param vertices #V
/// by 3 positions (m); must be finite \param faces #F by 3 indices into
/// vertices \throws InputError on a non-finite coordinate or an index out of
/// range
CleanResult clean_triangle_soup(const Points3& vertices, const Faces3& faces,
                                const CleanParams& params = {});

}  // namespace artisan
