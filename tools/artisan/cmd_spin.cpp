// artisan spin NAME --db DB --point I --png out.png: look at spin images (cf.
// Figure 9 of the Artisan paper): for each chosen oriented point, the model
// with the point and its normal, and the point's spin image (darker = more
// surface).
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "common/cli.h"
#include "common/png_canvas.h"
#include "artisan/modeldb/model_database.h"

namespace artisan::tools {
namespace {

struct SpinOptions {
    std::string db, name, png;
    std::vector<long> points;
    int stack = 0;
    int bin_px = 12;
    int view_px = 360;
    bool json = false;
};

int run_spin(const SpinOptions& o) {
    if (!std::filesystem::exists(o.db))
        throw DatabaseError(o.db + ": no such database file");
    modeldb::ModelDatabase db(o.db, {.create = false, .read_only = true});
    if (!db.find(o.name))
        throw InputError(fmt::format("{}: no model named '{}'", o.db, o.name));
    modeldb::ModelRecord rec = db.load(o.name);
    if (o.stack < 0 || o.stack >= int(rec.stacks.size()))
        throw InputError(
            fmt::format("--stack {} out of range: model '{}' has {} stack(s)",
                        o.stack, o.name, rec.stacks.size()));
    const auto& st = rec.stacks[std::size_t(o.stack)];
    const int w = st.params.image_width_bins;
    const long n = long(rec.points.size());
    for (long p : o.points)
        if (p < 0 || p >= n)
            throw InputError(
                fmt::format("--point {} out of range: model '{}' has {} "
                            "oriented points (0..{})",
                            p, o.name, n, n - 1));

    // Orthographic view from an oblique direction; image y down.
    const Eigen::Vector3d view = Eigen::Vector3d(1.0, -1.2, 0.9).normalized();
    const Eigen::Vector3d right =
        Eigen::Vector3d::UnitZ().cross(view).normalized();
    const Eigen::Vector3d up = view.cross(right).normalized();
    const Eigen::Vector3d centre =
        0.5 * (rec.info.bbox.min + rec.info.bbox.max);
    const double extent = std::max(rec.info.diameter_m, 1e-9);
    const int V = o.view_px, S = w * o.bin_px, pad = 16, label = 30;
    const int cell_h = std::max(V, S) + label + pad;
    PngCanvas img(pad + V + pad + S + pad, pad + cell_h * int(o.points.size()));
    auto project = [&](const Eigen::Vector3d& x) {
        Eigen::Vector3d d = x - centre;
        return Eigen::Vector2d(V / 2.0 + d.dot(right) / extent * V * 0.9,
                               V / 2.0 - d.dot(up) / extent * V * 0.9);
    };
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t k = 0; k < o.points.size(); ++k) {
        const long pi = o.points[k];
        const int y0 = pad + int(k) * cell_h;
        // Model: wireframe of the faces turned towards the viewer, then the
        // point and its normal.
        img.fill_rect(pad, y0, pad + V, y0 + V, 250, 250, 250);
        for (auto fh : rec.mesh.faces()) {
            Eigen::Vector3d c[3];
            int k3 = 0;
            for (auto vh : rec.mesh.fv_range(fh))
                c[k3++] = rec.points.points.row(vh.idx()).transpose();
            const Eigen::Vector3d fn = (c[1] - c[0]).cross(c[2] - c[0]);
            const double facing = fn.normalized().dot(view);
            if (!(facing > 0)) continue;
            const auto g =
                std::uint8_t(std::clamp(190.0 - 120.0 * facing, 40.0, 200.0));
            for (int e = 0; e < 3; ++e) {
                Eigen::Vector2d a2 = project(c[e]),
                                b2 = project(c[(e + 1) % 3]);
                img.line(pad + int(a2.x()), y0 + int(a2.y()), pad + int(b2.x()),
                         y0 + int(b2.y()), g, g, g);
            }
        }
        Eigen::Vector3d p = rec.points.points.row(pi).transpose(),
                        nn = rec.points.normals.row(pi).transpose();
        Eigen::Vector2d a = project(p),
                        b = project(p + nn * (w * st.params.bin_size_m * 0.5));
        img.line(pad + int(a.x()), y0 + int(a.y()), pad + int(b.x()),
                 y0 + int(b.y()), 220, 0, 0);
        img.fill_rect(pad + int(a.x()) - 3, y0 + int(a.y()) - 3,
                      pad + int(a.x()) + 4, y0 + int(a.y()) + 4, 220, 0, 0);
        // Spin image: white = empty, black = the fullest bin.
        const float* row = st.images.data() + pi * w * w;
        float vmax = *std::max_element(row, row + w * w);
        const int sx = pad + V + pad;
        for (int r = 0; r < w; ++r)
            for (int c = 0; c < w; ++c) {
                double v = vmax > 0 ? row[r * w + c] / vmax : 0.0;
                auto g = std::uint8_t(255.0 * (1.0 - std::sqrt(v)));
                img.fill_rect(sx + c * o.bin_px, y0 + r * o.bin_px,
                              sx + (c + 1) * o.bin_px, y0 + (r + 1) * o.bin_px,
                              g, g, g);
            }
        // Frame and the beta = 0 line (tangent plane) in blue.
        img.line(sx - 1, y0 - 1, sx + S, y0 - 1, 0, 0, 0);
        img.line(sx - 1, y0 + S, sx + S, y0 + S, 0, 0, 0);
        img.line(sx - 1, y0 - 1, sx - 1, y0 + S, 0, 0, 0);
        img.line(sx + S, y0 - 1, sx + S, y0 + S, 0, 0, 0);
        img.line(sx, y0 + S / 2, sx + S - 1, y0 + S / 2, 60, 90, 220);
        img.text(pad, y0 + std::max(V, S) + 6, "#" + std::to_string(pi), 4, 0,
                 0, 0);
        double total = 0;
        int occupied = 0;
        for (int i = 0; i < w * w; ++i) {
            total += row[i];
            occupied += row[i] > 0;
        }
        std::cout << fmt::format(
            "point {}: p = ({:.4f}, {:.4f}, {:.4f}) m, n = ({:.3f}, {:.3f}, "
            "{:.3f}), "
            "{} of {} bins occupied, total weight {:.1f}, max bin {:.2f}\n",
            pi, p.x(), p.y(), p.z(), nn.x(), nn.y(), nn.z(), occupied, w * w,
            total, vmax);
        if (o.json) {
            out.push_back({{"point", pi},
                           {"p_m", {p.x(), p.y(), p.z()}},
                           {"n", {nn.x(), nn.y(), nn.z()}},
                           {"image", std::vector<float>(row, row + w * w)}});
        }
    }
    if (!o.png.empty()) {
        img.write(o.png);
        std::cout << fmt::format(
            "wrote {} ({}x{} px; spin images {}x{} bins, {})\n", o.png,
            img.width(), img.height(), w, w, params_key(st.params));
    }
    if (o.json)
        std::cout << nlohmann::json{{"model", o.name},
                                    {"params", params_key(st.params)},
                                    {"width", w},
                                    {"images", out}}
                         .dump()
                  << "\n";
    return 0;
}

}  // namespace

void add_spin_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<SpinOptions>();
    CLI::App* s = app.add_subcommand(
        "spin", "draw spin images of a model's oriented points as a PNG");
    s->add_option("NAME", o->name, "model name")->required();
    s->add_option("--db", o->db, "model database file")->required();
    s->add_option("--point", o->points,
                  "oriented point index (repeat for several)")
        ->required();
    s->add_option("--png", o->png, "output PNG file");
    s->add_option("--stack", o->stack,
                  "which stored stack (index in `db show` order)")
        ->capture_default_str();
    s->add_option("--bin-px", o->bin_px, "pixels per bin")
        ->capture_default_str()
        ->check(CLI::Range(1, 64));
    s->add_flag("--json", o->json, "print the images' values as JSON");
    actions.emplace_back(s, [o] {
        if (o->png.empty() && !o->json)
            throw UsageError("spin: give --png FILE and/or --json");
        return run_spin(*o);
    });
}

}  // namespace artisan::tools
