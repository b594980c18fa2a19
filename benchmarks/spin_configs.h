#pragma once
/// \file
/// The fixed models and configurations that spin_images_bench and spin_vs_pcl
/// share. Models are prepared lazily, once per process, on first use and
/// outside every timed loop.
#include <string>
#include <vector>

#include "artisan/spin/spin_image_params.h"
#include "bench_inputs.h"
#include "pcl_spin.h"

namespace artisan::bench {

/// Vertex count aimed at for the large model (RemeshParams.target_vertices).
inline constexpr int kLargeModelVertices = 50000;
/// Sample (models.json name) remeshed to kLargeModelVertices for the
/// large-model benchmarks.
inline constexpr const char* kLargeModelSample = "pump";
/// Every k-th point is a basis point in the PCL comparisons (all points remain
/// the surface).
inline constexpr int kPclBasisStride = 10;

/// pump.dae remeshed to ~50k vertices, with normals (prints its preparation
/// time to stderr).
const PreparedModel* large_model();
/// Stanford bunny bun_zipper.ply, or nullptr when the file is absent.
const PreparedModel* bunny_model();
/// Whether the bunny file exists (without loading it).
bool bunny_available();

/// SpinImageParams defaults with the bin resolved to `resolution_m`.
inline SpinImageParams default_params(double resolution_m) {
    SpinImageParams p;
    p.bin_size_m = resolution_m;
    return p;
}

/// One artisan-versus-PCL configuration on one model; the model and the
/// parameters that depend on it (its resolution) are resolved on first use.
struct Comparison {
    std::string name;  ///< short key, e.g. "pump50k/default/pcl_same_bin"
    std::string description;  ///< one line for the table
    const PreparedModel* (*model)() = nullptr;
    SpinImageParams (*artisan)(const PreparedModel&) =
        nullptr;  ///< resolved artisan parameters
    PclSpinConfig (*pcl)(const PreparedModel&) =
        nullptr;  ///< the PCL configuration
};

/// The comparisons, in table order (bunny rows only when the bunny file is
/// present):
///  - pump 50k, defaults (w 15, b = resolution, 60 deg) vs PCL with the same
///  bin and alpha range
///    / with the same search ball;
///  - bunny, defaults (b = median edge 1.47 mm, so w b = 2.2 cm) vs PCL same
///  bin / same ball;
///  - bunny, the PCL configuration (radius 2 cm, PCL's default width 8,
///  60 deg) vs
///    artisan with the same ball (w 10, b 1.789 mm) and with the same bin (w 8,
///    b 1.768 mm);
///  - the same with no support angle (PCL's default cos 0 = off; artisan 180
///  deg);
///  - bunny, w 20 x b 1 mm (w b = 2 cm) vs PCL with the same ball.
std::vector<Comparison> comparisons();

}  // namespace artisan::bench
