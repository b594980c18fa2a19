#pragma once
/// \file
/// CAD file -> ModelRecord: import, clean, remesh, oriented points, spin stack.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "artisan/import/import_mesh.h"
#include "artisan/spin/model_stack.h"
#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/spin/spin_image_params.h"

namespace artisan::tools {

/// Parameters of build_model().
struct BuildModelParams {
    import::ImportParams import;  ///< unit, cleaning
    RemeshParams remesh;          ///< target_edge_m 0 = about 3000 vertices
    SpinImageParams spin;  ///< bin_size_m 0 = the remeshed mesh resolution
    ModelStackParams stack;  ///< the surface sample that fills the images
    int threads = 0;       ///< spin-image threads, 0 = all cores
};

/// Timings of build_model(), seconds.
struct BuildTimings {
    double import_s = 0, remesh_s = 0, normals_s = 0,
           spin_s = 0;  ///< remesh_s includes Hausdorff
};

/// A remeshed surface's oriented points and spin stack (the last stages of
/// build_model() and capture_model()). A bin size of 0 in `spin` is resolved
/// to the mesh resolution `resolution_m`. Seconds go to `normals_s` and
/// `spin_s`. \throws NumericalError prefixed with `what`
struct OrientedModel {
    OrientedPoints points;
    modeldb::StackRecord stack;
};
OrientedModel orient_and_stack(const Mesh& mesh, double resolution_m,
                               const SpinImageParams& spin,
                               const ModelStackParams& stack, int threads,
                               const std::string& what, double& normals_s,
                               double& spin_s);

/// The geometry fields of `info` (resolution, target edge, box, diameter,
/// area, Hausdorff distance, counts) from a remesh.
void set_geometry(modeldb::ModelInfo& info, const RemeshResult& rem);

/// JSON of edge-length statistics, for the model reports.
nlohmann::json stats_json(const EdgeLengthStats& s);

/// Builds everything stored for one model. `progress` gets stage names
/// ("import", "remesh", ...). \throws FormatError / InputError / NumericalError
/// with the file's name
modeldb::ModelRecord build_model(
    const std::filesystem::path& file, const std::string& name,
    const BuildModelParams& params, BuildTimings& timings,
    const std::function<void(const std::string&)>& progress = {});

}  // namespace artisan::tools
