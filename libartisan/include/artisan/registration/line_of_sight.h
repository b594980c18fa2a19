#pragma once
/// \file
/// One view's surface as its sensor saw it: every line of sight from the
/// sensor meets at most the nearest triangle of the view's mesh, so a point's
/// signed distance to the surface along the ray through it can be read, with
/// a confidence weight interpolated from the triangle's vertices. This is the
/// per-view distance that Curless and Levoy's volumetric merge averages
/// (registration/volumetric_merge.h). Rays that meet no triangle have no
/// distance: holes in a view stay holes.
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "artisan/scene/scene_surface.h"

namespace artisan {

/// Parameters of LineOfSight.
struct LineOfSightParams {
    /// Pixel pitch of the buffer that finds each ray's triangle, at the
    /// surface's median distance, m; 0 = half the surface's median edge, so
    /// that every triangle covers pixels.
    double pixel_m = 0;
    int max_pixels = 2048;  ///< the buffer's width and height are capped at this (the pitch grows)
};

/// A signed distance along a line of sight.
struct SightSample {
    /// Range to the surface minus range to the point, m: positive in front
    /// of the surface (towards the sensor), negative behind it.
    double signed_distance_m = 0;
    /// The same distance across the surface: signed_distance_m times the
    /// cosine between the ray and the hit triangle's normal (the point's
    /// distance from the triangle's plane, signed as the ray's).
    double normal_distance_m = 0;
    double weight = 0;  ///< the vertices' weights interpolated at the ray's hit
};

/// The buffer of one view. The surface's points are in the view's frame and
/// its sensor at surface.sensor_origin; the view must lie within 75 degrees
/// of the direction from the sensor to its centroid (any range image does).
class LineOfSight {
public:
    /// `vertex_weight` has one weight (>= 0) per vertex of `surface`.
    /// \throws InputError on an empty surface, a weight count that does not
    ///         match, or a bad pixel size
    LineOfSight(const SceneSurface& surface, std::vector<float> vertex_weight,
                const LineOfSightParams& params = {});

    /// The surface along the ray from the sensor through `p` (view frame):
    /// nullopt when that ray meets no triangle.
    std::optional<SightSample> sample(const Eigen::Vector3d& p) const;

    int width() const { return width_; }
    int height() const { return height_; }
    /// Pixels with a triangle.
    long covered_pixels() const;

private:
    /// The camera frame, pitch and image bounds; \returns which vertices can
    /// be projected (within 75 degrees of the axis).
    std::vector<char> set_up_camera(const LineOfSightParams& params);
    /// Each triangle of usable vertices drawn into the buffer, nearest first;
    /// the triangles' planes.
    void rasterize(const std::vector<char>& usable);

    Eigen::Vector3d origin_;
    Eigen::Matrix3d to_camera_;  ///< rows: camera x, y, z (z towards the centroid)
    double focal_ = 1, u0_ = 0, v0_ = 0;
    int width_ = 0, height_ = 0;
    std::vector<int> triangle_;  ///< per pixel, -1 = none
    Points3 points_;
    Faces3 faces_;
    std::vector<float> weight_;
    std::vector<Eigen::Vector4d> plane_;  ///< per face: unit normal, offset (n . x = d)
    Points3 camera_;  ///< the vertices in the camera frame (while building)
};

}  // namespace artisan

namespace artisan {

/// Curless and Levoy's per-vertex confidence of a range surface: the cosine
/// between the vertex normal and its line of sight (grazing samples are
/// noisier), times a ramp from 0 on the surface's boundary to 1 at
/// `edge_ramp_edges` edges inside it (so that a view's edge blends into its
/// neighbours instead of leaving a seam). `normals` point towards the sensor.
/// \throws InputError when the normals do not match the vertices
std::vector<float> sight_confidence(const SceneSurface& surface,
                                    const Normals3& normals,
                                    int edge_ramp_edges = 3);

}  // namespace artisan
