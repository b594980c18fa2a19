// spin_vs_pcl: plain-text table of artisan's spin image throughput next to
// PCL 1.13's pcl::SpinImageEstimation on the same points and normals (for the
// README; spin_images_bench is the Google Benchmark version of the same runs).
//
//   spin_vs_pcl [--repeats N]     (default 3; each time is the best of N runs)
//
// Every row uses every 10th point as basis and all points as the surface, for
// both libraries. Artisan runs compute_stack(bases, 1) and compute_stack(bases,
// 2); PCL runs on one core (its SpinImageEstimation has no parallel variant)
// with a kd-tree built beforehand. See pcl_spin.h for how the parameters map.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "artisan/core/error.h"
#include "artisan/spin/compute_spin_images.h"
#include "spin_configs.h"

namespace artisan::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct ArtisanTime {
    double images_per_s = 0;
    double visits_per_image = 0;
};

/// One timed compute_stack(); keeps the best rate in `best`.
void time_artisan_once(const SpinImageGenerator& gen,
                       const OrientedPoints& bases, int threads,
                       ArtisanTime& best) {
    const auto t0 = Clock::now();
    SpinStack s = gen.compute_stack(bases, threads);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    const double rate = double(s.rows()) / dt;
    if (rate > best.images_per_s) best.images_per_s = rate;
    best.visits_per_image = double(gen.last_visits()) / double(bases.size());
}

ArtisanTime time_artisan(const SpinImageGenerator& gen,
                         const OrientedPoints& bases, int threads,
                         int repeats) {
    ArtisanTime best;
    gen.compute_stack(bases, threads);  // warm-up: thread-local scratch, caches
    for (int r = 0; r < repeats; ++r)
        time_artisan_once(gen, bases, threads, best);
    return best;
}

std::string load_average() {
    std::FILE* f = std::fopen("/proc/loadavg", "r");
    if (!f) return "?";
    char buf[64] = {};
    const bool ok = std::fgets(buf, sizeof buf, f) != nullptr;
    std::fclose(f);
    std::string s = ok ? buf : "?";
    // first three fields
    std::size_t n = 0, pos = 0;
    while (n < 3 && (pos = s.find(' ', pos + 1)) != std::string::npos) ++n;
    return s.substr(0, pos);
}

void print_rule(int n) {
    for (int i = 0; i < n; ++i) std::putchar('-');
    std::putchar('\n');
}

int run(int repeats) {
    const std::vector<Comparison> comps = comparisons();
    const PreparedModel& large = *large_model();
    std::printf(
        "large model: %s, %lld points, resolution %.6f m (prepared in %.1f "
        "s)\n",
        large.label.c_str(), static_cast<long long>(large.points.size()),
        large.resolution_m, large.prepare_s);
    if (const PreparedModel* b = bunny_model())
        std::printf("bunny: %s, %lld points, resolution %.6f m\n",
                    b->label.c_str(), static_cast<long long>(b->points.size()),
                    b->resolution_m);
    else
        std::printf(
            "bunny: bun_zipper.ply not found (ARTISAN_BUNNY_PLY): bunny rows "
            "skipped\n");
#ifndef ARTISAN_BENCH_WITH_PCL
    std::printf(
        "PCL 1.13 was not found when this was configured: PCL columns are "
        "empty\n");
#endif
    std::printf(
        "basis points: every %dth point; surface: all points; times: best of "
        "%d, "
        "interleaved; load average at start: %s\n\n",
        kPclBasisStride, repeats, load_average().c_str());

    struct Row {
        const Comparison* c;
        const PreparedModel* model;
        SpinImageParams artisan;
        PclSpinConfig pcl;
        ArtisanTime a1, a2;
        double pcl_images_per_s = 0, pcl_neighbours_per_image = 0,
               pcl_search_share = 0;
        double artisan_in_ball_per_image = 0;
        std::size_t images = 0;
    };
    std::vector<Row> rows;
#ifdef ARTISAN_BENCH_WITH_PCL
    std::map<const PreparedModel*, std::unique_ptr<PclSpinBench>> pcl_benches;
#endif
    for (const Comparison& c : comps) {
        const PreparedModel* model = c.model();
        Row row{&c, model, c.artisan(*model), c.pcl(*model), {}, {}};
        const OrientedPoints bases = every_kth(model->points, kPclBasisStride);
        row.images = std::size_t(bases.size());
        const SpinImageGenerator gen(model->points, row.artisan);
        // The runs of both libraries are interleaved, so a change of load on
        // this (shared) machine hits both alike; each figure is the best of
        // `repeats`.
        gen.compute_stack(bases, 1);  // warm-up: thread-local scratch, caches
        gen.compute_stack(bases, 2);
#ifdef ARTISAN_BENCH_WITH_PCL
        auto& pb = pcl_benches[model];
        if (!pb) pb = std::make_unique<PclSpinBench>(model->points);
        const std::vector<int> idx = every_kth_indices(
            std::size_t(model->points.size()), kPclBasisStride);
        double search_s = 0;
        row.pcl_neighbours_per_image =
            double(
                pb->count_neighbours(idx, row.pcl.search_radius_m, &search_s)) /
            double(idx.size());
        row.artisan_in_ball_per_image =
            double(pb->count_neighbours(
                idx, artisan_ball_radius_m(row.artisan.image_width_bins,
                                           row.artisan.bin_size_m))) /
            double(idx.size());
        pb->run(idx, row.pcl);  // warm-up
        double best = std::numeric_limits<double>::infinity();
#endif
        for (int r = 0; r < repeats; ++r) {
            time_artisan_once(gen, bases, 1, row.a1);
            time_artisan_once(gen, bases, 2, row.a2);
#ifdef ARTISAN_BENCH_WITH_PCL
            best = std::min(best, pb->run(idx, row.pcl).seconds);
#endif
        }
#ifdef ARTISAN_BENCH_WITH_PCL
        row.pcl_images_per_s = double(idx.size()) / best;
        row.pcl_search_share = search_s / best;
#endif
        rows.push_back(row);
        std::fprintf(stderr, "  measured %s\n", c.name.c_str());
    }

    // Table 1: throughput.
    std::printf("%-46s %7s %6s %12s %12s %12s %8s\n", "configuration", "points",
                "images", "artisan 1t", "artisan 2t", "PCL 1t", "1t/PCL");
    std::printf("%-46s %7s %6s %12s %12s %12s %8s\n", "", "", "", "images/s",
                "images/s", "images/s", "ratio");
    print_rule(109);
    for (const Row& r : rows) {
        std::printf("%-46s %7lld %6zu %12.0f %12.0f ", r.c->description.c_str(),
                    static_cast<long long>(r.model->points.size()), r.images,
                    r.a1.images_per_s, r.a2.images_per_s);
        if (r.pcl_images_per_s > 0)
            std::printf("%12.0f %7.2fx\n", r.pcl_images_per_s,
                        r.a1.images_per_s / r.pcl_images_per_s);
        else
            std::printf("%12s %8s\n", "-", "-");
    }

    // Table 2: parameters and neighbour visits.
    std::printf("\n%-46s %-22s %9s %9s %8s | %-30s %9s %8s %7s\n",
                "configuration", "artisan w x bin", "visits/im", "inball/im",
                "Mvis/s", "PCL W, radius, bin", "nbrs/im", "Mnbr/s", "search");
    print_rule(162);
    for (const Row& r : rows) {
        char a[64], p[64];
        std::snprintf(a, sizeof a, "%d x %.3f mm = %.1f mm",
                      r.artisan.image_width_bins, r.artisan.bin_size_m * 1e3,
                      r.artisan.image_width_bins * r.artisan.bin_size_m * 1e3);
        std::snprintf(p, sizeof p, "%d, %.2f mm, %.3f mm", r.pcl.image_width,
                      r.pcl.search_radius_m * 1e3, r.pcl.bin_m() * 1e3);
        std::printf(
            "%-46s %-22s %9.0f %9.0f %8.1f | %-30s %9.0f %8.1f %6.0f%%\n",
            r.c->description.c_str(), a, r.a1.visits_per_image,
            r.artisan_in_ball_per_image,
            r.a1.visits_per_image * r.a1.images_per_s * 1e-6, p,
            r.pcl_neighbours_per_image,
            r.pcl_neighbours_per_image * r.pcl_images_per_s * 1e-6,
            100.0 * r.pcl_search_share);
    }
    // Artisan alone, every point a basis (what `artisan` does for a model),
    // default parameters.
    {
        const SpinImageGenerator gen(large.points,
                                     default_params(large.resolution_m));
        const ArtisanTime t1 = time_artisan(gen, large.points, 1, repeats);
        const ArtisanTime t2 = time_artisan(gen, large.points, 2, repeats);
        std::printf(
            "\nartisan alone, %s, all %lld points as bases, defaults (%s):\n",
            large.label.c_str(), static_cast<long long>(large.points.size()),
            params_key(default_params(large.resolution_m)).c_str());
        std::printf(
            "  1 thread: %9.0f images/s, %6.1f M visits/s (%.0f "
            "visits/image)\n",
            t1.images_per_s, t1.images_per_s * t1.visits_per_image * 1e-6,
            t1.visits_per_image);
        std::printf("  2 threads: %8.0f images/s, %6.1f M visits/s\n",
                    t2.images_per_s,
                    t2.images_per_s * t2.visits_per_image * 1e-6);
    }
    std::printf(
        "\nvisits/im: points artisan examined per image (grid cells met by its "
        "query ball);\n"
        "inball/im: of those, points inside the ball of radius "
        "sqrt(w^2+(w/2)^2)*b (kd-tree "
        "count);\n"
        "nbrs/im: points PCL's radiusSearch returned per image; Mvis/s, "
        "Mnbr/s: millions per "
        "second\n"
        "on one thread; search: share of PCL's time spent in radiusSearch "
        "alone.\n");
    std::printf("load average at end: %s\n", load_average().c_str());
    return 0;
}

}  // namespace
}  // namespace artisan::bench

int main(int argc, char** argv) {
    int repeats = 3;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
            repeats = std::atoi(argv[++i]);
            if (repeats < 1) {
                std::fprintf(stderr, "spin_vs_pcl: --repeats must be >= 1\n");
                return 2;
            }
        } else {
            std::fprintf(stderr, "usage: spin_vs_pcl [--repeats N]\n");
            return 2;
        }
    }
    try {
        return artisan::bench::run(repeats);
    } catch (const artisan::Error& e) {
        std::fprintf(stderr, "spin_vs_pcl: %s\n", e.what());
        return 1;
    }
}
