#include "artisan/mesh/sample_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {
namespace {

/// Calls emit(f, s, t) for each sample: face f at barycentric (1-s-t, s, t).
template <class Emit>
void for_each_sample(const Points3& V, const Faces3& F, double spacing_m, Seed seed,
                     const char* who, Emit emit) {
    if (!(spacing_m > 0))
        throw InputError(std::string(who) + ": spacing must be > 0, got " +
                         std::to_string(spacing_m));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int j = 0; j < 3; ++j)
            if (F(f, j) < 0 || F(f, j) >= V.rows())
                throw InputError(std::string(who) + ": face " + std::to_string(f) +
                                 " has vertex index " + std::to_string(F(f, j)) +
                                 " out of range");
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double per_area = 1.0 / (spacing_m * spacing_m);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Eigen::Vector3d a = V.row(F(f, 0)).transpose(),
                              b = V.row(F(f, 1)).transpose(),
                              c = V.row(F(f, 2)).transpose();
        const double area = 0.5 * (b - a).cross(c - a).norm();
        const int n = int(std::floor(area * per_area + u(rng)));
        for (int i = 0; i < n; ++i) {
            double s = u(rng), t = u(rng);
            if (s + t > 1) {
                s = 1 - s;
                t = 1 - t;
            }
            emit(f, s, t);
        }
    }
}

}  // namespace

Points3 sample_surface(const Points3& V, const Faces3& F, double spacing_m,
                       Seed seed) {
    std::vector<Eigen::Vector3d> out;
    for_each_sample(V, F, spacing_m, seed, "sample_surface",
                    [&](Eigen::Index f, double s, double t) {
                        const Eigen::Vector3d a = V.row(F(f, 0)).transpose();
                        out.push_back(a + s * (V.row(F(f, 1)).transpose() - a) +
                                      t * (V.row(F(f, 2)).transpose() - a));
                    });
    Points3 P(Eigen::Index(out.size()), 3);
    for (std::size_t i = 0; i < out.size(); ++i)
        P.row(Eigen::Index(i)) = out[i].transpose();
    return P;
}

OrientedPoints sample_oriented_surface(const OrientedPoints& V, const Faces3& F,
                                       double spacing_m, Seed seed) {
    if (V.normals.rows() != V.points.rows())
        throw InputError("sample_oriented_surface: points and normals differ in number");
    std::vector<Eigen::Vector3d> p, n;
    for_each_sample(
        V.points, F, spacing_m, seed, "sample_oriented_surface",
        [&](Eigen::Index f, double s, double t) {
            const double w[3] = {1.0 - s - t, s, t};
            Eigen::Vector3d x = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
            for (int j = 0; j < 3; ++j) {
                x += w[j] * V.points.row(F(f, j)).transpose();
                m += w[j] * V.normals.row(F(f, j)).transpose();
            }
            // Opposed vertex normals (a sharp fold) can cancel: then the
            // nearest vertex's normal.
            if (m.norm() < 1e-6) {
                const int j = int(std::max_element(w, w + 3) - w);
                m = V.normals.row(F(f, j)).transpose();
            }
            p.push_back(x);
            n.push_back(m.normalized());
        });
    OrientedPoints out;
    out.points.resize(Eigen::Index(p.size()), 3);
    out.normals.resize(Eigen::Index(p.size()), 3);
    for (std::size_t i = 0; i < p.size(); ++i) {
        out.points.row(Eigen::Index(i)) = p[i].transpose();
        out.normals.row(Eigen::Index(i)) = n[i].transpose();
    }
    return out;
}

}  // namespace artisan
