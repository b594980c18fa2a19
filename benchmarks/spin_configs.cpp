#include "spin_configs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace artisan::bench {
namespace {

constexpr double kAngleDeg = 60.0;

/// The issue's reference configuration: PCL radius 2 cm with its default image
/// width 8.
PclSpinConfig issue_pcl(double support_angle_cos) {
    PclSpinConfig c;
    c.image_width = 8;
    c.search_radius_m = 0.02;
    c.support_angle_cos = support_angle_cos;
    return c;
}

/// Artisan with the same query ball as issue_pcl(): sqrt(1.25) w b = 2 cm with
/// w = 10.
SpinImageParams issue_artisan_same_ball(double support_angle_deg) {
    SpinImageParams p;
    p.image_width_bins = 10;
    p.bin_size_m = 0.02 / std::sqrt(1.25) / 10;
    p.support_angle_deg = support_angle_deg;
    return p;
}

}  // namespace

const PreparedModel* large_model() {
    static const PreparedModel m = [] {
        std::fprintf(stderr,
                     "preparing %s remeshed to ~%d vertices (once)...\n",
                     kLargeModelSample, kLargeModelVertices);
        PreparedModel r = remeshed_sample(sample_model(kLargeModelSample),
                                          kLargeModelVertices);
        std::fprintf(stderr,
                     "prepared %s: %lld points, resolution %.6f m, in %.1f s\n",
                     r.label.c_str(), static_cast<long long>(r.points.size()),
                     r.resolution_m, r.prepare_s);
        return r;
    }();
    return &m;
}

const PreparedModel* bunny_model() {
    static const std::optional<PreparedModel> m = bunny();
    return m ? &*m : nullptr;
}

bool bunny_available() {
    return !bunny_path().empty() && std::filesystem::exists(bunny_path());
}

std::vector<Comparison> comparisons() {
    std::vector<Comparison> out;
    auto defaults = [](const PreparedModel& m) {
        return default_params(m.resolution_m);
    };
    auto same_bin = [](const PreparedModel& m) {
        return pcl_config_same_bin(15, m.resolution_m, kAngleDeg);
    };
    auto same_ball = [](const PreparedModel& m) {
        return pcl_config_same_neighbourhood(15, m.resolution_m, kAngleDeg);
    };
    out.push_back({"pump50k/default/pcl_same_bin",
                   "pump 50k, defaults; PCL same bin+alpha range", large_model,
                   defaults, same_bin});
    out.push_back({"pump50k/default/pcl_same_ball",
                   "pump 50k, defaults; PCL same search ball", large_model,
                   defaults, same_ball});
    if (!bunny_available()) return out;
    out.push_back({"bunny/default/pcl_same_bin",
                   "bunny, defaults; PCL same bin+alpha range", bunny_model,
                   defaults, same_bin});
    out.push_back({"bunny/default/pcl_same_ball",
                   "bunny, defaults; PCL same search ball", bunny_model,
                   defaults, same_ball});
    out.push_back({"bunny/issue_r2cm/artisan_same_ball",
                   "bunny, PCL r=2cm W=8; artisan same ball", bunny_model,
                   [](const PreparedModel&) {
                       return issue_artisan_same_ball(kAngleDeg);
                   },
                   [](const PreparedModel&) { return issue_pcl(0.5); }});
    out.push_back({"bunny/issue_r2cm/artisan_same_bin",
                   "bunny, PCL r=2cm W=8; artisan same bin", bunny_model,
                   [](const PreparedModel&) {
                       SpinImageParams p;  // artisan bin = PCL bin, w = W
                       p.image_width_bins = 8;
                       p.bin_size_m = issue_pcl(0.5).bin_m();
                       return p;
                   },
                   [](const PreparedModel&) { return issue_pcl(0.5); }});
    out.push_back(
        {"bunny/issue_r2cm_no_angle/artisan_same_ball",
         "bunny, PCL r=2cm W=8, no angle; same ball", bunny_model,
         [](const PreparedModel&) { return issue_artisan_same_ball(180.0); },
         [](const PreparedModel&) { return issue_pcl(0.0); }});
    out.push_back({"bunny/w20_b1mm/pcl_same_ball",
                   "bunny, w=20 b=1mm; PCL same search ball", bunny_model,
                   [](const PreparedModel&) {
                       SpinImageParams p;
                       p.image_width_bins = 20;
                       p.bin_size_m = 0.001;
                       return p;
                   },
                   [](const PreparedModel&) {
                       return pcl_config_same_neighbourhood(20, 0.001,
                                                            kAngleDeg);
                   }});
    return out;
}

}  // namespace artisan::bench
