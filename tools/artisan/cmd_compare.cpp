// artisan compare MESH REFERENCE: how far a mesh (captured, merged, remeshed)
// lies from a reference surface, and how much of the reference it covers.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/import/import_mesh.h"
#include "artisan/mesh/edge_length_stats.h"
#include "artisan/mesh/sample_surface.h"
#include "artisan/mesh/surface_distance.h"
#include "common/cli.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

struct CompareOptions {
    std::string mesh, reference, pose;
    std::string reference_unit = "m";
    double spacing_m = 0;
    double within_m = 1e-3;
    bool json = false;
};

/// Order statistics of one direction's distances.
struct DistanceStats {
    std::size_t samples = 0;
    double mean = 0, median = 0, p90 = 0, p95 = 0, p99 = 0, max = 0, within = 0;
};

DistanceStats stats_of(std::vector<double> d, double within) {
    DistanceStats s;
    s.samples = d.size();
    if (d.empty()) return s;
    std::sort(d.begin(), d.end());
    auto q = [&](double f) { return d[std::min(d.size() - 1, std::size_t(f * double(d.size())))]; };
    for (double x : d) s.mean += x;
    s.mean /= double(d.size());
    s.median = q(0.5);
    s.p90 = q(0.9);
    s.p95 = q(0.95);
    s.p99 = q(0.99);
    s.max = d.back();
    s.within = double(std::upper_bound(d.begin(), d.end(), within) - d.begin()) / double(d.size());
    return s;
}

nlohmann::json to_json(const DistanceStats& s) {
    return {{"samples", s.samples}, {"mean_m", s.mean}, {"median_m", s.median},
            {"p90_m", s.p90},       {"p95_m", s.p95},   {"p99_m", s.p99},
            {"max_m", s.max},       {"share_within", s.within}};
}

int run_compare(const CompareOptions& o) {
    const import::ImportResult a = import::import_mesh(o.mesh, {});
    const import::ImportResult b =
        import::import_mesh(o.reference, {.unit = o.reference_unit, .unit_is_explicit = false, .clean = {}});
    Points3 va = mesh_vertices(a.mesh);
    if (!o.pose.empty()) {
        const Eigen::Isometry3d T = read_pose_file(o.pose);
        for (Eigen::Index i = 0; i < va.rows(); ++i)
            va.row(i) = (T * va.row(i).transpose()).transpose();
    }
    const Faces3 fa = mesh_faces(a.mesh);
    const Points3 vb = mesh_vertices(b.mesh);
    const Faces3 fb = mesh_faces(b.mesh);
    const double spacing = o.spacing_m > 0 ? o.spacing_m : 0.5 * edge_length_stats(b.mesh).median_m;
    if (!(spacing > 0)) throw InputError(o.reference + ": the reference has no edges");
    // From samples of `from` to the surface of `to` (named in errors).
    auto distances = [&](const Points3& fv, const Faces3& ff, const Points3& tv, const Faces3& tf,
                         Seed seed, const std::string& to) {
        try {
            return stats_of(distances_to_surface(sample_surface(fv, ff, spacing, seed), tv, tf),
                            o.within_m);
        } catch (const InputError& e) {
            throw InputError(to + ": " + e.what());
        }
    };
    const DistanceStats to_ref = distances(va, fa, vb, fb, 1, o.reference);
    const DistanceStats to_mesh = distances(vb, fb, va, fa, 2, o.mesh);
    if (o.json) {
        std::cout << nlohmann::json{{"mesh", o.mesh},
                                    {"reference", o.reference},
                                    {"spacing_m", spacing},
                                    {"within_m", o.within_m},
                                    {"mesh_to_reference", to_json(to_ref)},
                                    {"reference_to_mesh", to_json(to_mesh)}}
                         .dump(2)
                  << "\n";
        return kExitOk;
    }
    auto line = [&](const char* what, const DistanceStats& s) {
        std::cout << fmt::format(
            "{}: {} samples, median {}, mean {}, 90% {}, 95% {}, 99% {}, max {}; {:.1f} % "
            "within {}\n",
            what, s.samples, format_length(s.median), format_length(s.mean), format_length(s.p90),
            format_length(s.p95), format_length(s.p99), format_length(s.max), 100 * s.within,
            format_length(o.within_m));
    };
    line("mesh to reference (accuracy)", to_ref);
    line("reference to mesh (completeness)", to_mesh);
    return kExitOk;
}

}  // namespace

void add_compare_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* sub = app.add_subcommand(
        "compare",
        "distances between a mesh and a reference surface, both ways: from points spread "
        "over each surface to the nearest point of the other");
    sub->add_option("MESH", o->mesh, "the mesh measured (any format import reads, m)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("REFERENCE", o->reference, "the reference surface (m)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--pose", o->pose,
                    "JSON 4 x 4 pose (or {\"pose\": ...}) mapping MESH into REFERENCE's frame")
        ->check(CLI::ExistingFile);
    sub->add_option("--reference-unit", o->reference_unit,
                    "unit of REFERENCE's coordinates (m|cm|mm|in|ft; a glTF or Collada "
                    "file's own unit wins); MESH is in metres")
        ->capture_default_str();
    sub->add_option("--spacing", o->spacing_m,
                    "spacing of the sample points on each surface, m (default: half the "
                    "reference's median edge)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--within", o->within_m, "also report the share of samples within this, m")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sub->add_flag("--json", o->json, "print the statistics as JSON");
    actions.emplace_back(sub, [o] { return run_compare(*o); });
}

}  // namespace artisan::tools
