#pragma once
/// \file
/// A small RGB canvas written as PNG (libpng), for pictures people look at.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace artisan::tools {

/// 8-bit RGB raster, origin top-left.
class PngCanvas {
public:
    PngCanvas(int width_px, int height_px, std::uint8_t grey = 255);
    int width() const { return w_; }
    int height() const { return h_; }
    /// Sets one pixel (ignored outside the canvas).
    void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b);
    /// The colour of one pixel (inside the canvas).
    std::array<std::uint8_t, 3> at(int x, int y) const {
        const std::uint8_t* p = &rgb_[(std::size_t(y) * std::size_t(w_) + std::size_t(x)) * 3];
        return {p[0], p[1], p[2]};
    }
    /// Filled rectangle [x0, x1) x [y0, y1).
    void fill_rect(int x0, int y0, int x1, int y1, std::uint8_t r,
                   std::uint8_t g, std::uint8_t b);
    /// Line from (x0, y0) to (x1, y1), Bresenham.
    void line(int x0, int y0, int x1, int y1, std::uint8_t r, std::uint8_t g,
              std::uint8_t b);
    /// Draws decimal digits (and '.', '-', ':', ' ') with a built-in 3x5 font,
    /// scale s px per dot.
    void text(int x, int y, const std::string& s, int scale, std::uint8_t r,
              std::uint8_t g, std::uint8_t b);
    /// Writes the canvas. \throws FormatError naming the file.
    void write(const std::filesystem::path& path) const;
    /// The PNG file's bytes (for an HTTP response).
    std::vector<std::uint8_t> encode() const;

private:
    int w_, h_;
    std::vector<std::uint8_t> rgb_;
};

}  // namespace artisan::tools
