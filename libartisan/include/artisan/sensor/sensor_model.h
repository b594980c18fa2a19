#pragma once
/// \file
/// Sensor models: how a range image's pixels map to rays in the sensor frame.
///
/// Sensor frame: origin at the sensor's optical centre, +z forward (the viewing
/// direction of the image centre), +x right, +y down, so that image column u
/// grows with x and row v with y. Pixel (u, v) is the centre of column u, row v
/// (0-based); rays go through pixel centres.
#include <Eigen/Core>
#include <optional>
#include <string>

namespace artisan {

/// A scanning laser rangefinder with uniform angular sampling, like the
/// Perceptron 5000 of the Artisan paper: column u has azimuth theta = (u -
/// (W-1)/2) * fov_h / W, row v has elevation phi = (v - (H-1)/2) * fov_v / H,
/// and the ray is (cos(phi) sin(theta), sin(phi), cos(phi) cos(theta)).
struct LaserScannerParams {
    int width_px = 256;       ///< columns
    int height_px = 256;      ///< rows
    double fov_h_deg = 30.0;  ///< horizontal field of view, degrees
    double fov_v_deg = 30.0;  ///< vertical field of view, degrees
    int range_bits =
        12;  ///< range quantisation: 2^bits levels over the ambiguity interval
    double ambiguity_m =
        10.0;  ///< ambiguity interval: ranges are measured modulo this, m
    double standoff_m =
        1.5;  ///< nominal stand-off distance (documentation, scene set-up), m
};

/// A pinhole depth camera (Kinect class): the ray of pixel (u, v) is the
/// normalised
/// ((u - cx) / fx, (v - cy) / fy, 1).
struct PinholeParams {
    int width_px = 640;        ///< columns
    int height_px = 480;       ///< rows
    double fx_px = 525.0;      ///< focal length in x, pixels
    double fy_px = 525.0;      ///< focal length in y, pixels
    double cx_px = 319.5;      ///< principal point x, pixels
    double cy_px = 239.5;      ///< principal point y, pixels
    double min_range_m = 0.4;  ///< closer returns are invalid, m
    double max_range_m = 8.0;  ///< farther returns are invalid, m
};

/// A sensor: either kind, with the mapping pixel <-> ray.
class SensorModel {
public:
    enum class Kind { laser_scanner, pinhole };

    /// \throws InputError on a non-positive size, field of view, focal length
    /// or range
    static SensorModel laser_scanner(const LaserScannerParams& params = {});
    /// \throws InputError on a non-positive size, focal length, or min >= max
    /// range
    static SensorModel pinhole(const PinholeParams& params = {});

    Kind kind() const { return kind_; }
    int width() const;
    int height() const;
    /// "laser_scanner" or "pinhole".
    std::string kind_name() const;

    /// Unit ray direction of continuous pixel coordinates (u, v), sensor frame.
    Eigen::Vector3d ray(double u, double v) const;
    /// Continuous pixel coordinates of a point in the sensor frame, or nullopt
    /// when it is behind the sensor (laser: outside +-90 degrees; pinhole: z <=
    /// 0). The result may lie outside the image; callers check 0 <= u < width.
    std::optional<Eigen::Vector2d> project(
        const Eigen::Vector3d& p_sensor) const;

    /// Largest range the sensor reports, m (laser: the ambiguity interval;
    /// pinhole: max_range_m).
    double max_range_m() const;
    /// Smallest range the sensor reports, m (laser: 0; pinhole: min_range_m).
    double min_range_m() const;
    /// Range quantisation step, m (laser: ambiguity / 2^bits; pinhole: 0 = not
    /// quantised).
    double range_step_m() const;

    /// Parameters of a laser scanner (meaningful when kind() is laser_scanner).
    const LaserScannerParams& laser_params() const { return laser_; }
    /// Parameters of a pinhole camera (meaningful when kind() is pinhole).
    const PinholeParams& pinhole_params() const { return pinhole_; }

private:
    Kind kind_ = Kind::laser_scanner;
    LaserScannerParams laser_;
    PinholeParams pinhole_;
};

}  // namespace artisan
