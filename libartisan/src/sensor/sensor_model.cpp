#include "artisan/sensor/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "artisan/core/error.h"

namespace artisan {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

void require(bool ok, const std::string& field, const std::string& rule,
             double value) {
    if (!ok) {
        std::ostringstream os;
        os << field << " must be " << rule << ", got " << value;
        throw InputError(os.str());
    }
}

}  // namespace

SensorModel SensorModel::laser_scanner(const LaserScannerParams& params) {
    const std::string p = "LaserScannerParams.";
    require(params.width_px > 0, p + "width_px", "> 0", params.width_px);
    require(params.height_px > 0, p + "height_px", "> 0", params.height_px);
    require(params.fov_h_deg > 0 && params.fov_h_deg <= 360, p + "fov_h_deg",
            "in (0, 360]", params.fov_h_deg);
    require(params.fov_v_deg > 0 && params.fov_v_deg <= 180, p + "fov_v_deg",
            "in (0, 180]", params.fov_v_deg);
    require(params.range_bits >= 1 && params.range_bits <= 32, p + "range_bits",
            "in [1, 32]", params.range_bits);
    require(params.ambiguity_m > 0 && std::isfinite(params.ambiguity_m),
            p + "ambiguity_m", "> 0 and finite", params.ambiguity_m);
    require(params.standoff_m >= 0 && std::isfinite(params.standoff_m),
            p + "standoff_m", ">= 0 and finite", params.standoff_m);
    SensorModel s;
    s.kind_ = Kind::laser_scanner;
    s.laser_ = params;
    return s;
}

SensorModel SensorModel::pinhole(const PinholeParams& params) {
    const std::string p = "PinholeParams.";
    require(params.width_px > 0, p + "width_px", "> 0", params.width_px);
    require(params.height_px > 0, p + "height_px", "> 0", params.height_px);
    require(params.fx_px > 0 && std::isfinite(params.fx_px), p + "fx_px",
            "> 0 and finite", params.fx_px);
    require(params.fy_px > 0 && std::isfinite(params.fy_px), p + "fy_px",
            "> 0 and finite", params.fy_px);
    require(std::isfinite(params.cx_px), p + "cx_px", "finite", params.cx_px);
    require(std::isfinite(params.cy_px), p + "cy_px", "finite", params.cy_px);
    require(params.min_range_m >= 0, p + "min_range_m", ">= 0",
            params.min_range_m);
    require(std::isfinite(params.max_range_m) &&
                params.max_range_m > params.min_range_m,
            p + "max_range_m", "finite and > min_range_m", params.max_range_m);
    SensorModel s;
    s.kind_ = Kind::pinhole;
    s.pinhole_ = params;
    return s;
}

int SensorModel::width() const {
    return kind_ == Kind::laser_scanner ? laser_.width_px : pinhole_.width_px;
}

int SensorModel::height() const {
    return kind_ == Kind::laser_scanner ? laser_.height_px : pinhole_.height_px;
}

std::string SensorModel::kind_name() const {
    return kind_ == Kind::laser_scanner ? "laser_scanner" : "pinhole";
}

Eigen::Vector3d SensorModel::ray(double u, double v) const {
    if (kind_ == Kind::laser_scanner) {
        const double w = laser_.width_px, h = laser_.height_px;
        const double theta =
            (u - (w - 1) / 2) * laser_.fov_h_deg * kDegToRad / w;
        const double phi = (v - (h - 1) / 2) * laser_.fov_v_deg * kDegToRad / h;
        return {std::cos(phi) * std::sin(theta), std::sin(phi),
                std::cos(phi) * std::cos(theta)};
    }
    return Eigen::Vector3d((u - pinhole_.cx_px) / pinhole_.fx_px,
                           (v - pinhole_.cy_px) / pinhole_.fy_px, 1.0)
        .normalized();
}

std::optional<Eigen::Vector2d> SensorModel::project(
    const Eigen::Vector3d& p_sensor) const {
    if (!p_sensor.allFinite()) return std::nullopt;
    if (kind_ == Kind::laser_scanner) {
        const double r = p_sensor.norm();
        // Behind the sensor: azimuth outside +-90 degrees, i.e. z < 0.
        if (r == 0 || p_sensor.z() < 0) return std::nullopt;
        const double phi = std::asin(std::clamp(p_sensor.y() / r, -1.0, 1.0));
        const double theta = std::atan2(p_sensor.x(), p_sensor.z());
        const double w = laser_.width_px, h = laser_.height_px;
        const double u =
            theta * w / (laser_.fov_h_deg * kDegToRad) + (w - 1) / 2;
        const double v = phi * h / (laser_.fov_v_deg * kDegToRad) + (h - 1) / 2;
        return Eigen::Vector2d(u, v);
    }
    if (p_sensor.z() <= 0) return std::nullopt;
    return Eigen::Vector2d(
        pinhole_.fx_px * p_sensor.x() / p_sensor.z() + pinhole_.cx_px,
        pinhole_.fy_px * p_sensor.y() / p_sensor.z() + pinhole_.cy_px);
}

double SensorModel::max_range_m() const {
    return kind_ == Kind::laser_scanner ? laser_.ambiguity_m
                                        : pinhole_.max_range_m;
}

double SensorModel::min_range_m() const {
    return kind_ == Kind::laser_scanner ? 0.0 : pinhole_.min_range_m;
}

double SensorModel::range_step_m() const {
    return kind_ == Kind::laser_scanner
               ? laser_.ambiguity_m / std::ldexp(1.0, laser_.range_bits)
               : 0.0;
}

}  // namespace artisan
