#include "artisan/pose/near_symmetries.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "artisan/core/error.h"

namespace artisan {

std::vector<double> turns_tried(const NearSymmetryParams& p) {
    if (!(p.step_deg > 0))
        throw InputError("near_symmetries: step must be > 0 degrees");
    std::vector<double> out;
    // Turns step, 2 step, ... below 360 degrees; those smaller than
    // min_turn_deg either way pass for any shape (they move points by about
    // the tolerance): they are the pose itself.
    for (int k = 1; k * p.step_deg < 360.0 - 1e-9; ++k) {
        const double deg = k * p.step_deg;
        if (std::min(deg, 360.0 - deg) >= p.min_turn_deg) out.push_back(deg);
    }
    return out;
}

std::optional<RevolutionAxis> revolution_axis(
    const std::vector<NearSymmetry>& symmetries, const NearSymmetryParams& p,
    double min_share) {
    const double tried = double(turns_tried(p).size());
    if (tried == 0) return std::nullopt;
    // Symmetries about one axis share its (bit-identical) direction.
    std::vector<std::pair<const NearSymmetry*, int>> axes;
    for (const auto& n : symmetries) {
        auto it = std::find_if(axes.begin(), axes.end(), [&](const auto& x) {
            return x.first->axis == n.axis;
        });
        if (it == axes.end())
            axes.push_back({&n, 1});
        else
            ++it->second;
    }
    for (const auto& [n, passed] : axes)
        if (double(passed) >= min_share * tried)
            return RevolutionAxis{n->centre, n->axis};
    return std::nullopt;
}

std::vector<NearSymmetry> near_symmetries(const Points3& samples,
                                          const KdTree& surface,
                                          double resolution_m,
                                          const NearSymmetryParams& p) {
    if (samples.rows() < 3)
        throw InputError("near_symmetries: " + std::to_string(samples.rows()) +
                         " surface samples; at least 3 are needed");
    if (!(resolution_m > 0))
        throw InputError("near_symmetries: resolution must be > 0");
    const Eigen::Vector3d c = samples.colwise().mean().transpose();
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (Eigen::Index i = 0; i < samples.rows(); ++i) {
        const Eigen::Vector3d e = samples.row(i).transpose() - c;
        C += e * e.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    // Probe points spread evenly over the sample order (which follows the
    // faces, so it covers the whole surface).
    const Eigen::Index n =
        std::min<Eigen::Index>(samples.rows(), std::max(1, p.probe_points));
    std::vector<Eigen::Vector3d> probe;
    for (Eigen::Index i = 0; i < n; ++i)
        probe.push_back(samples.row(i * samples.rows() / n).transpose());
    const double tol = p.tolerance_resolutions * resolution_m;
    std::vector<NearSymmetry> out;
    const std::vector<double> turns = turns_tried(p);
    for (int ax = 0; ax < 3; ++ax) {
        const Eigen::Vector3d a = eig.eigenvectors().col(ax).normalized();
        for (const double deg : turns) {
            Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
            S.linear() = Eigen::AngleAxisd(deg * M_PI / 180.0, a).matrix();
            S.translation() = c - S.linear() * c;
            const int need = int(std::ceil(p.min_share * double(n)));
            int landed = 0, missed = 0;
            for (const auto& q : probe) {
                const Neighbor nb = surface.nearest_within(S * q, tol);
                if (nb.index >= 0)
                    ++landed;
                else if (++missed > int(n) - need)
                    break;  // cannot reach min_share any more
            }
            if (landed < need) continue;
            const double share = double(landed) / double(n);
            out.push_back({S, a, c, deg, share, share >= p.exact_share});
        }
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const NearSymmetry& x, const NearSymmetry& y) {
                         return x.share > y.share;
                     });
    return out;
}

}  // namespace artisan
