#pragma once
/// \file
/// Uniform remeshing (CGAL isotropic remeshing), keeping sharp CAD edges and
/// boundaries. CGAL's types never appear here; its code lives in
/// src/mesh/remesh_isotropic_cgal.cpp.
#include <cstddef>

#include "artisan/mesh/edge_length_stats.h"
#include "artisan/mesh/mesh.h"

namespace artisan {

/// Parameters of remesh_isotropic().
struct RemeshParams {
    double target_edge_m =
        0.0;  ///< target edge length, m; 0 = default_target_edge_length()
    int iterations =
        8;  ///< split/collapse/flip/relax rounds (CGAL number_of_iterations)
    int relaxation_steps = 1;  ///< tangential relaxation steps per round
    double sharp_angle_deg =
        45.0;  ///< dihedral angle above which an edge is a kept CAD feature
    bool protect_features =
        true;  ///< keep sharp edges and boundaries as polylines: they are
               ///< split and collapsed along themselves, never flipped, their
               ///< vertices never smoothed; corners stay fixed
    int target_vertices =
        3000;  ///< vertex count aimed at when target_edge_m is 0
    double max_hausdorff_res =
        0.5;  ///< with target_edge_m 0: shrink the target by 15 percent
              ///< (at most 6 times) until the Hausdorff distance to the
              ///< input is below this many target edges; 0 = no refinement
    double hausdorff_spacing_res =
        0.25;  ///< Hausdorff sampling grid, multiples of the target
};

/// Result of remesh_isotropic().
struct RemeshResult {
    Mesh mesh;                    ///< the remeshed surface
    double target_edge_m = 0;     ///< the target actually used
    std::size_t sharp_edges = 0;  ///< input edges detected as sharp features
    std::size_t corner_vertices =
        0;                   ///< input vertices fixed as feature corners
    EdgeLengthStats before;  ///< edge statistics of the input
    EdgeLengthStats after;   ///< edge statistics of the output
    double hausdorff_m =
        0;  ///< approximate symmetric Hausdorff distance output <-> input
    int refinements =
        0;  ///< times the default target was shrunk to meet max_hausdorff_res
};

/// Edge length that gives about `target_vertices` vertices for a surface of
/// this area, for an equilateral triangulation (#V ~= 2 A / (sqrt(3) L^2)): L =
/// sqrt(2 A / (sqrt(3) V)). \throws InputError if the mesh has zero area or
/// target_vertices < 4
double default_target_edge_length(const Mesh& mesh, int target_vertices = 3000);

/// Remeshes `mesh` to near-uniform edges of length target_edge_m with CGAL's
/// isotropic_remeshing, after detect_sharp_edges() marks the CAD features, and
/// measures the Hausdorff distance of the result to the input. With the default
/// target (target_edge_m 0) the target is shrunk until that distance is below
/// max_hausdorff_res edges: a feature thinner than the edge (a handwheel rim, a
/// blade) would otherwise be cut by chords. \throws InputError on an empty mesh
/// or bad parameters \throws NumericalError if CGAL fails
RemeshResult remesh_isotropic(const Mesh& mesh,
                              const RemeshParams& params = {});

/// Symmetric approximate Hausdorff distance between two surfaces, m: the larger
/// of the two one-sided distances, each measured from points sampled on one
/// surface on a grid of spacing `sample_spacing_m` (CGAL's
/// approximate_Hausdorff_distance, grid sampling) to the other. \throws
/// InputError if either mesh is empty or sample_spacing_m <= 0
double hausdorff_distance(const Mesh& a, const Mesh& b,
                          double sample_spacing_m);

}  // namespace artisan
