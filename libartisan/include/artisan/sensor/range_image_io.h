#pragma once
/// \file
/// Readers and writers of scans. Every reader throws FormatError naming the
/// file and the field that is wrong.
///
/// Formats:
/// - PCD (PCL's point cloud format, versions 0.7): DATA ascii, binary and
/// binary_compressed
///   (liblzf); fields x y z (float32 or float64) with optional intensity (any
///   numeric type) or rgb (float-packed or uint32), and any other fields
///   skipped; NaN marks a pixel without a return; WIDTH x HEIGHT gives the
///   organization; VIEWPOINT gives the sensor pose.
/// - PLY point clouds and meshes (ascii, binary little/big endian): vertex x y
/// z, optional
///   intensity, optional faces.
/// - The project's range-image format `.arimg` (docs/modules/sensor.md): a JSON
/// header line with
///   the sensor model and pose, then float32 little-endian range (and
///   intensity) rasters.
#include <filesystem>
#include <string>

#include "artisan/core/types.h"
#include "artisan/sensor/range_image.h"

namespace artisan {

/// DATA encoding of a PCD file.
enum class PcdEncoding { ascii, binary, binary_compressed };

/// Reads an organized (or unorganized, HEIGHT 1) PCD file. \throws FormatError
OrganizedCloud read_pcd(const std::filesystem::path& path);
/// Writes fields x y z [intensity] as float32, organized as cloud.width x
/// cloud.height, with VIEWPOINT from cloud.sensor_to_world. \throws FormatError
void write_pcd(const std::filesystem::path& path, const OrganizedCloud& cloud,
               PcdEncoding encoding);

/// A PLY scene: points (and faces when the file has them).
struct PlyScene {
    Points3 points;                ///< #V by 3, m
    Faces3 faces;                  ///< #F by 3, empty for a point cloud
    std::vector<float> intensity;  ///< empty or #V
};
/// Reads a PLY point cloud or mesh (polygons are fan-triangulated). \throws
/// FormatError
PlyScene read_ply_scene(const std::filesystem::path& path);
/// Writes a PLY (binary little endian; faces if given). \throws FormatError
void write_ply_scene(const std::filesystem::path& path, const PlyScene& scene);

/// Reads the project's `.arimg` range image. \throws FormatError
RangeImage read_range_image(const std::filesystem::path& path);
/// Writes the project's `.arimg` range image. \throws FormatError
void write_range_image(const std::filesystem::path& path,
                       const RangeImage& image);

}  // namespace artisan
