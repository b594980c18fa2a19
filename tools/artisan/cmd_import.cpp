// artisan import FILE... --db DB: CAD files -> models in the database.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "artisan/build_model.h"
#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/core/units.h"
#include "common/cli.h"

namespace artisan::tools {
namespace {

struct ImportOptions {
    std::vector<std::string> files;
    std::string db;
    std::string name;
    std::string unit = "m";
    double resolution_m = 0;
    bool replace = false;
    double bin_size_m = 0;
    int image_width = 15;
    double support_angle_deg = 60;
    double surface_density = ModelStackParams{}.surface_density;
    int iterations = 8;
    double sharp_angle_deg = 45;
    int target_vertices = 3000;
    int threads = 0;
    bool json = false;
    bool quiet = false;
};

int run_import(const ImportOptions& o, bool unit_given) {
    if (!o.name.empty() && o.files.size() > 1)
        throw UsageError("--name can only be used with a single FILE (got " +
                         std::to_string(o.files.size()) + " files)");
    if (!metres_per_unit(o.unit))
        throw UsageError("--unit must be one of " + unit_names() + ", got '" +
                         o.unit + "'");
    std::set<std::string> names;
    for (const auto& f : o.files) {
        std::string n =
            o.name.empty() ? std::filesystem::path(f).stem().string() : o.name;
        if (!names.insert(n).second)
            throw UsageError("two files would both become model '" + n +
                             "'; import them separately with --name");
    }
    BuildModelParams p;
    p.import.unit = o.unit;
    p.import.unit_is_explicit = unit_given;
    p.remesh.target_edge_m = o.resolution_m;
    p.remesh.iterations = o.iterations;
    p.remesh.sharp_angle_deg = o.sharp_angle_deg;
    p.remesh.target_vertices = o.target_vertices;
    p.spin.bin_size_m = o.bin_size_m;
    p.spin.image_width_bins = o.image_width;
    p.spin.support_angle_deg = o.support_angle_deg;
    p.stack.surface_density = o.surface_density;
    p.threads = o.threads;
    if (o.resolution_m < 0) throw UsageError("--resolution must be > 0 m");
    if (o.bin_size_m < 0) throw UsageError("--bin-size must be > 0 m");
    {
        SpinImageParams check =
            p.spin;  // bin size 0 is resolved per model after remeshing
        if (check.bin_size_m == 0) check.bin_size_m = 1;
        validate(check);
    }

    modeldb::ModelDatabase db(o.db);
    nlohmann::json out = nlohmann::json::array();
    int failures = 0;
    const std::size_t n = o.files.size();
    for (std::size_t i = 0; i < n; ++i) {
        const std::filesystem::path file = o.files[i];
        const std::string name = o.name.empty() ? file.stem().string() : o.name;
        auto t0 = std::chrono::steady_clock::now();
        auto progress = [&](const std::string& stage) {
            if (!o.quiet)
                std::cerr << fmt::format("[{}/{}] {}: {}...\n", i + 1, n, name,
                                         stage);
        };
        try {
            if (!o.replace && db.find(name))
                throw InputError(fmt::format(
                    "model '{}' already exists in {} (use --replace)", name,
                    o.db));
            BuildTimings t;
            modeldb::ModelRecord rec = build_model(file, name, p, t, progress);
            progress("write");
            db.insert(rec, {.replace = o.replace, .on_stage = {}});
            const double secs = std::chrono::duration<double>(
                                    std::chrono::steady_clock::now() - t0)
                                    .count();
            auto report = nlohmann::json::parse(rec.info.report_json);
            for (const auto& w : report["import"]["warnings"])
                std::cerr << "warning: " << w.get<std::string>() << "\n";
            const auto& after = report["remesh"]["after"];
            const auto& before = report["remesh"]["before"];
            const auto& clean = report["clean"];
            if (o.json) {
                out.push_back(
                    {{"name", name},
                     {"file", rec.info.source_path},
                     {"ok", true},
                     {"unit", rec.info.unit},
                     {"unit_source", rec.info.unit_source},
                     {"vertices", rec.info.vertices},
                     {"faces", rec.info.faces},
                     {"resolution_m", rec.info.resolution_m},
                     {"diameter_m", rec.info.diameter_m},
                     {"hausdorff_m", rec.info.hausdorff_m},
                     {"spin_params", params_key(rec.stacks[0].params)},
                     {"seconds", secs},
                     {"report", report}});
            } else {
                auto edges = [](const nlohmann::json& e) {
                    return fmt::format(
                        "mean {} sd {} min {} max {}",
                        format_length(e["mean_m"].get<double>()),
                        format_length(e["stddev_m"].get<double>()),
                        format_length(e["min_m"].get<double>()),
                        format_length(e["max_m"].get<double>()));
                };
                std::cout << fmt::format(
                    "{}: {} vertices, {} faces, unit {} {}; resolution {} "
                    "(target {}{}); edges before: {}; "
                    "after: {} (sd/mean {:.3f} -> {:.3f}); Hausdorff {} "
                    "({:.2f} x target); cleaned: {} merged "
                    "vertices, {} degenerate + {} duplicate + {} non-manifold "
                    "faces; {} spin images {}x{}; {:.2f} s\n",
                    name, rec.info.vertices, rec.info.faces, rec.info.unit,
                    rec.info.unit_source == "file" ? "(declared by file)"
                                                   : "(--unit)",
                    format_length(rec.info.resolution_m),
                    format_length(rec.info.target_edge_m),
                    report["remesh"]["refinements"].get<int>() > 0
                        ? fmt::format(
                              ", refined {}x to meet the Hausdorff bound",
                              report["remesh"]["refinements"].get<int>())
                        : std::string(),
                    edges(before), edges(after),
                    before["relative_stddev"].get<double>(),
                    after["relative_stddev"].get<double>(),
                    format_length(rec.info.hausdorff_m),
                    rec.info.hausdorff_m / rec.info.target_edge_m,
                    clean["merged_vertices"].get<std::size_t>(),
                    clean["degenerate_faces"].get<std::size_t>(),
                    clean["duplicate_faces"].get<std::size_t>(),
                    clean["non_manifold_faces"].get<std::size_t>(),
                    rec.stacks[0].images.rows(), o.image_width, o.image_width,
                    secs);
            }
        } catch (const std::exception&
                     e) {  // artisan::Error and anything else: next file
            ++failures;
            if (o.json)
                out.push_back({{"name", name},
                               {"file", file.string()},
                               {"ok", false},
                               {"error", e.what()}});
            std::cerr << "artisan import: error: " << e.what() << "\n";
        }
    }
    if (o.json) std::cout << out.dump(2) << "\n";
    if (n > 1 && !o.quiet)
        std::cerr << fmt::format("imported {} of {} files into {}\n",
                                 n - failures, n, o.db);
    return failures ? kExitInput : kExitOk;
}

}  // namespace

void add_import_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<ImportOptions>();
    CLI::App* sub = app.add_subcommand(
        "import",
        "import CAD files as models: clean, remesh, spin stack, store");
    sub->add_option("FILE", o->files,
                    "CAD files (any format assimp reads: STL, OBJ, PLY, OFF, "
                    "glTF, DAE, 3DS, ...)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--db", o->db, "model database file (created if missing)")
        ->required();
    sub->add_option(
        "--name", o->name,
        "model name (default: file name without extension; one FILE only)");
    auto* unit =
        sub->add_option("--unit", o->unit,
                        "unit of the file's coordinates: m|cm|mm|in|ft (glTF "
                        "and Collada declare their own)")
            ->capture_default_str();
    sub->add_option("--resolution", o->resolution_m,
                    "target edge length in metres (default: about "
                    "--target-vertices vertices)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--target-vertices", o->target_vertices,
                    "vertex count aimed at when --resolution is not given")
        ->capture_default_str()
        ->check(CLI::Range(4, 5000000));
    sub->add_flag("--replace", o->replace, "replace a model of the same name");
    sub->add_option(
           "--bin-size", o->bin_size_m,
           "spin-image bin size in metres (default: the mesh resolution)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--image-width", o->image_width, "spin-image width in bins")
        ->capture_default_str()
        ->check(CLI::Range(2, 256));
    sub->add_option("--support-angle", o->support_angle_deg,
                    "spin-image support angle in degrees")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 180.0));
    sub->add_option("--surface-density", o->surface_density,
                    "surface points per bin edge that fill the spin images "
                    "(a dense sample of the remeshed surface; 0 = its vertices only)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 10.0));
    sub->add_option("--iterations", o->iterations, "remeshing iterations")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    sub->add_option("--sharp-angle", o->sharp_angle_deg,
                    "dihedral angle (deg) above which a CAD edge is kept")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 179.0));
    sub->add_option("--threads", o->threads,
                    "threads for spin images (0 = all cores)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1024));
    sub->add_flag("--json", o->json,
                  "print a JSON array with one report per file");
    sub->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
    actions.emplace_back(
        sub, [o, unit] { return run_import(*o, unit->count() > 0); });
}

}  // namespace artisan::tools
