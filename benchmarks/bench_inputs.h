#pragma once
/// \file
/// Fixed inputs shared by the benchmarks (STYLE.md section 3, habit 10): the
/// sample CAD models of samples/models/models.json, a sample remeshed to about
/// 50k vertices, a procedural torus and the Stanford bunny. Everything here is
/// deterministic (no seeds are needed: CGAL's isotropic remeshing and the
/// normal fit have no random choices), and all of it runs outside timed loops.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "artisan/mesh/mesh.h"
#include "artisan/mesh/oriented_points.h"

namespace artisan::bench {

/// One entry of samples/models/models.json.
struct SampleModel {
    std::string name;  ///< e.g. "pump"
    std::string file;  ///< file name inside samples/models/
    std::string unit;  ///< unit of the file's coordinates (m|cm|mm|in|ft)
    bool unit_declared_by_file =
        false;  ///< Collada / glTF declare their own unit
};

/// A model ready for spin images: oriented points and the mesh resolution.
struct PreparedModel {
    std::string
        label;  ///< what it is, e.g. "pump.dae remeshed to 50000 vertices"
    OrientedPoints
        points;  ///< vertices with compute_vertex_normals() normals, metres
    double resolution_m =
        0;  ///< median edge length (Johnson and Hebert's mesh resolution)
    double prepare_s =
        0;  ///< wall time spent preparing it (import, remesh, normals)
};

/// samples/models/ of the source tree, or $ARTISAN_SAMPLES_DIR when set.
std::filesystem::path samples_dir();

/// The models listed in samples/models/models.json, in file order.
/// \throws FormatError if models.json is missing or malformed
std::vector<SampleModel> sample_models();

/// The model of `models.json` named `name`.
/// \throws InputError if there is none
SampleModel sample_model(const std::string& name);

/// Imports a sample (import::import_mesh with its unit) without remeshing.
Mesh import_sample(const SampleModel& model);

/// Imports a sample, remeshes it with remesh_isotropic() to about
/// `target_vertices` vertices (RemeshParams defaults otherwise), and computes
/// its oriented points.
PreparedModel remeshed_sample(const SampleModel& model, int target_vertices);

/// Torus around z, major radius 0.3 m, minor radius 0.1 m, n x m vertices (a
/// fallback model that needs neither files nor CGAL).
PreparedModel torus(int n, int m);

/// The Stanford bunny reconstruction bun_zipper.ply (35947 vertices, metres)
/// with make_oriented_points() normals, or nullopt if the file is not there.
/// Looked up at $ARTISAN_BUNNY_PLY, else the path configured at build time
/// (ARTISAN_BENCH_BUNNY_PLY).
std::optional<PreparedModel> bunny();

/// Path of bun_zipper.ply: $ARTISAN_BUNNY_PLY, else ARTISAN_BENCH_BUNNY_PLY
/// from CMake.
std::filesystem::path bunny_path();

/// Every k-th point (0, k, 2k, ...) of `points`, with its normal.
OrientedPoints every_kth(const OrientedPoints& points, int k);

/// Indices 0, k, 2k, ... below n (the same sub-sample as every_kth()).
std::vector<int> every_kth_indices(std::size_t n, int k);

/// Median edge length of `mesh`, metres.
double mesh_resolution(const Mesh& mesh);

}  // namespace artisan::bench
