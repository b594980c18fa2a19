// artisan index build|show|drop: the library index of a model database (one
// PCA-compressed stack of every model's spin images with a kd-tree forest,
// match/library_index.h), which `recognize --all` searches instead of
// comparing every image.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/library_index_store.h"
#include "artisan/modeldb/model_database.h"
#include "common/cli.h"

namespace artisan::tools {
namespace {

using nlohmann::json;

json summary_json(const modeldb::IndexSummary& s) {
    return {{"params_key", s.params_key}, {"rows", s.rows},
            {"dims", s.dims},             {"bins", s.bins},
            {"energy", s.energy},         {"models", s.models},
            {"built_at_revision", s.built_at_revision},
            {"stale", s.stale},           {"bytes", s.bytes},
            {"created_utc", s.created_utc}};
}

modeldb::ModelDatabase open_existing(const std::string& path, bool read_only) {
    if (!std::filesystem::exists(path)) throw DatabaseError(path + ": no such database file");
    return modeldb::ModelDatabase(path, {.create = false, .read_only = read_only});
}

/// The options bind to IndexBuildOptions' fields: its defaults are the
/// command's.
struct BuildCmd {
    std::string db;
    IndexBuildOptions opt;
    double bin_size = 0;  ///< 0 = unset (opt.bin_size_m)
    bool json = false, quiet = false;
};

int run_build(BuildCmd o) {
    auto db = open_existing(o.db, false);
    IndexBuildOptions& opt = o.opt;
    if (o.bin_size > 0) opt.bin_size_m = o.bin_size;
    const auto models = db.list();
    if (models.empty())
        throw InputError(o.db + ": the database has no models to index (add some with "
                                "`artisan import`)");
    const SpinImageParams params = library_spin_params(models, opt);
    if (!o.quiet)
        std::cerr << fmt::format("indexing {} model(s) of {} with {}...\n", models.size(), o.db,
                                 params_key(params));
    const auto t0 = std::chrono::steady_clock::now();
    IndexBuildSummary sum;
    const modeldb::LibraryIndexRecord rec =
        build_index(db, opt, &sum, [&](int pass, int k, int n) {
            if (o.quiet) return;
            if (k + 1 == n || (k + 1) % std::max(1, n / 20) == 0)
                std::cerr << fmt::format("  {} {}/{} ({:.1f} s)\n",
                                         pass == 0   ? "covariance     "
                                         : pass == 1 ? "projections    "
                                                     : "near-symmetries",
                                         k + 1, n, seconds_since(t0));
        });
    const auto t1 = std::chrono::steady_clock::now();
    db.put_index(rec);
    const double store_s = seconds_since(t1);
    const auto list = db.list_indexes();
    modeldb::IndexSummary stored;
    for (const auto& s : list)
        if (s.params_key == params_key(params)) stored = s;
    if (o.json) {
        json j = summary_json(stored);
        j["images"] = sum.report.images;
        j["stacks_read"] = sum.stacks_read;
        j["stacks_computed"] = sum.stacks_computed;
        j["build_seconds"] = sum.seconds;
        j["symmetries_found"] = sum.symmetries_found;
        j["symmetry_seconds"] = sum.symmetry_seconds;
        j["store_seconds"] = store_s;
        j["per_model"] = json::array();
        for (std::size_t k = 0; k < rec.models.size(); ++k)
            j["per_model"].push_back({{"name", rec.models[k]},
                                      {"images", sum.report.per_model[k].points},
                                      {"rows", sum.report.per_model[k].representatives}});
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::cout << fmt::format(
        "library index {}: {} models, {} images stored as {} rows ({:.1f} % after the symmetric "
        "reduction), {} of {} components ({:.1f} % of the variance), {:.1f} MB; built in "
        "{:.1f} s (images of {} models read, {} computed), stored in {:.2f} s; near-symmetries "
        "of {} models found and stored in {:.1f} s\n",
        stored.params_key, stored.models, sum.report.images, stored.rows,
        100.0 * double(stored.rows) / double(std::max<std::int64_t>(1, sum.report.images)),
        stored.dims, stored.bins, 100.0 * stored.energy, double(stored.bytes) / 1e6,
        sum.seconds, sum.stacks_read, sum.stacks_computed, store_s, sum.symmetries_found,
        sum.symmetry_seconds);
    for (std::size_t k = 0; k < rec.models.size(); ++k) {
        const auto& s = sum.report.per_model[k];
        std::cout << fmt::format("  {:<24} {:>7} images  {:>7} rows  ({:.1f} %)\n",
                                 rec.models[k], s.points, s.representatives,
                                 100.0 * s.representatives / std::max(1, s.points));
    }
    return 0;
}

}  // namespace

void add_index_commands(CLI::App& app, Actions& actions) {
    CLI::App* index = app.add_subcommand(
        "index",
        "the library index: every model's spin images at one shared parameter set, compressed "
        "by principal components and searched by a kd-tree forest (used by recognize)");
    index->require_subcommand(1);
    {
        auto o = std::make_shared<BuildCmd>();
        CLI::App* s = index->add_subcommand(
            "build", "build (or rebuild) the library index of every model and store it");
        s->add_option("--db", o->db, "model database file")->required();
        auto* energy = s->add_option("--energy", o->opt.index.pca.energy,
                                     "keep the fewest principal components holding this share "
                                     "of the images' variance")
                           ->check(CLI::Range(0.01, 1.0))
                           ->capture_default_str();
        s->add_option("--dims", o->opt.index.pca.dims, "keep exactly this many components instead")
            ->check(CLI::Range(1, 65536))
            ->excludes(energy);
        s->add_option("--bin-size", o->bin_size,
                      "shared spin-image bin size in metres (default: the median of the models' "
                      "mesh resolutions)")
            ->check(CLI::PositiveNumber);
        s->add_option("--image-width", o->opt.image_width_bins, "spin-image width in bins")
            ->check(CLI::Range(2, 256))
            ->capture_default_str();
        s->add_option("--support-angle", o->opt.support_angle_deg, "spin-image support angle, degrees")
            ->check(CLI::Range(1.0, 180.0))
            ->capture_default_str();
        s->add_option("--trees", o->opt.index.trees, "randomized kd-trees in the forest")
            ->check(CLI::Range(1, 64))
            ->capture_default_str();
        s->add_option("--duplicate-distance", o->opt.index.duplicate_distance,
                      "images of one model closer than this (distance of normalized images; 0.2 "
                      "= correlation 0.98) are stored once, with the points they stand for "
                      "(0 = store all)")
            ->check(CLI::Range(0.0, 2.0))
            ->capture_default_str();
        s->add_option("--seed", o->opt.index.seed, "seed of the kd-trees' split choices (FLANN also shuffles the points with "
                      "std::random_device, so two builds differ slightly; recognition through "
                      "one stored index is deterministic)")->capture_default_str();
        s->add_option("--threads", o->opt.threads, "threads for spin images (0 = all cores)")
            ->check(CLI::Range(0, 1024))
            ->capture_default_str();
        s->add_flag("--json", o->json, "print the summary as JSON");
        s->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
        actions.emplace_back(s, [o] { return run_build(*o); });
    }
    {
        struct ShowCmd {
            std::string db;
            bool json = false;
        };
        auto o = std::make_shared<ShowCmd>();
        CLI::App* s = index->add_subcommand("show", "list the stored library indexes");
        s->add_option("--db", o->db, "model database file")->required();
        s->add_flag("--json", o->json, "JSON array");
        actions.emplace_back(s, [o] {
            auto db = open_existing(o->db, true);
            const auto list = db.list_indexes();
            if (o->json) {
                json j = json::array();
                for (const auto& x : list) j.push_back(summary_json(x));
                std::cout << j.dump(2) << "\n";
                return 0;
            }
            if (list.empty()) std::cout << o->db << ": no library index (see `artisan index build`)\n";
            for (const auto& x : list)
                std::cout << fmt::format(
                    "{}: {} models, {} rows x {} of {} components ({:.1f} % of the variance), "
                    "{:.1f} MB, built {} at revision {}{}\n",
                    x.params_key, x.models, x.rows, x.dims, x.bins, 100.0 * x.energy,
                    double(x.bytes) / 1e6, x.created_utc, x.built_at_revision,
                    x.stale ? fmt::format(" -- STALE: the library is at revision {}; run "
                                          "`artisan index build --db {}`",
                                          db.library_revision(), o->db)
                            : std::string(" (current)"));
            return 0;
        });
    }
    {
        struct DropCmd {
            std::string db;
        };
        auto o = std::make_shared<DropCmd>();
        CLI::App* s = index->add_subcommand("drop", "remove every stored library index");
        s->add_option("--db", o->db, "model database file")->required();
        actions.emplace_back(s, [o] {
            auto db = open_existing(o->db, false);
            const int n = db.drop_all_indexes();
            std::cout << fmt::format("{}: {} library index(es) removed\n", o->db, n);
            return 0;
        });
    }
}

}  // namespace artisan::tools
