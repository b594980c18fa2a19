// A small PLY reader (ascii, binary little and big endian) for point clouds
// and meshes, and a binary little-endian writer.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/mesh/mesh_io.h"
#include "artisan/sensor/range_image_io.h"

namespace artisan {
namespace {

enum class PlyFormat { ascii, binary_le, binary_be };

struct PlyProperty {
    std::string name;
    int type = 0;  // bytes of the value type, negative = signed int,
    bool is_float = false;
    bool is_list = false;
    int count_type = 0;  // list count type (same encoding as type)
    bool count_float = false;
};

struct PlyElement {
    std::string name;
    std::size_t count = 0;
    std::vector<PlyProperty> props;
};

/// Parses a PLY scalar type name into (size, signed, float). False if unknown.
bool parse_type(const std::string& t, int& size, bool& is_float) {
    struct T {
        const char* name;
        int size;
        bool f;
    };
    static constexpr T kTypes[] = {
        {"char", -1, false},  {"int8", -1, false},  {"uchar", 1, false},
        {"uint8", 1, false},  {"short", -2, false}, {"int16", -2, false},
        {"ushort", 2, false}, {"uint16", 2, false}, {"int", -4, false},
        {"int32", -4, false}, {"uint", 4, false},   {"uint32", 4, false},
        {"float", 4, true},   {"float32", 4, true}, {"double", 8, true},
        {"float64", 8, true}};
    for (const T& k : kTypes)
        if (t == k.name) {
            size = k.size;
            is_float = k.f;
            return true;
        }
    return false;
}

/// Reads values of a PLY body, ascii tokens or binary bytes.
class PlyBody {
public:
    PlyBody(std::string data, PlyFormat format, std::string file)
        : data_(std::move(data)), format_(format), file_(std::move(file)) {}

    /// Element and item being read, for error messages.
    void set_context(const PlyElement* element, std::size_t item) {
        element_ = element;
        item_ = item;
    }
    std::string where() const {
        return "element '" + element_->name + "' item " +
               std::to_string(item_) + " of " + std::to_string(element_->count);
    }

    /// Next value of the given type.
    double next(int type, bool is_float) {
        if (format_ == PlyFormat::ascii) {
            while (pos_ < data_.size() &&
                   std::isspace(static_cast<unsigned char>(data_[pos_])))
                ++pos_;
            if (pos_ >= data_.size()) truncated();
            const std::size_t start = pos_;
            while (pos_ < data_.size() &&
                   !std::isspace(static_cast<unsigned char>(data_[pos_])))
                ++pos_;
            const std::string tok = data_.substr(start, pos_ - start);
            char* end = nullptr;
            const double v = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || *end != '\0')
                throw FormatError(file_ + ": " + where() + ": '" + tok +
                                  "' is not a number");
            return v;
        }
        const int size = std::abs(type);
        if (data_.size() - pos_ < std::size_t(size)) truncated();
        unsigned char b[8];
        std::memcpy(b, data_.data() + pos_, std::size_t(size));
        pos_ += std::size_t(size);
        const bool big = format_ == PlyFormat::binary_be;
        if (big != (std::endian::native == std::endian::big))
            std::reverse(b, b + size);
        if (is_float) {
            if (size == 4) {
                float f;
                std::memcpy(&f, b, 4);
                return f;
            }
            double d;
            std::memcpy(&d, b, 8);
            return d;
        }
        switch (type) {
            case -1:
                return double(std::int8_t(b[0]));
            case 1:
                return double(b[0]);
            case -2: {
                std::int16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case 2: {
                std::uint16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case -4: {
                std::int32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            default: {
                std::uint32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
        }
    }

private:
    [[noreturn]] void truncated() const {
        throw FormatError(file_ + ": " + where() +
                          ": unexpected end of file (truncated)");
    }
    std::string data_;
    PlyFormat format_;
    std::string file_;
    std::size_t pos_ = 0;
    const PlyElement* element_ = nullptr;
    std::size_t item_ = 0;
};

}  // namespace

PlyScene read_ply_scene(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream is(path, std::ios::binary);
    if (!is) throw FormatError(file + ": cannot open for reading");
    std::string line;
    if (!std::getline(is, line) || (line != "ply" && line != "ply\r"))
        throw FormatError(file + ": first line is not 'ply' (not a PLY file)");
    PlyFormat format = PlyFormat::ascii;
    bool has_format = false, has_end = false;
    std::vector<PlyElement> elements;
    while (std::getline(is, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key.empty() || key == "comment" || key == "obj_info") continue;
        if (key == "end_header") {
            has_end = true;
            break;
        }
        if (key == "format") {
            std::string f, version;
            ls >> f >> version;
            if (f == "ascii")
                format = PlyFormat::ascii;
            else if (f == "binary_little_endian")
                format = PlyFormat::binary_le;
            else if (f == "binary_big_endian")
                format = PlyFormat::binary_be;
            else
                throw FormatError(file + ": format '" + f +
                                  "' is not ascii, binary_little_endian or "
                                  "binary_big_endian");
            has_format = true;
        } else if (key == "element") {
            PlyElement e;
            long long count = -1;
            ls >> e.name >> count;
            if (e.name.empty() || count < 0)
                throw FormatError(file + ": bad element line '" + line + "'");
            e.count = std::size_t(count);
            elements.push_back(e);
        } else if (key == "property") {
            if (elements.empty())
                throw FormatError(file + ": property before any element");
            PlyProperty p;
            std::string t;
            ls >> t;
            if (t == "list") {
                std::string ct, it;
                ls >> ct >> it >> p.name;
                p.is_list = true;
                if (!parse_type(ct, p.count_type, p.count_float) ||
                    p.count_float)
                    throw FormatError(file + ": property list '" + p.name +
                                      "' has a bad count type '" + ct + "'");
                if (!parse_type(it, p.type, p.is_float))
                    throw FormatError(file + ": property list '" + p.name +
                                      "' has an unknown type '" + it + "'");
            } else {
                ls >> p.name;
                if (!parse_type(t, p.type, p.is_float))
                    throw FormatError(file + ": property '" + p.name +
                                      "' has an unknown type '" + t + "'");
            }
            if (p.name.empty())
                throw FormatError(file + ": property line '" + line +
                                  "' has no name");
            elements.back().props.push_back(p);
        } else {
            throw FormatError(file + ": unknown header line '" + line + "'");
        }
    }
    if (!has_format) throw FormatError(file + ": header has no format line");
    if (!has_end) throw FormatError(file + ": header has no end_header");

    const PlyElement* vertex = nullptr;
    for (const auto& e : elements)
        if (e.name == "vertex") vertex = &e;
    if (!vertex) throw FormatError(file + ": element 'vertex' missing");
    int xyz[3] = {-1, -1, -1}, intensity = -1;
    for (std::size_t i = 0; i < vertex->props.size(); ++i) {
        const auto& p = vertex->props[i];
        if (p.is_list) continue;
        if (p.name == "x") xyz[0] = int(i);
        if (p.name == "y") xyz[1] = int(i);
        if (p.name == "z") xyz[2] = int(i);
        if (p.name == "intensity") intensity = int(i);
    }
    const char* axis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
        if (xyz[a] < 0)
            throw FormatError(file + ": vertex property '" + axis[a] +
                              "' missing");

    PlyBody body(std::string(std::istreambuf_iterator<char>(is),
                             std::istreambuf_iterator<char>()),
                 format, file);
    PlyScene scene;
    scene.points.resize(Eigen::Index(vertex->count), 3);
    if (intensity >= 0) scene.intensity.resize(vertex->count);
    std::vector<Eigen::Vector3i> tris;
    std::vector<double> values;
    std::vector<int> poly;
    for (const auto& e : elements) {
        const bool is_vertex = &e == vertex, is_face = e.name == "face";
        for (std::size_t item = 0; item < e.count; ++item) {
            body.set_context(&e, item);
            values.assign(e.props.size(), 0.0);
            for (std::size_t k = 0; k < e.props.size(); ++k) {
                const auto& p = e.props[k];
                if (!p.is_list) {
                    values[k] = body.next(p.type, p.is_float);
                    continue;
                }
                const double c = body.next(p.count_type, false);
                if (c < 0 || c != std::floor(c))
                    throw FormatError(file + ": " + body.where() + ": list '" +
                                      p.name + "' has a bad count");
                const bool indices = is_face && (p.name == "vertex_indices" ||
                                                 p.name == "vertex_index");
                poly.clear();
                for (long long j = 0; j < (long long)c; ++j) {
                    const double idx = body.next(p.type, p.is_float);
                    if (!indices) continue;
                    if (idx < 0 || idx >= double(vertex->count))
                        throw FormatError(
                            file + ": " + body.where() + ": vertex index " +
                            std::to_string((long long)idx) + " out of range (" +
                            std::to_string(vertex->count) + " vertices)");
                    poly.push_back(int(idx));
                }
                for (std::size_t j = 2; j < poly.size(); ++j)
                    tris.emplace_back(poly[0], poly[j - 1], poly[j]);
            }
            if (is_vertex) {
                for (int a = 0; a < 3; ++a)
                    scene.points(Eigen::Index(item), a) =
                        values[std::size_t(xyz[a])];
                if (intensity >= 0)
                    scene.intensity[item] =
                        float(values[std::size_t(intensity)]);
            }
        }
    }
    scene.faces.resize(Eigen::Index(tris.size()), 3);
    for (std::size_t i = 0; i < tris.size(); ++i)
        scene.faces.row(Eigen::Index(i)) = tris[i].transpose();
    return scene;
}

void write_ply_scene(const std::filesystem::path& path, const PlyScene& scene) {
    write_ply(path, scene.points, scene.faces, {}, scene.intensity);
}

}  // namespace artisan
