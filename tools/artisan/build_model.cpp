#include "artisan/build_model.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/spin/model_stack.h"

namespace artisan::tools {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
        .count();
}

nlohmann::json stats_json(const EdgeLengthStats& s) {
    return {{"edges", s.count},
            {"mean_m", s.mean_m},
            {"stddev_m", s.stddev_m},
            {"min_m", s.min_m},
            {"max_m", s.max_m},
            {"median_m", s.median_m},
            {"relative_stddev", s.relative_stddev()}};
}

}  // namespace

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

    t0 = std::chrono::steady_clock::now();
    say("normals");
    OrientedPoints op;
    try {
        op = make_oriented_points(rem.mesh);
    } catch (const NumericalError& e) {
        throw NumericalError(file.string() + ": " + e.what());
    }
    t.normals_s = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    say("spin");
    SpinImageParams sp = params.spin;
    if (sp.bin_size_m <= 0) sp.bin_size_m = rem.after.median_m;
    SpinStack stack =
        compute_model_stack(op, mesh_faces(rem.mesh), sp, params.stack, params.threads);
    t.spin_s = seconds_since(t0);

    modeldb::ModelRecord rec;
    auto& info = rec.info;
    info.name = name;
    info.source_path =
        std::filesystem::absolute(file).lexically_normal().string();
    info.source_sha256 = modeldb::sha256_file(file);
    info.unit = imp.unit;
    info.unit_source = imp.unit_source;
    info.metres_per_unit = imp.metres_per_unit;
    info.resolution_m = rem.after.median_m;
    info.target_edge_m = rem.target_edge_m;
    info.bbox = bounding_box(rem.mesh);
    info.diameter_m = mesh_diameter(rem.mesh);
    info.surface_area_sq_m = surface_area(rem.mesh);
    info.hausdorff_m = hd;
    info.vertices = static_cast<std::int64_t>(rem.mesh.n_vertices());
    info.faces = static_cast<std::int64_t>(rem.mesh.n_faces());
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
    rec.points = std::move(op);
    rec.stacks.push_back({sp, std::move(stack)});
    return rec;
}

}  // namespace artisan::tools
