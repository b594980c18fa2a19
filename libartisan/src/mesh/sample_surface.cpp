#include "artisan/mesh/sample_surface.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {

Points3 sample_surface(const Points3& V, const Faces3& F, double spacing_m,
                       Seed seed) {
    if (!(spacing_m > 0))
        throw InputError("sample_surface: spacing must be > 0, got " +
                         std::to_string(spacing_m));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int j = 0; j < 3; ++j)
            if (F(f, j) < 0 || F(f, j) >= V.rows())
                throw InputError("sample_surface: face " + std::to_string(f) +
                                 " has vertex index " +
                                 std::to_string(F(f, j)) + " out of range");
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double per_area = 1.0 / (spacing_m * spacing_m);
    std::vector<Eigen::Vector3d> out;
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
            out.push_back(a + s * (b - a) + t * (c - a));
        }
    }
    Points3 P(Eigen::Index(out.size()), 3);
    for (std::size_t i = 0; i < out.size(); ++i)
        P.row(Eigen::Index(i)) = out[i].transpose();
    return P;
}

}  // namespace artisan
