#pragma once
/// \file
/// Registered range views -> one triangle mesh, by Curless and Levoy's
/// volumetric method ("A volumetric method for building complex models from
/// range images", SIGGRAPH 1996): each view's signed distance to its surface,
/// found along its lines of sight (registration/line_of_sight.h) and measured
/// across the surface (so that every view's distances grow at the same rate
/// and the truncation is a wall thickness), is averaged, weighted by the
/// view's confidence, in a narrow band of voxels around the views' surfaces,
/// and the zero set of the average is extracted. The volume is an OpenVDB
/// sparse grid and the surface OpenVDB's mesher; only the zero crossings of
/// cells whose eight corners were all seen with enough weight are meshed (a
/// polygon may reach into the next cell), so the mesh is closed where the
/// views cover the object and has holes where they do not.
#include <vector>

#include <Eigen/Geometry>

#include "artisan/core/types.h"
#include "artisan/scene/scene_surface.h"

namespace artisan {

/// One registered view: its processed surface (own frame, sensor at
/// surface.sensor_origin), its normals towards the sensor, and its pose.
struct MergeView {
    const SceneSurface* surface = nullptr;
    const Normals3* normals = nullptr;  ///< one per vertex of *surface
    Eigen::Isometry3d to_first = Eigen::Isometry3d::Identity();  ///< view -> output frame
};

/// Parameters of merge_views().
struct VolumetricMergeParams {
    double voxel_m = 0;  ///< voxel edge, m; 0 = the median of the views' median edges
    double truncation_voxels = 2;  ///< signed distances are cut at +-this many voxels
    int edge_ramp_edges = 3;  ///< a view's weight ramps up over this many edges from its boundary
    /// A cell is meshed only when each of its corners has at least this
    /// summed weight (one view seen head-on, well inside its boundary,
    /// gives 1).
    double min_weight = 0.25;
    /// Voxels that a view sees in front of its surface by more than the
    /// truncation distance count as empty space there (their distance is
    /// +truncation, with the view's weight): outliers and stray patches that
    /// another view sees through are carved away.
    bool carve = true;
    /// Behind its surface a view's weight falls linearly from its full value
    /// at the surface to 0 at the truncation distance (Curless and Levoy's
    /// weighting along the line of sight): the two sides of a wall thinner
    /// than the truncation distance then pull each other's surface less.
    bool taper_behind = true;
    /// Connected pieces of the output with fewer than this share (0-1) of its
    /// vertices are dropped.
    double min_component_share = 0.002;
    int threads = 0;  ///< 0 = all cores
};

/// Result of merge_views().
struct VolumetricMerge {
    Points3 points;  ///< output frame, m
    Faces3 faces;    ///< wound so that the normal points out of the object (towards the sensors)
    double voxel_m = 0, truncation_m = 0;
    long band_voxels = 0;      ///< voxels near some view's surface
    long observed_voxels = 0;  ///< ... that some view gave a distance
    long meshed_cells = 0;     ///< cells whose corners all reach min_weight
    long dropped_faces = 0;    ///< in pieces below min_component_share
    double seconds_sight = 0, seconds_band = 0, seconds_integrate = 0, seconds_extract = 0;
};

/// Merges `views` (at least one). \throws InputError on a view without
/// surface or normals, or bad parameters \throws NumericalError when a point
/// lies more than 2^30 voxels from the origin (OpenVDB's coordinates)
VolumetricMerge merge_views(const std::vector<MergeView>& views,
                            const VolumetricMergeParams& params = {});

}  // namespace artisan
