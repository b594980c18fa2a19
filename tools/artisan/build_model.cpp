#include "artisan/build_model.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/spin/model_stack.h"
#include "common/cli.h"

namespace artisan::tools {
nlohmann::json stats_json(const EdgeLengthStats& s) {
    return {{"edges", s.count},
            {"mean_m", s.mean_m},
            {"stddev_m", s.stddev_m},
            {"min_m", s.min_m},
            {"max_m", s.max_m},
            {"median_m", s.median_m},
            {"relative_stddev", s.relative_stddev()}};
}

OrientedModel orient_and_stack(const Mesh& mesh, double resolution_m,
                               const SpinImageParams& spin,
                               const ModelStackParams& stack, int threads,
                               const std::string& what, double& normals_s,
                               double& spin_s) {
    auto t0 = std::chrono::steady_clock::now();
    OrientedModel out;
    try {
        out.points = make_oriented_points(mesh);
    } catch (const NumericalError& e) {
        throw NumericalError(what + ": " + e.what());
    }
    normals_s = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    out.stack.params = spin;
    if (out.stack.params.bin_size_m <= 0)
        out.stack.params.bin_size_m = resolution_m;
    out.stack.images = compute_model_stack(out.points, mesh_faces(mesh),
                                           out.stack.params, stack, threads);
    spin_s = seconds_since(t0);
    return out;
}

void set_geometry(modeldb::ModelInfo& info, const RemeshResult& rem) {
    info.resolution_m = rem.after.median_m;
    info.target_edge_m = rem.target_edge_m;
    info.bbox = bounding_box(rem.mesh);
    info.diameter_m = mesh_diameter(rem.mesh);
    info.surface_area_sq_m = surface_area(rem.mesh);
    info.hausdorff_m = rem.hausdorff_m;
    info.vertices = static_cast<std::int64_t>(rem.mesh.n_vertices());
    info.faces = static_cast<std::int64_t>(rem.mesh.n_faces());
}

modeldb::ModelRecord build_model(
    const std::filesystem::path& file, const std::string& name,
    const BuildModelParams& params, BuildTimings& t,
    const std::function<void(const std::string&)>& progress) {
    auto say = [&](const std::string& s) {
        if (progress) progress(s);
    };
    auto t0 = std::chrono::steady_clock::now();
    say("import");
    import::ImportResult imp = import::import_mesh(file, params.import);
    t.import_s = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    say("remesh");
    RemeshResult rem;
    try {
        rem = remesh_isotropic(imp.mesh, params.remesh);
    } catch (const InputError& e) {
        throw InputError(file.string() + ": " + e.what());
    } catch (const NumericalError& e) {
        throw NumericalError(file.string() + ": " + e.what());
    }
    t.remesh_s = seconds_since(t0);

    const double hd = rem.hausdorff_m;
    say("normals and spin images");
    OrientedModel om = orient_and_stack(rem.mesh, rem.after.median_m, params.spin,
                                        params.stack, params.threads,
                                        file.string(), t.normals_s, t.spin_s);

    modeldb::ModelRecord rec;
    auto& info = rec.info;
    info.name = name;
    info.source_path =
        std::filesystem::absolute(file).lexically_normal().string();
    info.source_sha256 = modeldb::sha256_file(file);
    info.unit = imp.unit;
    info.unit_source = imp.unit_source;
    info.metres_per_unit = imp.metres_per_unit;
    set_geometry(info, rem);
    const auto& c = imp.clean;
    nlohmann::json report = {
        {"import",
         {{"format", imp.format},
          {"meshes", imp.meshes},
          {"nodes", imp.nodes},
          {"instances", imp.instances},
          {"non_triangle_primitives", imp.non_triangle_primitives},
          {"warnings", imp.warnings}}},
        {"clean",
         {{"input_vertices", c.input_vertices},
          {"input_faces", c.input_faces},
          {"merged_vertices", c.merged_vertices},
          {"degenerate_faces", c.degenerate_faces},
          {"duplicate_faces", c.duplicate_faces},
          {"non_manifold_faces", c.non_manifold_faces},
          {"unreferenced_vertices", c.unreferenced_vertices},
          {"output_vertices", c.output_vertices},
          {"output_faces", c.output_faces}}},
        {"remesh",
         {{"target_edge_m", rem.target_edge_m},
          {"iterations", params.remesh.iterations},
          {"sharp_angle_deg", params.remesh.sharp_angle_deg},
          {"sharp_edges", rem.sharp_edges},
          {"corner_vertices", rem.corner_vertices},
          {"refinements", rem.refinements},
          {"before", stats_json(rem.before)},
          {"after", stats_json(rem.after)},
          {"hausdorff_m", hd}}},
        {"spin",
         {{"surface_density", params.stack.surface_density},
          {"surface_seed", params.stack.seed}}},
        {"timing_s",
         {{"import", t.import_s},
          {"remesh_and_hausdorff", t.remesh_s},
          {"normals", t.normals_s},
          {"spin", t.spin_s}}}};
    info.report_json = report.dump();
    rec.mesh = std::move(rem.mesh);
    // The imported mesh, kept as the model's exact shape (the remesh smooths
    // away parts smaller than its edge; docs/modules/modeldb.md).
    rec.detail = std::move(imp.mesh);
    rec.points = std::move(om.points);
    rec.stacks.push_back(std::move(om.stack));
    return rec;
}

}  // namespace artisan::tools
