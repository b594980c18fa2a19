// The only translation unit of the benchmarks that includes PCL.
#include "pcl_spin.h"

#include <pcl/features/spin_image.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

// PCL precompiles SpinImageEstimation only for Histogram<153> (image width 8).
// Other widths need the template body, compiled here with this build's flags
// (-O3 -DNDEBUG for Release: at least as fast as Debian's -O2 build of PCL);
// Histogram<153> keeps using the instantiation in libpcl_features (what a user
// linking PCL gets). Note that PCL indexes the input normals with neighbour
// indices of the search surface, so input cloud and surface must be the same
// cloud: basis points are chosen with setIndices().
#include <pcl/features/impl/spin_image.hpp>
extern template class pcl::SpinImageEstimation<pcl::PointXYZ, pcl::Normal,
                                               pcl::Histogram<153>>;

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace artisan::bench {

struct PclSpinBench::Impl {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{
        new pcl::PointCloud<pcl::PointXYZ>};
    pcl::PointCloud<pcl::Normal>::Ptr normals{new pcl::PointCloud<pcl::Normal>};
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree{
        new pcl::search::KdTree<pcl::PointXYZ>(false)};

    template <int W>
    PclSpinRun run(const std::vector<int>& basis,
                   const PclSpinConfig& cfg) const {
        using Hist = pcl::Histogram<(W + 1) * (2 * W + 1)>;
        pcl::SpinImageEstimation<pcl::PointXYZ, pcl::Normal, Hist> est(
            W, cfg.support_angle_cos, 0);
        est.setInputCloud(cloud);
        est.setInputNormals(normals);
        est.setIndices(
            pcl::IndicesPtr(new pcl::Indices(basis.begin(), basis.end())));
        est.setSearchMethod(
            tree);  // already built over `cloud`: compute() does not rebuild it
        est.setRadiusSearch(cfg.search_radius_m);
        pcl::PointCloud<Hist> out;
        const auto t0 = std::chrono::steady_clock::now();
        est.compute(out);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count();
        PclSpinRun r;
        r.images = out.size();
        r.seconds = s;
        for (const auto& h : out)
            for (float v : h.histogram) r.sum_of_all_bins += v;
        return r;
    }
};

PclSpinBench::PclSpinBench(const OrientedPoints& surface)
    : impl_(std::make_unique<Impl>()) {
    const Eigen::Index n = surface.size();
    impl_->cloud->resize(std::size_t(n));
    impl_->normals->resize(std::size_t(n));
    for (Eigen::Index i = 0; i < n; ++i) {
        auto& p = (*impl_->cloud)[std::size_t(i)];
        p.x = float(surface.points(i, 0));
        p.y = float(surface.points(i, 1));
        p.z = float(surface.points(i, 2));
        Eigen::Vector3d nn = surface.normals.row(i).transpose().normalized();
        auto& q = (*impl_->normals)[std::size_t(i)];
        q.normal_x = float(nn.x());
        q.normal_y = float(nn.y());
        q.normal_z = float(nn.z());
        q.curvature = 0;
    }
    impl_->tree->setInputCloud(impl_->cloud);
}

PclSpinBench::~PclSpinBench() = default;

PclSpinRun PclSpinBench::run(const std::vector<int>& basis,
                             const PclSpinConfig& cfg) const {
    switch (cfg.image_width) {
        case 5:
            return impl_->run<5>(basis, cfg);
        case 8:
            return impl_->run<8>(basis, cfg);
        case 10:
            return impl_->run<10>(basis, cfg);
        case 12:
            return impl_->run<12>(basis, cfg);
        case 15:
            return impl_->run<15>(basis, cfg);
        case 16:
            return impl_->run<16>(basis, cfg);
        case 20:
            return impl_->run<20>(basis, cfg);
        default:
            throw std::invalid_argument("PclSpinConfig.image_width " +
                                        std::to_string(cfg.image_width) +
                                        " has no Histogram<N> instantiation "
                                        "here (5, 8, 10, 12, 15, 16, 20)");
    }
}

std::size_t PclSpinBench::count_neighbours(const std::vector<int>& basis,
                                           double radius_m,
                                           double* seconds) const {
    pcl::Indices idx;
    std::vector<float> d2;
    std::size_t total = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i : basis)
        total += std::size_t(impl_->tree->radiusSearch(
            (*impl_->cloud)[std::size_t(i)], radius_m, idx, d2));
    if (seconds)
        *seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count();
    return total;
}

}  // namespace artisan::bench
