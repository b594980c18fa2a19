#include "artisan/registration/pose_graph.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>

#include "artisan/core/error.h"

namespace artisan {
namespace {

void check_edges(int views, const std::vector<PoseGraphEdge>& edges) {
    for (std::size_t e = 0; e < edges.size(); ++e) {
        const PoseGraphEdge& E = edges[e];
        if (E.a < 0 || E.a >= views || E.b < 0 || E.b >= views || E.a == E.b)
            throw InputError(fmt::format(
                "pose graph: edge {} joins views {} and {}, of {} views", e, E.a,
                E.b, views));
        if (!(E.sigma_m > 0) || !(E.sigma_rad > 0))
            throw InputError(fmt::format(
                "pose graph: edge {} ({}-{}) needs sigma_m and sigma_rad > 0", e,
                E.a, E.b));
    }
}

/// X exp(delta): delta = (rotation vector, translation) in X's own frame.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& X,
                            const Eigen::Matrix<double, 6, 1>& d) {
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d w = d.head<3>();
    if (w.norm() > 0) D.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    D.translation() = d.tail<3>();
    return X * D;
}

/// The weighted residual of one edge: (X_a T_ab)^-1 X_b should be the
/// identity.
Eigen::Matrix<double, 6, 1> residual(const PoseGraphEdge& E,
                                     const Eigen::Isometry3d& Xa,
                                     const Eigen::Isometry3d& Xb) {
    const Eigen::Isometry3d err = (Xa * E.b_to_a).inverse() * Xb;
    const Eigen::AngleAxisd aa(err.linear());
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = aa.angle() * aa.axis();
    e.tail<3>() = err.translation();
    if (E.information) {
        // r^T r = e^T I e: r = L^T e with I = L L^T (LDLT for a
        // semi-definite I: r = sqrt(D) L^T P e).
        const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(*E.information);
        const Eigen::Matrix<double, 6, 1> pe = ldlt.transpositionsP() * e;
        const Eigen::Matrix<double, 6, 1> lt = ldlt.matrixU() * pe;
        return ldlt.vectorD().cwiseMax(0.0).cwiseSqrt().cwiseProduct(lt);
    }
    e.head<3>() /= E.sigma_rad;
    e.tail<3>() /= E.sigma_m;
    return e;
}

/// How far the poses X leave edge E: the motion of view b's frame between
/// where E puts it (from view a) and where X does.
Eigen::Isometry3d edge_error(const PoseGraphEdge& E, const std::vector<Eigen::Isometry3d>& X) {
    return (X[std::size_t(E.a)] * E.b_to_a).inverse() * X[std::size_t(E.b)];
}

double angle_deg(const Eigen::Isometry3d& T) {
    return Eigen::AngleAxisd(T.linear()).angle() * 180.0 / std::numbers::pi;
}

double total_cost(const std::vector<PoseGraphEdge>& edges,
                  const std::vector<Eigen::Isometry3d>& X) {
    double c = 0;
    for (const auto& E : edges) c += residual(E, X[std::size_t(E.a)], X[std::size_t(E.b)]).squaredNorm();
    return c;
}

}  // namespace

std::vector<std::optional<Eigen::Isometry3d>> spanning_tree_poses(
    int views, const std::vector<PoseGraphEdge>& edges) {
    check_edges(views, edges);
    std::vector<std::optional<Eigen::Isometry3d>> X(std::size_t(std::max(views, 0)));
    if (views == 0) return X;
    std::vector<std::size_t> order(edges.size());
    for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
        return edges[i].sigma_m < edges[j].sigma_m;
    });
    X[0] = Eigen::Isometry3d::Identity();
    std::queue<int> todo;
    todo.push(0);
    while (!todo.empty()) {
        const int v = todo.front();
        todo.pop();
        for (std::size_t e : order) {
            const PoseGraphEdge& E = edges[e];
            if (E.a == v && !X[std::size_t(E.b)]) {
                X[std::size_t(E.b)] = *X[std::size_t(v)] * E.b_to_a;
                todo.push(E.b);
            } else if (E.b == v && !X[std::size_t(E.a)]) {
                X[std::size_t(E.a)] = *X[std::size_t(v)] * E.b_to_a.inverse();
                todo.push(E.a);
            }
        }
    }
    return X;
}

PoseGraphResult optimize_pose_graph(int views,
                                    const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<Eigen::Isometry3d>& initial,
                                    const PoseGraphParams& P) {
    check_edges(views, edges);
    if (int(initial.size()) != views)
        throw InputError(fmt::format("pose graph: {} starting poses for {} views",
                                     initial.size(), views));
    PoseGraphResult out;
    std::vector<Eigen::Isometry3d> X = initial;
    // View 0 is the frame: its pose is the identity.
    const Eigen::Isometry3d to0 = X.empty() ? Eigen::Isometry3d::Identity() : X[0].inverse();
    for (auto& x : X) x = to0 * x;
    const int n = 6 * (views - 1);
    double cost = total_cost(edges, X), lambda = 1e-6;
    out.cost_before = cost;
    for (int it = 0; it < P.max_iterations && n > 0; ++it) {
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
        Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
        constexpr double eps = 1e-7;
        for (const auto& E : edges) {
            const Eigen::Matrix<double, 6, 1> r0 =
                residual(E, X[std::size_t(E.a)], X[std::size_t(E.b)]);
            Eigen::Matrix<double, 6, 12> J = Eigen::Matrix<double, 6, 12>::Zero();
            for (int side = 0; side < 2; ++side) {
                const int v = side == 0 ? E.a : E.b;
                if (v == 0) continue;
                for (int k = 0; k < 6; ++k) {
                    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
                    d(k) = eps;
                    const Eigen::Isometry3d Xv = perturbed(X[std::size_t(v)], d);
                    const Eigen::Matrix<double, 6, 1> r =
                        side == 0 ? residual(E, Xv, X[std::size_t(E.b)])
                                  : residual(E, X[std::size_t(E.a)], Xv);
                    J.col(6 * side + k) = (r - r0) / eps;
                }
            }
            for (int s1 = 0; s1 < 2; ++s1) {
                const int v1 = s1 == 0 ? E.a : E.b;
                if (v1 == 0) continue;
                const auto J1 = J.middleCols<6>(6 * s1);
                g.segment<6>(6 * (v1 - 1)) += J1.transpose() * r0;
                for (int s2 = 0; s2 < 2; ++s2) {
                    const int v2 = s2 == 0 ? E.a : E.b;
                    if (v2 == 0) continue;
                    H.block<6, 6>(6 * (v1 - 1), 6 * (v2 - 1)) +=
                        J1.transpose() * J.middleCols<6>(6 * s2);
                }
            }
        }
        bool improved = false;
        for (int tries = 0; tries < 10 && !improved; ++tries) {
            Eigen::MatrixXd A = H;
            A.diagonal().array() += lambda * (1.0 + H.diagonal().array());
            const Eigen::VectorXd step = A.ldlt().solve(-g);
            if (!step.allFinite()) break;
            std::vector<Eigen::Isometry3d> Y = X;
            for (int v = 1; v < views; ++v)
                Y[std::size_t(v)] = perturbed(X[std::size_t(v)], step.segment<6>(6 * (v - 1)));
            const double c = total_cost(edges, Y);
            if (c <= cost) {
                const double fall = cost - c;
                X = std::move(Y);
                improved = true;
                lambda = std::max(lambda / 10, 1e-12);
                const bool done = fall <= P.converged * std::max(cost, 1e-300);
                cost = c;
                out.iterations = it + 1;
                if (done) it = P.max_iterations;
            } else {
                lambda *= 10;
            }
        }
        if (!improved) break;
    }
    out.cost_after = cost;
    for (const auto& E : edges) {
        const Eigen::Isometry3d err = edge_error(E, X);
        out.edge_rotation_deg.push_back(angle_deg(err));
        out.edge_translation_m.push_back(err.translation().norm());
    }
    out.to_first = std::move(X);
    return out;
}

ConsistentPoseGraph solve_consistent_pose_graph(int views,
                                                const std::vector<PoseGraphEdge>& edges,
                                                const std::vector<EdgeCheck>& checks,
                                                const PoseGraphParams& params) {
    if (checks.size() != edges.size())
        throw InputError("solve_consistent_pose_graph: " + std::to_string(checks.size()) +
                         " checks for " + std::to_string(edges.size()) + " edges");
    check_edges(views, edges);
    ConsistentPoseGraph out;
    out.rotation_deg.assign(edges.size(), -1);
    out.translation_m.assign(edges.size(), -1);
    std::vector<char> kept(edges.size(), 1), restored_once(edges.size(), 0);
    for (;;) {
        std::vector<PoseGraphEdge> active;
        std::vector<std::size_t> index;
        for (std::size_t e = 0; e < edges.size(); ++e)
            if (kept[e]) {
                active.push_back(edges[e]);
                index.push_back(e);
            }
        const auto start = spanning_tree_poses(views, active);
        for (int k = 0; k < views; ++k)
            if (!start[std::size_t(k)]) out.unlinked.push_back(k);
        if (!out.unlinked.empty()) {
            out.to_first.clear();
            return out;
        }
        std::vector<Eigen::Isometry3d> init;
        for (const auto& x : start) init.push_back(*x);
        const PoseGraphResult g = optimize_pose_graph(views, active, init, params);
        double worst = 1.0;
        std::size_t worst_edge = edges.size();
        for (std::size_t i = 0; i < active.size(); ++i) {
            const std::size_t e = index[i];
            const PoseGraphEdge& E = edges[e];
            const Eigen::Isometry3d err = edge_error(E, g.to_first);
            out.rotation_deg[e] = g.edge_rotation_deg[i];
            out.translation_m[e] = (err * checks[e].probe - checks[e].probe).norm();
            const double excess = std::max(out.rotation_deg[e] / checks[e].max_rotation_deg,
                                           out.translation_m[e] / checks[e].max_translation_m);
            if (excess > worst) {
                worst = excess;
                worst_edge = e;
            }
        }
        out.to_first = g.to_first;
        if (worst_edge != edges.size()) {
            kept[worst_edge] = 0;
            out.dropped.push_back(int(worst_edge));
            continue;
        }
        // Consistent. An edge dropped only because a wrong one pulled the
        // poses away agrees with them now: it is restored (once) and the
        // graph solved again.
        bool restored = false;
        for (std::size_t e = 0; e < edges.size(); ++e) {
            if (kept[e] || restored_once[e]) continue;
            const PoseGraphEdge& E = edges[e];
            const Eigen::Isometry3d err = edge_error(E, g.to_first);
            const double rot = angle_deg(err);
            const double move = (err * checks[e].probe - checks[e].probe).norm();
            if (rot <= checks[e].max_rotation_deg && move <= checks[e].max_translation_m) {
                kept[e] = 1;
                restored_once[e] = 1;
                restored = true;
                out.dropped.erase(std::find(out.dropped.begin(), out.dropped.end(), int(e)));
            }
        }
        if (!restored) return out;
    }
}

}  // namespace artisan
