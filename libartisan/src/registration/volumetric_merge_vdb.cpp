// The only translation unit that includes OpenVDB.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <openvdb/tree/LeafManager.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <string>

#include "artisan/core/error.h"
#include "artisan/registration/line_of_sight.h"
#include "artisan/registration/volumetric_merge.h"
#include "artisan/scene/remove_small_components.h"

namespace artisan {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Stage "band": the voxels within the truncation distance of some view's
/// vertices (each vertex's voxel, dilated).
openvdb::BoolGrid::Ptr band_voxels(const std::vector<MergeView>& views,
                                   const openvdb::math::Transform::Ptr& xform,
                                   int radius) {
    auto band = openvdb::BoolGrid::create(false);
    band->setTransform(xform);
    auto acc = band->getAccessor();
    for (const MergeView& v : views)
        for (Eigen::Index i = 0; i < v.surface->vertex_count(); ++i) {
            const Eigen::Vector3d p = v.to_first * v.surface->points.row(i).transpose();
            acc.setValueOn(xform->worldToIndexCellCentered(openvdb::Vec3d(p.x(), p.y(), p.z())), true);
        }
    openvdb::tools::dilateActiveValues(band->tree(), radius, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                       openvdb::tools::EXPAND_TILES);
    band->tree().voxelizeActiveTiles();
    return band;
}

/// Stage "integrate": every band voxel's weighted mean signed distance over
/// the views that see it, and in `weight` the sum of those views'
/// confidences (before the taper behind the surface: how well the voxel was
/// seen, which decides whether it is meshed); voxels that none sees are
/// switched off.
void integrate(const std::vector<MergeView>& views, const std::vector<LineOfSight>& sight,
               const openvdb::math::Transform& xform, double mu, bool carve, bool taper,
               openvdb::FloatGrid& tsdf, openvdb::FloatGrid& weight) {
    std::vector<Eigen::Isometry3d> from_first;
    for (const MergeView& v : views) from_first.push_back(v.to_first.inverse());
    openvdb::tree::LeafManager<openvdb::FloatTree> dist_leaves(tsdf.tree());
    const float background = float(mu);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dist_leaves.leafCount()),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n != r.end(); ++n) {
            auto& dl = dist_leaves.leaf(n);
            auto* wl = weight.tree().probeLeaf(dl.origin());  // the same topology
            assert(wl != nullptr);
            for (auto it = dl.beginValueOn(); it; ++it) {
                const openvdb::Vec3d x = xform.indexToWorld(it.getCoord());
                const Eigen::Vector3d xw(x.x(), x.y(), x.z());
                double D = 0, W = 0, C = 0;  // C: how well the views saw it, untapered
                for (std::size_t k = 0; k < views.size(); ++k) {
                    const std::optional<SightSample> s = sight[k].sample(from_first[k] * xw);
                    if (!s || s->weight <= 0 || s->normal_distance_m < -mu) continue;
                    double d = s->normal_distance_m;
                    if (d > mu) {
                        if (!carve) continue;
                        d = mu;
                    }
                    // Behind the surface the view's evidence fades to nothing at -mu.
                    const double w = taper && d < 0 ? s->weight * (1 + d / mu) : s->weight;
                    D += w * d;
                    W += w;
                    C += s->weight;
                }
                const openvdb::Index pos = it.pos();
                if (W > 0) {
                    dl.setValueOnly(pos, float(D / W));
                    wl->setValueOnly(pos, float(C));
                } else {
                    dl.setValueOff(pos, background);
                    wl->setValueOff(pos, 0.0f);
                }
            }
        }
    });
}

/// The cells (voxel and its +x, +y, +z neighbours' cube) whose eight corners
/// all have at least `min_weight`.
openvdb::BoolGrid::Ptr meshable_cells(const openvdb::FloatGrid& weight, double min_weight,
                                      long& count) {
    auto mask = openvdb::BoolGrid::create(false);
    mask->setTransform(weight.transform().copy());
    mask->tree().topologyUnion(weight.tree());
    openvdb::tree::LeafManager<openvdb::BoolTree> leaves(mask->tree());
    const float wmin = float(min_weight);
    std::vector<long> per_leaf(leaves.leafCount(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.leafCount()),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        auto acc = weight.getConstAccessor();
        for (std::size_t n = r.begin(); n != r.end(); ++n) {
            auto& leaf = leaves.leaf(n);
            for (auto it = leaf.beginValueOn(); it; ++it) {
                const openvdb::Coord c = it.getCoord();
                bool ok = true;
                for (int dx = 0; dx <= 1 && ok; ++dx)
                    for (int dy = 0; dy <= 1 && ok; ++dy)
                        for (int dz = 0; dz <= 1 && ok; ++dz)
                            ok = acc.getValue(c.offsetBy(dx, dy, dz)) >= wmin;
                if (ok) {
                    leaf.setValueOnly(it.pos(), true);
                    ++per_leaf[n];
                } else {
                    leaf.setValueOff(it.pos(), false);
                }
            }
        }
    });
    count = std::accumulate(per_leaf.begin(), per_leaf.end(), 0L);
    return mask;
}

/// Stage "extract": OpenVDB's mesher on the zero set, within the meshable
/// cells; quads split into triangles, wound outwards.
void extract(const openvdb::FloatGrid& tsdf, const openvdb::BoolGrid::Ptr& mask,
             VolumetricMerge& out) {
    openvdb::tools::VolumeToMesh mesher(0.0, 0.0);
    mesher.setSurfaceMask(mask);
    mesher(tsdf);
    out.points.resize(Eigen::Index(mesher.pointListSize()), 3);
    for (std::size_t i = 0; i < mesher.pointListSize(); ++i) {
        const openvdb::Vec3s& p = mesher.pointList()[i];
        out.points.row(Eigen::Index(i)) << p.x(), p.y(), p.z();
    }
    std::vector<Eigen::Vector3i> tris;
    for (std::size_t n = 0; n < mesher.polygonPoolListSize(); ++n) {
        const openvdb::tools::PolygonPool& pool = mesher.polygonPoolList()[n];
        for (std::size_t i = 0; i < pool.numQuads(); ++i) {
            const openvdb::Vec4I& q = pool.quad(i);
            // For a grid not classed as a level set (this one), OpenVDB winds
            // its polygons outwards, towards positive values (the sphere test
            // checks it; a level-set class would reverse them).
            tris.emplace_back(int(q[0]), int(q[1]), int(q[2]));
            tris.emplace_back(int(q[0]), int(q[2]), int(q[3]));
        }
        for (std::size_t i = 0; i < pool.numTriangles(); ++i) {
            const openvdb::Vec3I& t = pool.triangle(i);
            tris.emplace_back(int(t[0]), int(t[1]), int(t[2]));
        }
    }
    out.faces.resize(Eigen::Index(tris.size()), 3);
    for (std::size_t i = 0; i < tris.size(); ++i) out.faces.row(Eigen::Index(i)) = tris[i].transpose();
}

/// Stage "clean": pieces with fewer than `share` of the vertices dropped
/// (remove_small_components()). \returns the triangles dropped
long drop_small_pieces(VolumetricMerge& m, double share) {
    SceneSurface s;
    s.points = std::move(m.points);
    s.faces = std::move(m.faces);
    s.pixel.assign(std::size_t(s.points.rows()), 0);  // no pixel grid
    const long faces_before = long(s.faces.rows());
    remove_small_components(s, int(std::ceil(share * double(s.points.rows()))));
    m.points = std::move(s.points);
    m.faces = std::move(s.faces);
    return faces_before - long(m.faces.rows());
}

}  // namespace

VolumetricMerge merge_views(const std::vector<MergeView>& views, const VolumetricMergeParams& P) {
    if (views.empty()) throw InputError("merge_views: no views");
    for (std::size_t k = 0; k < views.size(); ++k) {
        const MergeView& v = views[k];
        if (!v.surface || !v.normals || v.surface->face_count() == 0 ||
            v.normals->rows() != v.surface->vertex_count())
            throw InputError("merge_views: view " + std::to_string(k) +
                             " has no surface or no normal per vertex");
    }
    if (!(P.voxel_m >= 0) || !(P.truncation_voxels >= 1) || !(P.min_weight > 0) ||
        !(P.min_component_share >= 0 && P.min_component_share < 1) || P.edge_ramp_edges < 0)
        throw InputError(
            "merge_views: voxel_m must be >= 0, truncation_voxels >= 1, min_weight > 0, "
            "min_component_share in [0, 1) and edge_ramp_edges >= 0");
    openvdb::initialize();
    tbb::task_arena arena(P.threads > 0 ? P.threads : tbb::task_arena::automatic);

    VolumetricMerge out;
    out.voxel_m = P.voxel_m;
    if (out.voxel_m == 0) {
        std::vector<double> res;
        for (const MergeView& v : views) res.push_back(median_edge_length(*v.surface));
        std::nth_element(res.begin(), res.begin() + long(res.size() / 2), res.end());
        out.voxel_m = res[res.size() / 2];
    }
    out.truncation_m = P.truncation_voxels * out.voxel_m;
    // The volume's extent in voxels must fit OpenVDB's 32-bit coordinates.
    double reach = 0;
    for (const MergeView& v : views)
        for (Eigen::Index i = 0; i < v.surface->vertex_count(); ++i)
            reach = std::max(reach, (v.to_first * v.surface->points.row(i).transpose()).cwiseAbs().maxCoeff());
    if (reach / out.voxel_m + P.truncation_voxels + 2 > double(1 << 30))
        throw NumericalError("merge_views: a voxel of " + std::to_string(out.voxel_m) +
                             " m is too small for points " + std::to_string(reach) +
                             " m from the origin (2^30 voxels at most)");

    auto t0 = std::chrono::steady_clock::now();
    std::vector<LineOfSight> sight;
    sight.reserve(views.size());
    for (const MergeView& v : views)
        sight.emplace_back(*v.surface, sight_confidence(*v.surface, *v.normals, P.edge_ramp_edges));
    out.seconds_sight = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    const auto xform = openvdb::math::Transform::createLinearTransform(out.voxel_m);
    const openvdb::BoolGrid::Ptr band =
        band_voxels(views, xform, int(std::ceil(P.truncation_voxels)));
    out.band_voxels = long(band->activeVoxelCount());
    auto tsdf = openvdb::FloatGrid::create(float(out.truncation_m));
    tsdf->setTransform(xform);
    tsdf->tree().topologyUnion(band->tree());
    auto weight = openvdb::FloatGrid::create(0.0f);
    weight->setTransform(xform);
    weight->tree().topologyUnion(band->tree());
    out.seconds_band = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
        integrate(views, sight, *xform, out.truncation_m, P.carve, P.taper_behind, *tsdf, *weight);
    });
    out.observed_voxels = long(weight->activeVoxelCount());
    out.seconds_integrate = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
        const openvdb::BoolGrid::Ptr cells = meshable_cells(*weight, P.min_weight, out.meshed_cells);
        extract(*tsdf, cells, out);
    });
    out.dropped_faces = drop_small_pieces(out, P.min_component_share);
    out.seconds_extract = seconds_since(t0);
    return out;
}

}  // namespace artisan
