#include "bench_inputs.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "artisan/core/error.h"
#include "artisan/import/import_mesh.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/edge_length_stats.h"
#include "artisan/mesh/remesh_isotropic.h"

#ifndef ARTISAN_BENCH_SAMPLES_DIR
#define ARTISAN_BENCH_SAMPLES_DIR "samples/models"
#endif
#ifndef ARTISAN_BENCH_BUNNY_PLY
#define ARTISAN_BENCH_BUNNY_PLY ""
#endif

namespace artisan::bench {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
        .count();
}

}  // namespace

std::filesystem::path samples_dir() {
    if (const char* env = std::getenv("ARTISAN_SAMPLES_DIR"); env && *env)
        return env;
    return ARTISAN_BENCH_SAMPLES_DIR;
}

std::vector<SampleModel> sample_models() {
    const std::filesystem::path path = samples_dir() / "models.json";
    std::ifstream in(path);
    if (!in)
        throw FormatError(path.string() +
                          ": cannot open the sample model list");
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw FormatError(path.string() + ": " + e.what());
    }
    if (!doc.is_array())
        throw FormatError(path.string() + ": expected a JSON array of models");
    std::vector<SampleModel> models;
    for (const auto& m : doc) {
        if (!m.contains("name") || !m.contains("file") || !m.contains("unit"))
            throw FormatError(path.string() +
                              ": a model lacks name, file or unit");
        models.push_back({m.at("name").get<std::string>(),
                          m.at("file").get<std::string>(),
                          m.at("unit").get<std::string>(),
                          m.value("unit_declared_by_file", false)});
    }
    return models;
}

SampleModel sample_model(const std::string& name) {
    for (auto& m : sample_models())
        if (m.name == name) return m;
    throw InputError("no sample model named '" + name + "' in " +
                     (samples_dir() / "models.json").string());
}

Mesh import_sample(const SampleModel& model) {
    import::ImportParams ip;
    ip.unit = model.unit;
    return import::import_mesh(samples_dir() / model.file, ip).mesh;
}

double mesh_resolution(const Mesh& mesh) {
    return edge_length_stats(mesh).median_m;
}

PreparedModel remeshed_sample(const SampleModel& model, int target_vertices) {
    const auto t0 = std::chrono::steady_clock::now();
    Mesh mesh = import_sample(model);
    RemeshParams rp;
    rp.target_vertices = target_vertices;
    RemeshResult r = remesh_isotropic(mesh, rp);
    PreparedModel out;
    out.label = model.file + " remeshed to ~" +
                std::to_string(target_vertices) + " vertices";
    out.points = make_oriented_points(r.mesh);
    out.resolution_m = r.after.median_m;
    out.prepare_s = seconds_since(t0);
    return out;
}

PreparedModel torus(int n, int m) {
    const auto t0 = std::chrono::steady_clock::now();
    const double major = 0.3, minor = 0.1;
    Points3 v(Eigen::Index(n) * m, 3);
    Faces3 f(Eigen::Index(n) * m * 2, 3);
    for (int i = 0; i < n; ++i) {
        const double u = 2 * M_PI * i / n;
        for (int j = 0; j < m; ++j) {
            const double a = 2 * M_PI * j / m, r = major + minor * std::cos(a);
            v.row(i * m + j) << r * std::cos(u), r * std::sin(u),
                minor * std::sin(a);
        }
    }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) {
            const int a = i * m + j, b = ((i + 1) % n) * m + j,
                      c = ((i + 1) % n) * m + (j + 1) % m,
                      d = i * m + (j + 1) % m;
            const Eigen::Index k = 2 * (Eigen::Index(i) * m + j);
            f.row(k) << a, b, c;
            f.row(k + 1) << a, c, d;
        }
    Mesh mesh = mesh_from_arrays(v, f);
    PreparedModel out;
    out.label =
        "torus R=0.3 m r=0.1 m, " + std::to_string(n) + "x" + std::to_string(m);
    out.points = make_oriented_points(mesh);
    out.resolution_m = mesh_resolution(mesh);
    out.prepare_s = seconds_since(t0);
    return out;
}

std::filesystem::path bunny_path() {
    if (const char* env = std::getenv("ARTISAN_BUNNY_PLY"); env && *env)
        return env;
    return ARTISAN_BENCH_BUNNY_PLY;
}

std::optional<PreparedModel> bunny() {
    const std::filesystem::path path = bunny_path();
    if (path.empty() || !std::filesystem::exists(path)) return std::nullopt;
    const auto t0 = std::chrono::steady_clock::now();
    import::ImportParams ip;
    ip.unit = "m";
    Mesh mesh = import::import_mesh(path, ip).mesh;
    PreparedModel out;
    out.label = path.filename().string();
    out.points = make_oriented_points(mesh);
    out.resolution_m = mesh_resolution(mesh);
    out.prepare_s = seconds_since(t0);
    return out;
}

OrientedPoints every_kth(const OrientedPoints& points, int k) {
    const std::vector<int> idx =
        every_kth_indices(std::size_t(points.size()), k);
    OrientedPoints out;
    out.points.resize(Eigen::Index(idx.size()), 3);
    out.normals.resize(Eigen::Index(idx.size()), 3);
    for (std::size_t i = 0; i < idx.size(); ++i) {
        out.points.row(Eigen::Index(i)) = points.points.row(idx[i]);
        out.normals.row(Eigen::Index(i)) = points.normals.row(idx[i]);
    }
    return out;
}

std::vector<int> every_kth_indices(std::size_t n, int k) {
    std::vector<int> idx;
    for (std::size_t i = 0; i < n; i += std::size_t(k)) idx.push_back(int(i));
    return idx;
}

}  // namespace artisan::bench
