// library_variants --samples DIR --count N --out DIR [--seed S]: a generated
// model library for the scaling benchmark (scripts/run-library-scaling.sh).
// The first models are the samples of DIR/models.json; the others are
// parametric variants of the kinds an industrial site holds:
//   spool    a straight pipe with a flange at each end (surface of revolution)
//   reducer  two pipes of different diameter joined by a cone, flanged
//   capsule  a vessel: a cylinder with hemispherical heads
//   bend     an elbow: a pipe swept along an arc of 45 to 135 degrees
//   <sample>_s  a sample stretched along its three axes (a valve, flange,
//            tee, pump, fan of another size and proportion), each axis by
//            a factor in 0.6-1.7, at least one of them 15 % or more off 1
// Each is written as a binary PLY in metres with a manifest (variants.json)
// naming its kind and parameters. The same seed gives the same files, and
// the first n models of a larger count are those of count n.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "artisan/core/error.h"
#include "artisan/mesh/mesh_io.h"
#include "eval_library.h"

namespace {

using namespace artisan;
using nlohmann::json;

struct Soup {
    std::vector<Eigen::Vector3d> v;
    std::vector<Eigen::Vector3i> f;
    /// Binary PLY (write_ply: x y z as little-endian doubles). assimp 5.2
    /// misreads a binary PLY whose first vertex starts with a '\n' or '\r'
    /// byte (its header reader eats it), so such a vertex is swapped with
    /// another first.
    void write(const std::filesystem::path& path) const {
        Soup s = *this;
        auto bad = [](const Eigen::Vector3d& p) {
            // The first byte of a little-endian double: its lowest.
            const auto b = std::bit_cast<std::uint64_t>(p.x()) & 0xffu;
            return b == '\n' || b == '\r';
        };
        if (bad(s.v.front())) {
            std::size_t j = 1;
            while (j < s.v.size() && bad(s.v[j])) ++j;
            std::swap(s.v.front(), s.v[j]);
            for (auto& f : s.f)
                for (int c = 0; c < 3; ++c) {
                    if (f[c] == 0)
                        f[c] = int(j);
                    else if (f[c] == int(j))
                        f[c] = 0;
                }
        }
        s.write_as_is(path);
    }
    void write_as_is(const std::filesystem::path& path) const {
        Points3 P(Eigen::Index(v.size()), 3);
        Faces3 F(Eigen::Index(f.size()), 3);
        for (std::size_t i = 0; i < v.size(); ++i) P.row(Eigen::Index(i)) = v[i].transpose();
        for (std::size_t i = 0; i < f.size(); ++i) F.row(Eigen::Index(i)) = f[i].transpose();
        write_ply(path, P, F);
    }
};

/// A closed surface of revolution about z of the profile (r, z), which
/// starts and ends on the axis (r = 0), `n` segments around.
Soup revolve(const std::vector<Eigen::Vector2d>& profile, int n) {
    Soup s;
    const int m = int(profile.size());
    s.v.emplace_back(0, 0, profile.front().y());
    for (int i = 1; i + 1 < m; ++i)
        for (int j = 0; j < n; ++j) {
            const double a = 2 * std::numbers::pi * j / n;
            s.v.emplace_back(profile[std::size_t(i)].x() * std::cos(a),
                             profile[std::size_t(i)].x() * std::sin(a), profile[std::size_t(i)].y());
        }
    s.v.emplace_back(0, 0, profile.back().y());
    const int top = int(s.v.size()) - 1, rings = m - 2;
    auto at = [&](int ring, int j) { return 1 + ring * n + (j % n); };
    for (int j = 0; j < n; ++j) s.f.emplace_back(0, at(0, j + 1), at(0, j));
    for (int r = 0; r + 1 < rings; ++r)
        for (int j = 0; j < n; ++j) {
            s.f.emplace_back(at(r, j), at(r, j + 1), at(r + 1, j + 1));
            s.f.emplace_back(at(r, j), at(r + 1, j + 1), at(r + 1, j));
        }
    for (int j = 0; j < n; ++j) s.f.emplace_back(top, at(rings - 1, j), at(rings - 1, j + 1));
    return s;
}

/// A pipe of radius r swept along an arc of radius R over `deg` degrees in
/// the xy plane, its ends capped.
Soup bend(double r, double R, double deg, int n, int steps) {
    Soup s;
    for (int i = 0; i <= steps; ++i) {
        const double t = deg * std::numbers::pi / 180 * i / steps;
        const Eigen::Vector3d c(R * std::cos(t), R * std::sin(t), 0);
        const Eigen::Vector3d out(std::cos(t), std::sin(t), 0), up(0, 0, 1);
        for (int j = 0; j < n; ++j) {
            const double a = 2 * std::numbers::pi * j / n;
            s.v.push_back(c + r * (std::cos(a) * out + std::sin(a) * up));
        }
    }
    auto at = [&](int i, int j) { return i * n + (j % n); };
    for (int i = 0; i < steps; ++i)
        for (int j = 0; j < n; ++j) {
            s.f.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            s.f.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    const double t1 = deg * std::numbers::pi / 180;
    s.v.emplace_back(R, 0, 0);
    const int c0 = int(s.v.size()) - 1;
    s.v.emplace_back(R * std::cos(t1), R * std::sin(t1), 0);
    const int c1 = int(s.v.size()) - 1;
    // Each cap crosses the tube's end edges the other way round.
    for (int j = 0; j < n; ++j) {
        s.f.emplace_back(c0, at(0, j), at(0, j + 1));
        s.f.emplace_back(c1, at(steps, j + 1), at(steps, j));
    }
    return s;
}

/// Faces flipped when the enclosed volume is negative (inward).
void orient_outward(Soup& s) {
    double vol = 0;
    for (const auto& f : s.f)
        vol += s.v[std::size_t(f[0])].dot(s.v[std::size_t(f[1])].cross(s.v[std::size_t(f[2])]));
    if (vol < 0)
        for (auto& f : s.f) std::swap(f[1], f[2]);
}

struct Generator {
    std::mt19937_64 rng;
    double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
    double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"a generated model library for the scaling benchmark: the samples, then "
                 "parametric variants (binary PLY in metres, variants.json)"};
    std::string samples = ARTISAN_SAMPLES_DIR "/models", out;
    int count = 100;
    std::uint64_t seed = 1;
    app.add_option("--samples", samples, "directory with models.json")->capture_default_str();
    app.add_option("--count", count, "models in all")->check(CLI::Range(1, 100000))->required();
    app.add_option("--out", out, "output directory")->required();
    app.add_option("--seed", seed, "seed of the parameters")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    try {
        std::filesystem::create_directories(out);
        const auto entries = eval::read_manifest(samples);
        std::vector<eval::ManifestEntry> models;
        for (const auto& e : entries)
            if (e.role == "model") models.push_back(e);
        std::vector<Mesh> meshes;
        for (const auto& e : models) meshes.push_back(eval::import_entry(samples, e));
        json manifest = json::array();
        const char* kinds[] = {"spool", "reducer", "capsule", "bend", "sample"};
        for (int i = 0; i < count; ++i) {
            json item;
            std::string name;
            Soup s;
            if (i < int(models.size())) {
                name = models[std::size_t(i)].name;
                item = {{"kind", "sample"}, {"of", name}};
                const Mesh& m = meshes[std::size_t(i)];
                for (auto v : m.vertices()) s.v.push_back(Eigen::Vector3d(m.point(v).data()));
                for (auto f : m.faces()) {
                    Eigen::Vector3i t;
                    int c = 0;
                    for (auto v : m.fv_range(f)) t[c++] = v.idx();
                    s.f.push_back(t);
                }
            } else {
                // Every variant draws the same number of values, whatever
                // its kind, so that model i does not depend on the count.
                Generator local{std::mt19937_64(seed * 1000003u + std::uint64_t(i))};
                const std::string kind = kinds[local.rng() % 5];
                name = fmt::format("{}_{:04d}", kind, i);
                const double r = local.log_uniform(0.03, 0.20);
                if (kind == "spool") {
                    const double L = r * local.uniform(3, 10), rf = r * local.uniform(1.4, 1.9),
                                 tf = r * local.uniform(0.15, 0.35);
                    s = revolve({{0, 0}, {rf, 0}, {rf, tf}, {r, tf}, {r, L - tf}, {rf, L - tf},
                                 {rf, L}, {0, L}},
                                64);
                    item = {{"kind", kind}, {"radius_m", r}, {"length_m", L},
                            {"flange_radius_m", rf}, {"flange_thickness_m", tf}};
                } else if (kind == "reducer") {
                    const double r2 = r * local.uniform(0.45, 0.75), L1 = r * local.uniform(1.5, 4),
                                 Lc = r * local.uniform(0.8, 2), L2 = r * local.uniform(1.5, 4),
                                 rf = r * 1.5, tf = r * 0.25;
                    s = revolve({{0, 0}, {rf, 0}, {rf, tf}, {r, tf}, {r, L1}, {r2, L1 + Lc},
                                 {r2, L1 + Lc + L2}, {0, L1 + Lc + L2}},
                                64);
                    item = {{"kind", kind}, {"radius_m", r}, {"small_radius_m", r2},
                            {"length_m", L1 + Lc + L2}};
                } else if (kind == "capsule") {
                    const double R = r * local.uniform(1.5, 3), L = R * local.uniform(1, 3);
                    std::vector<Eigen::Vector2d> p{{0, -R}};
                    for (int k = 1; k < 12; ++k) {
                        const double a = -std::numbers::pi / 2 + std::numbers::pi / 2 * k / 12;
                        p.emplace_back(R * std::cos(a), R * std::sin(a));
                    }
                    for (int k = 0; k <= 12; ++k) {
                        const double a = std::numbers::pi / 2 * k / 12;
                        p.emplace_back(R * std::cos(a), L + R * std::sin(a));
                    }
                    p.back() = {0, L + R};
                    s = revolve(p, 64);
                    item = {{"kind", kind}, {"radius_m", R}, {"length_m", L + 2 * R}};
                } else if (kind == "bend") {
                    const double R = r * local.uniform(1.5, 3.5), deg = local.uniform(45, 135);
                    s = bend(r, R, deg, 48, 48);
                    item = {{"kind", kind}, {"radius_m", r}, {"bend_radius_m", R},
                            {"angle_deg", deg}};
                } else {
                    const std::size_t k = std::size_t(local.rng() % models.size());
                    Eigen::Vector3d f;
                    do {
                        for (int a = 0; a < 3; ++a) f[a] = local.log_uniform(0.6, 1.7);
                    } while ((f.array().log().abs() < std::log(1.15)).all());
                    name = fmt::format("{}_s{:04d}", models[k].name, i);
                    const Mesh& m = meshes[k];
                    for (auto v : m.vertices())
                        s.v.push_back(Eigen::Vector3d(m.point(v).data()).cwiseProduct(f));
                    for (auto fh : m.faces()) {
                        Eigen::Vector3i t;
                        int c = 0;
                        for (auto v : m.fv_range(fh)) t[c++] = v.idx();
                        s.f.push_back(t);
                    }
                    item = {{"kind", "stretched"}, {"of", models[k].name},
                            {"factors", {f.x(), f.y(), f.z()}}};
                }
                orient_outward(s);
            }
            item["name"] = name;
            item["file"] = name + ".ply";
            s.write(std::filesystem::path(out) / (name + ".ply"));
            manifest.push_back(item);
        }
        std::ofstream(std::filesystem::path(out) / "variants.json") << manifest.dump(1) << "\n";
        std::cerr << fmt::format("wrote {} models to {}\n", count, out);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "library_variants: " << e.what() << "\n";
        return 1;
    }
}
