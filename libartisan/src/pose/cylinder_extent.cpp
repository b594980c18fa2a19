// The seen run of a fitted cylinder's surface (pose/cylinder_extent.h).
#include "artisan/pose/cylinder_extent.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "artisan/core/error.h"

namespace artisan {

namespace {

/// The arc the angles span about the axis: 360 degrees less the largest gap
/// between neighbouring angles, degrees.
double arc_span_deg(std::vector<double>& angles) {
    if (angles.size() < 2) return 0;
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2 * M_PI - angles.back();
    for (std::size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
    return (2 * M_PI - gap) * 180 / M_PI;
}

}  // namespace

CylinderExtent cylinder_extent(const Points3& points, const Cylinder& c, double start_m,
                               double rms_m, const CylinderExtentParams& p) {
    if (!(c.radius_m > 0) || !std::isfinite(c.radius_m) || !c.axis.allFinite() ||
        !(c.axis.norm() > 0) || !c.centre.allFinite())
        throw InputError("cylinder_extent: the cylinder needs a finite centre, axis and a "
                         "positive radius");
    if (p.band_m < 0 || !(p.slice_fraction > 0) || !(p.min_arc_deg >= 0) || p.min_points < 1 ||
        p.max_gap_slices < 0)
        throw InputError("cylinder_extent: band_m >= 0, slice_fraction > 0, min_arc_deg >= 0, "
                         "min_points >= 1, max_gap_slices >= 0");
    const double r = c.radius_m;
    const double band =
        p.band_m > 0 ? p.band_m : std::min(r / 20, std::max(1e-3, 2.5 * std::max(0.0, rms_m)));
    const Eigen::Vector3d z = c.axis.normalized();
    const Eigen::Vector3d x = z.unitOrthogonal(), y = z.cross(x);
    const double slice = p.slice_fraction * r;
    // Each near point's slice and angle about the axis.
    std::map<long, std::vector<double>> angles;
    std::map<long, std::pair<double, double>> reach;  // the slice's points' axial min, max
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
        const Eigen::Vector3d d = points.row(i).transpose() - c.centre;
        if (!d.allFinite()) continue;
        const double t = d.dot(z);
        const Eigen::Vector3d radial = d - t * z;
        if (std::abs(radial.norm() - r) > band) continue;
        const long k = long(std::floor(t / slice));
        angles[k].push_back(std::atan2(radial.dot(y), radial.dot(x)));
        auto [it, fresh] = reach.try_emplace(k, t, t);
        if (!fresh) it->second = {std::min(it->second.first, t), std::max(it->second.second, t)};
    }
    std::map<long, bool> seen;
    for (auto& [k, a] : angles)
        seen[k] = int(a.size()) >= p.min_points && arc_span_deg(a) >= p.min_arc_deg;
    auto covered = [&](long k) {
        const auto it = seen.find(k);
        return it != seen.end() && it->second;
    };
    // The seen slice at start, else the nearest within half the length.
    const long s0 = long(std::floor(start_m / slice));
    long start = 0;
    bool found = false;
    const long reach_slices = long(std::ceil(0.5 * c.length_m / slice)) + 1;
    for (long off = 0; off <= reach_slices && !found; ++off)
        for (long k : {s0 - off, s0 + off})
            if (!found && covered(k)) {
                start = k;
                found = true;
            }
    CylinderExtent out;
    if (!found) return out;
    auto extend = [&](long from, int step) {
        long last = from;
        for (long k = from + step, gap = 0; gap <= p.max_gap_slices; k += step) {
            if (covered(k)) {
                last = k;
                gap = 0;
            } else {
                ++gap;
            }
        }
        return last;
    };
    const long lo = extend(start, -1), hi = extend(start, +1);
    out.from_m = reach.at(lo).first;
    out.to_m = reach.at(hi).second;
    out.slices = int(hi - lo + 1);
    for (long k = lo; k <= hi; ++k) out.covered += covered(k);
    return out;
}

}  // namespace artisan
