#include "artisan/match/ring_correspondences.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace artisan {
namespace {

// A fixed frame (e1, e2) perpendicular to the axis.
void perpendicular_frame(const Eigen::Vector3d& a, Eigen::Vector3d& e1,
                         Eigen::Vector3d& e2) {
    const Eigen::Vector3d t = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                                                    : Eigen::Vector3d::UnitY();
    e1 = (t - t.dot(a) * a).normalized();
    e2 = a.cross(e1);
}

// d_gc of one direction: x seen from basis b, scene against model.
double one_way(const Eigen::Vector3d& pb, const Eigen::Vector3d& nb,
               const Eigen::Vector3d& px, const Eigen::Vector3d& qb,
               const Eigen::Vector3d& ub, const Eigen::Vector3d& qx) {
    const Eigen::Vector2d ss = spin_map(pb, nb, px), sm = spin_map(qb, ub, qx);
    const double L = 0.5 * (sm.norm() + ss.norm());
    if (!(L > 0)) return std::numeric_limits<double>::infinity();
    return (sm - ss).norm() / L;
}

}  // namespace

std::vector<RingPoint> ring_points(const RevolutionAxis& ax,
                                   const OrientedPoints& model) {
    Eigen::Vector3d e1, e2;
    perpendicular_frame(ax.axis, e1, e2);
    std::vector<RingPoint> out(static_cast<std::size_t>(model.size()));
    for (Eigen::Index i = 0; i < model.size(); ++i) {
        const Eigen::Vector3d v = model.points.row(i).transpose() - ax.centre;
        const Eigen::Vector3d n = model.normals.row(i).transpose();
        RingPoint& R = out[std::size_t(i)];
        R.z = v.dot(ax.axis);
        const double x = v.dot(e1), y = v.dot(e2);
        R.r = std::hypot(x, y);
        R.phi = std::atan2(y, x);
        const Eigen::Vector3d er =
            R.r > 1e-12 ? Eigen::Vector3d((x * e1 + y * e2) / R.r) : e1;
        const Eigen::Vector3d et = ax.axis.cross(er);
        R.nr = n.dot(er);
        R.nt = n.dot(et);
        R.nz = n.dot(ax.axis);
    }
    return out;
}

Eigen::Isometry3d turn_about(const RevolutionAxis& ax, double rad) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(rad, ax.axis).matrix();
    T.translation() = ax.centre - T.linear() * ax.centre;
    return T;
}

void ring_point_towards(const RevolutionAxis& ax, const RingPoint& m,
                        const Eigen::Vector3d& q, Eigen::Vector3d& point,
                        Eigen::Vector3d& normal) {
    const Eigen::Vector3d v = q - ax.centre;
    Eigen::Vector3d rad = v - v.dot(ax.axis) * ax.axis;
    const double rn = rad.norm();
    if (rn > 1e-12)
        rad /= rn;
    else {
        Eigen::Vector3d e2;
        perpendicular_frame(ax.axis, rad, e2);
    }
    const Eigen::Vector3d tan = ax.axis.cross(rad);
    point = ax.centre + m.r * rad + m.z * ax.axis;
    normal = m.nr * rad + m.nt * tan + m.nz * ax.axis;
}

double consistency_distance(
    const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
    const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
    const Eigen::Vector3d& q1, const Eigen::Vector3d& u1,
    const Eigen::Vector3d& q2, const Eigen::Vector3d& u2) {
    return std::max(one_way(p2, n2, p1, q2, u2, q1),
                    one_way(p1, n1, p2, q1, u1, q2));
}

RingConsistency ring_consistency(const Eigen::Vector3d& p1,
                                 const Eigen::Vector3d& n1,
                                 const Eigen::Vector3d& p2,
                                 const Eigen::Vector3d& n2, const RingPoint& m1,
                                 const RingPoint& m2, double give_up_above) {
    // In the frame where m1 lies at angle 0: m1 = (r1, 0, z1) and m2 turned
    // to angle theta from it, m2' = (r2 cos, r2 sin, z2);
    // |m1 - m2'|^2 = r1^2 + r2^2 - 2 r1 r2 cos(theta) + (z1 - z2)^2.
    const double d2 = (p1 - p2).squaredNorm(), dz = m1.z - m2.z;
    {
        // The model distance can be anything from |r1 - r2| to r1 + r2 (with
        // dz); d_gc >= |dm - ds| / ((dm + ds) / 2) for the nearest dm.
        const double ds = std::sqrt(d2);
        const double lo = std::hypot(m1.r - m2.r, dz),
                     hi = std::hypot(m1.r + m2.r, dz);
        const double dm = std::clamp(ds, lo, hi);
        const double L = 0.5 * (dm + ds);
        if (L > 0) {
            const double bound = std::abs(dm - ds) / L;
            if (bound > give_up_above) return {bound, 0.0};
        }
    }
    double c = 1, s = 0;
    if (m1.r * m2.r > 1e-12)
        c = std::clamp(
            (m1.r * m1.r + m2.r * m2.r + dz * dz - d2) / (2 * m1.r * m2.r),
            -1.0, 1.0);
    s = std::sqrt(std::max(0.0, 1 - c * c));
    const Eigen::Vector3d q1(m1.r, 0, m1.z), u1(m1.nr, m1.nt, m1.nz);
    RingConsistency best{std::numeric_limits<double>::infinity(), 0.0};
    for (int sign = -1; sign <= 1; sign += 2) {
        const double sn = sign * s;
        const Eigen::Vector3d q2(m2.r * c, m2.r * sn, m2.z),
            u2(m2.nr * c - m2.nt * sn, m2.nr * sn + m2.nt * c, m2.nz);
        const double d = consistency_distance(p1, n1, p2, n2, q1, u1, q2, u2);
        if (d < best.distance) best = {d, m1.phi + std::atan2(sn, c) - m2.phi};
        if (s == 0) break;
    }
    return best;
}

std::vector<PointCorrespondence> filter_ring_correspondences(
    const std::vector<PointCorrespondence>& list, const OrientedPoints& scene,
    const std::vector<RingPoint>& rings, const CorrespondenceParams& params) {
    const double T = params.consistency_threshold;
    return filter_by_consistency(
        list, params,
        [&](const PointCorrespondence& a, const PointCorrespondence& b) {
            return ring_consistency(scene.points.row(a.scene).transpose(),
                                    scene.normals.row(a.scene).transpose(),
                                    scene.points.row(b.scene).transpose(),
                                    scene.normals.row(b.scene).transpose(),
                                    rings[std::size_t(a.model_point)],
                                    rings[std::size_t(b.model_point)], T)
                       .distance < T;
        });
}

}  // namespace artisan
