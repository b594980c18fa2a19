#include "common/png_canvas.h"

#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "artisan/core/error.h"

namespace artisan::tools {

PngCanvas::PngCanvas(int width_px, int height_px, std::uint8_t grey)
    : w_(width_px),
      h_(height_px),
      rgb_(std::size_t(width_px) * height_px * 3, grey) {
    if (width_px <= 0 || height_px <= 0 || width_px > 20000 ||
        height_px > 20000)
        throw InputError("PngCanvas: size must be in [1, 20000] px, got " +
                         std::to_string(width_px) + "x" +
                         std::to_string(height_px));
}

void PngCanvas::set(int x, int y, std::uint8_t r, std::uint8_t g,
                    std::uint8_t b) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    std::uint8_t* p = &rgb_[(std::size_t(y) * w_ + x) * 3];
    p[0] = r;
    p[1] = g;
    p[2] = b;
}

void PngCanvas::fill_rect(int x0, int y0, int x1, int y1, std::uint8_t r,
                          std::uint8_t g, std::uint8_t b) {
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) set(x, y, r, g, b);
}

void PngCanvas::line(int x0, int y0, int x1, int y1, std::uint8_t r,
                     std::uint8_t g, std::uint8_t b) {
    int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1, dy = -std::abs(y1 - y0),
        sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (int guard = 0; guard < 100000; ++guard) {
        set(x0, y0, r, g, b);
        if (x0 == x1 && y0 == y1) break;
        int e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            x0 += sx;
        }
        if (e2 <= dx) {
            err += dx;
            y0 += sy;
        }
    }
}

void PngCanvas::text(int x, int y, const std::string& s, int scale,
                     std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    // 3x5 glyphs, one row per 3-bit mask, top to bottom.
    auto glyph = [](char c) -> const char* {
        switch (c) {
            case '0':
                return "\7\5\5\5\7";
            case '1':
                return "\2\6\2\2\7";
            case '2':
                return "\7\1\7\4\7";
            case '3':
                return "\7\1\7\1\7";
            case '4':
                return "\5\5\7\1\1";
            case '5':
                return "\7\4\7\1\7";
            case '6':
                return "\7\4\7\5\7";
            case '7':
                return "\7\1\1\1\1";
            case '8':
                return "\7\5\7\5\7";
            case '9':
                return "\7\5\7\1\7";
            case '.':
                return "\0\0\0\0\2";
            case '-':
                return "\0\0\7\0\0";
            case ':':
                return "\0\2\0\2\0";
            case '#':
                return "\5\7\5\7\5";
            default:
                return "\0\0\0\0\0";
        }
    };
    for (std::size_t k = 0; k < s.size(); ++k) {
        const char* gl = glyph(s[k]);
        for (int row = 0; row < 5; ++row)
            for (int col = 0; col < 3; ++col)
                if (gl[row] & (4 >> col))
                    fill_rect(x + int(k) * 4 * scale + col * scale,
                              y + row * scale,
                              x + int(k) * 4 * scale + (col + 1) * scale,
                              y + (row + 1) * scale, r, g, b);
    }
}

namespace {

/// Writes the canvas through libpng to `fp` (a file) or, when null, into
/// `bytes` (`what` names the target in errors).
void encode_png(int w, int h, const std::vector<std::uint8_t>& rgb, FILE* fp,
                std::vector<std::uint8_t>* bytes, const std::string& what) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr,
                                              nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        throw FormatError(what + ": libpng could not start");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw FormatError(what + ": libpng failed while writing");
    }
    if (fp) {
        png_init_io(png, fp);
    } else {
        png_set_write_fn(
            png, bytes,
            [](png_structp p, png_bytep data, png_size_t n) {
                auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(p));
                out->insert(out->end(), data, data + n);
            },
            nullptr);
    }
    png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; ++y)
        png_write_row(png,
                      const_cast<png_bytep>(&rgb[std::size_t(y) * w * 3]));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
}

}  // namespace

void PngCanvas::write(const std::filesystem::path& path) const {
    std::unique_ptr<FILE, int (*)(FILE*)> fp(std::fopen(path.c_str(), "wb"),
                                             &std::fclose);
    if (!fp) throw FormatError(path.string() + ": cannot open for writing");
    encode_png(w_, h_, rgb_, fp.get(), nullptr, path.string());
}

std::vector<std::uint8_t> PngCanvas::encode() const {
    std::vector<std::uint8_t> bytes;
    encode_png(w_, h_, rgb_, nullptr, &bytes, "PNG in memory");
    return bytes;
}

}  // namespace artisan::tools
