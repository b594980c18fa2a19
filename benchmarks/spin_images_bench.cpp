// Spin image throughput (Google Benchmark). Fixed inputs, no random choices,
// nothing asserted.
//
//   SpinStack/pump50k/all_bases/threads:T   every vertex of pump.dae remeshed
//   to ~50k vertices,
//                                            SpinImageParams defaults (w 15, b
//                                            = median edge, 60 deg),
//                                            compute_stack(bases, T), T = 1, 2
//   SpinStack/torus50k/all_bases/threads:T   the same on a 316 x 158 torus (no
//   files, no CGAL) SamplePipeline/<model>                   import + remesh to
//   ~3000 vertices + normals + spin
//                                            stack of every vertex, defaults,
//                                            all cores, per model of
//                                            samples/models/models.json
//   Compare/<comparison>/artisan/threads:T   every 10th point as basis, all
//   points as surface Compare/<comparison>/pcl pcl::SpinImageEstimation on the
//   same points, one
//                                            core (PCL 1.13 only); see
//                                            pcl_spin.h for the mapping
//
// After the runs the program prints artisan(1 thread) / PCL images/s for every
// comparison. Counters: images_per_s and visits_per_s are rates over wall time;
// visits are the neighbour points looked at (artisan:
// SpinImageGenerator::last_visits(), the points in the grid cells met by the
// query ball; PCL: the points radiusSearch returned).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "artisan/core/error.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/remesh_isotropic.h"
#include "artisan/spin/compute_spin_images.h"
#include "spin_configs.h"

namespace artisan::bench {
namespace {

using Clock = std::chrono::steady_clock;

// Last measured images/s of each Compare/... run, for the ratio summary.
std::map<std::string, double> g_artisan_1t_rate, g_pcl_rate;

const PreparedModel* torus_model() {
    static const PreparedModel m = torus(316, 158);  // 49928 vertices
    return &m;
}

using ModelGetter = const PreparedModel* (*)();
using ParamsGetter = SpinImageParams (*)(const PreparedModel&);

SpinImageParams defaults_of(const PreparedModel& m) {
    return default_params(m.resolution_m);
}

void spin_stack(benchmark::State& state, ModelGetter get_model,
                ParamsGetter get_params, int stride, int threads) {
    const PreparedModel* model = get_model();
    const SpinImageParams params = get_params(*model);
    const OrientedPoints bases =
        stride == 1 ? model->points : every_kth(model->points, stride);
    const SpinImageGenerator gen(model->points, params);
    std::size_t visits = 0;
    for (auto _ : state) {
        SpinStack stack = gen.compute_stack(bases, threads);
        benchmark::DoNotOptimize(stack.data());
        benchmark::ClobberMemory();
        visits += gen.last_visits();
    }
    const double images = double(state.iterations()) * double(bases.size());
    state.counters["images_per_s"] =
        benchmark::Counter(images, benchmark::Counter::kIsRate);
    state.counters["visits_per_s"] =
        benchmark::Counter(double(visits), benchmark::Counter::kIsRate);
    state.counters["visits_per_image"] = double(visits) / images;
    state.counters["points"] = double(model->points.size());
    state.counters["images"] = double(bases.size());
    state.SetLabel(model->label + ", " + params_key(params));
}

#ifdef ARTISAN_BENCH_WITH_PCL
void pcl_spin(benchmark::State& state, const Comparison* c) {
    const PreparedModel* model = c->model();
    const PclSpinConfig cfg = c->pcl(*model);
    const std::vector<int> basis =
        every_kth_indices(std::size_t(model->points.size()), kPclBasisStride);
    static std::map<const PreparedModel*, std::unique_ptr<PclSpinBench>>
        benches;
    auto& bench = benches[model];
    if (!bench) bench = std::make_unique<PclSpinBench>(model->points);
    const std::size_t neighbours =
        bench->count_neighbours(basis, cfg.search_radius_m);
    double checksum = 0;
    for (auto _ : state) {
        PclSpinRun r = bench->run(basis, cfg);
        state.SetIterationTime(r.seconds);  // compute() alone
        checksum += r.sum_of_all_bins;
    }
    benchmark::DoNotOptimize(checksum);
    const double images = double(state.iterations()) * double(basis.size());
    state.counters["images_per_s"] =
        benchmark::Counter(images, benchmark::Counter::kIsRate);
    state.counters["visits_per_s"] =
        benchmark::Counter(double(neighbours) * double(state.iterations()),
                           benchmark::Counter::kIsRate);
    state.counters["visits_per_image"] =
        double(neighbours) / double(basis.size());
    state.counters["points"] = double(model->points.size());
    state.counters["images"] = double(basis.size());
    char label[160];
    std::snprintf(label, sizeof label,
                  "PCL W=%d radius=%.6fm bin=%.6fm cos=%.3f Histogram<%d>",
                  cfg.image_width, cfg.search_radius_m, cfg.bin_m(),
                  cfg.support_angle_cos, cfg.histogram_size());
    state.SetLabel(label);
}
#endif

void sample_pipeline(benchmark::State& state, SampleModel model) {
    double import_s = 0, remesh_s = 0, normals_s = 0, spin_s = 0;
    std::size_t vertices = 0;
    for (auto _ : state) {
        auto t0 = Clock::now();
        Mesh mesh = import_sample(model);
        auto t1 = Clock::now();
        RemeshResult r =
            remesh_isotropic(mesh, RemeshParams{});  // ~3000 vertices
        auto t2 = Clock::now();
        OrientedPoints pts = make_oriented_points(r.mesh);
        auto t3 = Clock::now();
        SpinImageGenerator gen(pts, default_params(r.after.median_m));
        SpinStack stack = gen.compute_stack(pts);  // all cores
        auto t4 = Clock::now();
        benchmark::DoNotOptimize(stack.data());
        import_s += std::chrono::duration<double>(t1 - t0).count();
        remesh_s += std::chrono::duration<double>(t2 - t1).count();
        normals_s += std::chrono::duration<double>(t3 - t2).count();
        spin_s += std::chrono::duration<double>(t4 - t3).count();
        vertices = std::size_t(pts.size());
    }
    const double n = double(state.iterations());
    state.counters["import_s"] = import_s / n;
    state.counters["remesh_s"] = remesh_s / n;
    state.counters["normals_s"] = normals_s / n;
    state.counters["spin_s"] = spin_s / n;
    state.counters["points"] = double(vertices);
    state.SetLabel(model.file + " (" + model.unit + ")");
}

/// Console output plus the images/s of the Compare/... runs, for the ratio
/// summary.
class RecordingReporter : public benchmark::ConsoleReporter {
public:
    explicit RecordingReporter(OutputOptions options)
        : ConsoleReporter(options) {}
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& run : runs) {
            const std::string name = run.benchmark_name();
            auto it = run.counters.find("images_per_s");
            if (it == run.counters.end() || name.rfind("Compare/", 0) != 0)
                continue;
            if (auto k = name.find("/artisan/threads:1/");
                k != std::string::npos)
                g_artisan_1t_rate[name.substr(8, k - 8)] = it->second.value;
            else if (auto k2 = name.rfind("/pcl/"); k2 != std::string::npos)
                g_pcl_rate[name.substr(8, k2 - 8)] = it->second.value;
        }
        ConsoleReporter::ReportRuns(runs);
    }
};

void register_all() {
    for (int t : {1, 2})
        benchmark::RegisterBenchmark(
            ("SpinStack/pump50k/all_bases/threads:" + std::to_string(t))
                .c_str(),
            spin_stack, large_model, defaults_of, 1, t)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    for (int t : {1, 2})
        benchmark::RegisterBenchmark(
            ("SpinStack/torus50k/all_bases/threads:" + std::to_string(t))
                .c_str(),
            spin_stack, torus_model, defaults_of, 1, t)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);

    for (const SampleModel& m : sample_models())
        benchmark::RegisterBenchmark(("SamplePipeline/" + m.name).c_str(),
                                     sample_pipeline, m)
            ->UseRealTime()
            ->Unit(benchmark::kSecond)
            ->MinTime(0.3);

    static const std::vector<Comparison> comps = comparisons();
    if (!bunny_available())
        std::fprintf(
            stderr,
            "%s not found (set ARTISAN_BUNNY_PLY or the CMake cache variable "
            "ARTISAN_BENCH_BUNNY_PLY): the bunny rows are skipped\n",
            bunny_path().string().c_str());
    for (const Comparison& c : comps) {
        for (int t : {1, 2})
            benchmark::RegisterBenchmark(
                ("Compare/" + c.name + "/artisan/threads:" + std::to_string(t))
                    .c_str(),
                spin_stack, c.model, c.artisan, kPclBasisStride, t)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
#ifdef ARTISAN_BENCH_WITH_PCL
        benchmark::RegisterBenchmark(("Compare/" + c.name + "/pcl").c_str(),
                                     pcl_spin, &c)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
#endif
    }
#ifndef ARTISAN_BENCH_WITH_PCL
    std::fprintf(
        stderr,
        "PCL 1.13 was not found at configure time: the Compare/*/pcl runs are "
        "not built (install libpcl-dev and reconfigure)\n");
#endif
}

}  // namespace
}  // namespace artisan::bench

int main(int argc, char** argv) {
    using namespace artisan::bench;
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    try {
        register_all();
    } catch (const artisan::Error& e) {
        std::fprintf(stderr, "spin_images_bench: %s\n", e.what());
        return 1;
    }
    // Colour only on a terminal (the custom reporter does not see
    // --benchmark_color).
    RecordingReporter reporter(isatty(STDOUT_FILENO)
                                   ? benchmark::ConsoleReporter::OO_ColorTabular
                                   : benchmark::ConsoleReporter::OO_Tabular);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    if (!g_pcl_rate.empty()) {
        std::printf(
            "\nartisan (1 thread) / PCL SpinImageEstimation (1 core), "
            "images/s:\n");
        for (const auto& [key, pcl] : g_pcl_rate) {
            auto it = g_artisan_1t_rate.find(key);
            if (it == g_artisan_1t_rate.end()) continue;
            std::printf("  %-48s %10.0f / %10.0f = %6.2fx\n", key.c_str(),
                        it->second, pcl, it->second / pcl);
        }
    }
    benchmark::Shutdown();
    return 0;
}
