// artisan register VIEW... --out poses.json: several scans of one object
// aligned with no initial poses, each posed in the first scan's frame.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/register_views.h"
#include "artisan/scene_input.h"
#include "common/cli.h"
#include "common/png_canvas.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

struct RegisterOptions {
    std::vector<std::string> views;
    std::string out, init, png;
    ProcessOptions process;
    RegisterParams params;
    bool json = false;
    bool quiet = false;
};

nlohmann::json registration_json(const Registration& R) {
    nlohmann::json views = nlohmann::json::array();
    for (std::size_t k = 0; k < R.files.size(); ++k)
        views.push_back({{"file", R.files[k]},
                         {"pose", pose_to_json(R.to_first[k])},
                         {"model_resolution_m", R.resolution_m[k]}});
    nlohmann::json pairs = nlohmann::json::array();
    for (const ViewPair& p : R.pairs)
        pairs.push_back({{"a", p.a},
                         {"b", p.b},
                         {"found_b_in_a", p.found_ab},
                         {"found_a_in_b", p.found_ba},
                         {"overlap", p.overlap},
                         {"rms_m", p.rms_m},
                         {"disagreement_deg", p.disagreement_deg},
                         {"disagreement_m", p.disagreement_m},
                         {"used", p.used},
                         {"why", p.why},
                         {"b_to_a", pose_to_json(p.b_to_a)},
                         {"final_rotation_deg", p.final_rotation_deg},
                         {"final_translation_m", p.final_translation_m}});
    return {{"views", views},
            {"pairs", pairs},
            {"seconds", {{"views", R.seconds_views}, {"pairs", R.seconds_pairs},
                         {"graph", R.seconds_graph}}}};
}

/// --png: every view's points in the first view's frame, one colour per
/// view, orthographic along the first sensor's line of sight to its points
/// (left) and across it (right), nearest point per pixel, shaded by the
/// normal.
void write_views_png(const std::string& path, const Registration& R) {
    constexpr int kSide = 600;
    PngCanvas canvas(2 * kSide, kSide, 255);
    static const std::uint8_t colours[8][3] = {{228, 26, 28},  {55, 126, 184}, {77, 175, 74},
                                                {152, 78, 163}, {255, 127, 0},  {166, 86, 40},
                                                {247, 129, 191}, {90, 90, 90}};
    const Eigen::Vector3d centre = R.points[0].points.colwise().mean().transpose();
    const Eigen::Vector3d d = (centre - R.first_sensor).normalized();
    const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
    // Picture axes of the two panels: (across, down, depth).
    const Eigen::Matrix3d axes[2] = {(Eigen::Matrix3d() << e1.transpose(), e2.transpose(), d.transpose()).finished(),
                                     (Eigen::Matrix3d() << e1.transpose(), d.transpose(), e2.transpose()).finished()};
    // Each panel's extent, in its own axes.
    Eigen::Vector3d lo[2], hi[2];
    for (int panel = 0; panel < 2; ++panel) {
        lo[panel] = Eigen::Vector3d::Constant(1e30);
        hi[panel] = -lo[panel];
    }
    for (std::size_t k = 0; k < R.points.size(); ++k)
        for (Eigen::Index i = 0; i < R.points[k].size(); i += 7) {
            const Eigen::Vector3d q = R.to_first[k] * R.points[k].points.row(i).transpose() - centre;
            for (int panel = 0; panel < 2; ++panel) {
                lo[panel] = lo[panel].cwiseMin(axes[panel] * q);
                hi[panel] = hi[panel].cwiseMax(axes[panel] * q);
            }
        }
    double span = 1e-6;
    for (int panel = 0; panel < 2; ++panel)
        span = std::max(span, (hi[panel] - lo[panel]).head<2>().maxCoeff());
    std::vector<float> depth(std::size_t(2 * kSide * kSide), INFINITY);
    const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.5, -1).normalized();
    for (std::size_t k = 0; k < R.points.size(); ++k) {
        const auto& c = colours[k % 8];
        for (Eigen::Index i = 0; i < R.points[k].size(); ++i) {
            const Eigen::Vector3d q = R.to_first[k] * R.points[k].points.row(i).transpose() - centre;
            const Eigen::Vector3d n = R.to_first[k].linear() * R.points[k].normals.row(i).transpose();
            for (int panel = 0; panel < 2; ++panel) {
                const Eigen::Vector3d a =
                    axes[panel] * q - 0.5 * (lo[panel] + hi[panel]);
                const Eigen::Vector3d m = axes[panel] * n;
                const int x = int((a.x() / span + 0.5) * (kSide - 20)) + 10 + panel * kSide;
                const int y = int((a.y() / span + 0.5) * (kSide - 20)) + 10;
                if (x < panel * kSide || x >= (panel + 1) * kSide || y < 0 || y >= kSide) continue;
                float& z = depth[std::size_t(y) * 2 * kSide + std::size_t(x)];
                if (a.z() >= z) continue;
                z = float(a.z());
                const double shade = 0.35 + 0.65 * std::abs(m.dot(light));
                canvas.set(x, y, std::uint8_t(c[0] * shade), std::uint8_t(c[1] * shade),
                           std::uint8_t(c[2] * shade));
            }
        }
    }
    canvas.write(path);
}

int run_register(RegisterOptions& o) {
    // --threads bounds every parallel loop, the nested ones too.
    std::optional<tbb::global_control> limit;
    if (o.params.recognize.threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism,
                      std::size_t(o.params.recognize.threads));
    RegisterParams p = o.params;
    if (!o.init.empty()) p.init = read_view_poses(o.init, o.views);
    p.capture.process = resolve(o.process);
    p.capture.threads = p.recognize.threads;
    auto progress = [&](const std::string& line) {
        if (!o.quiet) std::cerr << line << "\n";
    };
    const Registration R = register_views(o.views, p, progress);
    const nlohmann::json j = registration_json(R);
    {
        const std::filesystem::path tmp = o.out + ".tmp";
        std::ofstream os(tmp);
        os << j.dump(2) << "\n";
        if (!os) throw InputError(o.out + ": cannot write the poses");
        os.close();
        std::filesystem::rename(tmp, o.out);
    }
    if (!o.png.empty()) write_views_png(o.png, R);
    if (o.json) {
        std::cout << j.dump(2) << "\n";
        return kExitOk;
    }
    for (std::size_t k = 0; k < R.files.size(); ++k) {
        const Eigen::Isometry3d& T = R.to_first[k];
        std::cout << fmt::format(
            "view {:>2} {}: {:.3f} deg, [{:.4f}, {:.4f}, {:.4f}] m into view 0\n", k,
            R.files[k], Eigen::AngleAxisd(T.linear()).angle() * 180.0 / std::numbers::pi,
            T.translation().x(), T.translation().y(), T.translation().z());
    }
    int used = 0;
    for (const ViewPair& q : R.pairs) {
        used += q.used;
        std::cout << fmt::format(
            "pair {:>2}-{:<2} overlap {:5.1f} %  rms {}  directions disagree by "
            "{:.3f} deg {}  {}\n",
            q.a, q.b, 100 * q.overlap, format_length(q.rms_m),
            q.disagreement_deg, q.disagreement_m >= 0 ? format_length(q.disagreement_m) : "-",
            q.used ? fmt::format("used: ends {:.3f} deg {} from the graph",
                                 q.final_rotation_deg, format_length(q.final_translation_m))
                   : "not used: " + q.why);
    }
    std::cout << fmt::format(
        "{} views, {} pairs used; wrote {} ({:.1f} s: views {:.1f}, pairs {:.1f}, graph {:.2f})\n",
        R.files.size(), used, o.out, R.seconds_views + R.seconds_pairs + R.seconds_graph,
        R.seconds_views, R.seconds_pairs, R.seconds_graph);
    return kExitOk;
}

}  // namespace

void add_register_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<RegisterOptions>();
    CLI::App* sub = app.add_subcommand(
        "register",
        "align scans of one object with no initial poses: each view made a model and "
        "recognized in the others, then a pose graph over the pairs both directions agree on");
    sub->add_option("VIEW", o->views,
                    "two or more scans (.arimg, organized .pcd, range-grid .ply, .ply "
                    "mesh) of one sensor; the first is the frame")
        ->required()
        ->expected(2, -1)
        ->check(CLI::ExistingFile);
    sub->add_option("--out", o->out,
                    "poses.json: each view's pose into the first view's frame (4 x 4 "
                    "row-major, m) and every pair")
        ->required();
    sub->add_option("--init", o->init,
                    "starting poses (a poses.json, one per view in the same order): every "
                    "pair is refined by ICP from them instead of being found")
        ->check(CLI::ExistingFile);
    sub->add_option("--png", o->png,
                    "picture of the registered views, one colour each, from the first "
                    "view's sensor and from above");
    add_process_options(sub, o->process);
    sub->add_flag("--remove-planes", o->params.capture.remove_planes,
                  "remove each view's largest plane from its model (a floor or table)");
    sub->add_option("--resolution", o->params.capture.remesh.target_edge_m,
                    "the views' models' edge length, m (default: about "
                    "--target-vertices vertices, never finer than the scan)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--target-vertices", o->params.capture.remesh.target_vertices,
                    "vertex count of each view's model when --resolution is not given")
        ->capture_default_str()
        ->check(CLI::Range(4, 5000000));
    sub->add_option("--max-disagreement", o->params.max_disagreement_deg,
                    "the two directions of a pair agree within this, degrees")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sub->add_option("--min-overlap", o->params.min_overlap,
                    "share (0-1) of each view's model the other must match")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    sub->add_option("--threads", o->params.recognize.threads, "threads (0 = all cores)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1024));
    sub->add_flag("--json", o->json, "print the poses and pairs as JSON");
    sub->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
    actions.emplace_back(sub, [o] { return run_register(*o); });
}

}  // namespace artisan::tools
