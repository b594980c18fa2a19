#include "artisan/import/import_mesh.h"

#include <assimp/Importer.hpp>
#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "artisan/core/error.h"
#include "artisan/core/units.h"

namespace artisan::import {
namespace {

std::string lower_ext(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return e;
}

/// Metres per unit declared by a Collada file's <asset><unit meter=".."/>, or 0
/// if none.
double collada_unit(const std::filesystem::path& path) {
    std::ifstream is(path);
    std::string head(16384, '\0');
    is.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(is.gcount()));
    std::smatch m;
    static const std::regex unit_re(
        R"(<unit\b[^>]*\bmeter\s*=\s*["']([^"']+)["'])");
    if (std::regex_search(head, m, unit_re)) {
        try {
            double v = std::stod(m[1].str());
            if (v > 0 && std::isfinite(v)) return v;
        } catch (...) {
        }
        throw FormatError(path.string() + ": Collada <unit meter=\"" +
                          m[1].str() + "\"> is not a positive number");
    }
    return 0;
}

std::string unit_name_for(double metres) {
    for (const char* n : {"m", "cm", "mm", "in", "ft"})
        if (std::abs(*metres_per_unit(n) - metres) < 1e-12 * metres) return n;
    return fmt::format("{:g} m", metres);
}

/// Checks that element counts announced by an OFF or PLY header fit in the
/// file: a header that promises 10^11 faces would otherwise make assimp
/// allocate and loop for minutes.
void check_header_counts(const std::filesystem::path& path,
                         const std::string& ext, std::uintmax_t size) {
    if (ext != ".off" && ext != ".ply") return;
    std::ifstream is(path, std::ios::binary);
    std::string line;
    auto too_big = [&](const char* what, double count, double min_bytes) {
        if (count * min_bytes > double(size))
            throw FormatError(
                fmt::format("{}: the header announces {:.0f} {} but the file "
                            "has only {} bytes",
                            path.string(), count, what, size));
    };
    if (ext == ".off") {
        // "OFF" (possibly with the counts on the same line), comments, then "nv
        // nf ne".
        std::string tok;
        if (!(is >> tok)) return;
        if (tok.rfind("OFF", std::string::npos) == std::string::npos) return;
        double nv = 0, nf = 0;
        while (is >> tok) {
            if (tok[0] == '#') {
                std::getline(is, line);
                continue;
            }
            try {
                nv = std::stod(tok);
            } catch (...) {
                return;  // not a count: let assimp report it
            }
            if (!(is >> nf)) return;
            break;
        }
        too_big("vertices", nv, 6.0);  // "0 0 0\n"
        too_big("faces", nf, 8.0);     // "3 0 1 2\n"
        return;
    }
    // PLY: "element NAME COUNT" lines until end_header.
    bool binary = false;
    for (int n = 0; n < 1000 && std::getline(is, line); ++n) {
        if (line.rfind("format", 0) == 0)
            binary = line.find("binary") != std::string::npos;
        if (line.rfind("element", 0) == 0) {
            std::istringstream ls(line);
            std::string kw, name;
            double count = 0;
            if (ls >> kw >> name >> count)
                too_big(("'" + name + "' elements").c_str(), count,
                        binary ? 1.0 : 2.0);
        }
        if (line.rfind("end_header", 0) == 0) break;
    }
}

/// OBJ statements assimp repairs silently but that mean the file is broken: a
/// face ("f") with fewer than three vertices. Materials used but never defined
/// are only warned about (a missing .mtl file is common and harmless for
/// geometry).
void check_obj_statements(const std::filesystem::path& path,
                          std::vector<std::string>& warnings) {
    std::ifstream is(path);
    std::string line;
    std::set<std::string> used;
    bool has_mtllib = false;
    for (std::size_t n = 1; std::getline(is, line); ++n) {
        std::istringstream ls(line);
        std::string kw;
        if (!(ls >> kw)) continue;
        if (kw == "f") {
            int count = 0;
            std::string v;
            while (ls >> v) ++count;
            if (count < 3)
                throw FormatError(
                    fmt::format("{}: line {}: face statement with {} vertices "
                                "(needs at least 3)",
                                path.string(), n, count));
        } else if (kw == "usemtl") {
            std::string name;
            ls >> name;
            used.insert(name);
        } else if (kw == "mtllib") {
            has_mtllib = true;
        }
    }
    if (!used.empty() && !has_mtllib)
        warnings.push_back(
            fmt::format("{}: uses {} material(s) but names no material library",
                        path.string(), used.size()));
}

struct Soup {
    std::vector<Eigen::Vector3d> v;
    std::vector<Eigen::Vector3i> f;
};

void flatten(const aiScene* scene, const aiNode* node,
             const aiMatrix4x4& parent, double scale,
             const std::filesystem::path& path, Soup& soup, ImportResult& r) {
    ++r.nodes;
    const aiMatrix4x4 T = parent * node->mTransformation;
    const double det = T.Determinant();
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
        ++r.instances;
        const int base = static_cast<int>(soup.v.size());
        for (unsigned i = 0; i < m->mNumVertices; ++i) {
            const aiVector3D& q = m->mVertices[i];
            if (!std::isfinite(q.x) || !std::isfinite(q.y) ||
                !std::isfinite(q.z))
                throw FormatError(
                    fmt::format("{}: mesh {} ('{}') vertex {} has a non-finite "
                                "coordinate ({}, {}, {})",
                                path.string(), node->mMeshes[k],
                                m->mName.C_Str(), i, q.x, q.y, q.z));
            aiVector3D t = T * q;
            Eigen::Vector3d p(double(t.x), double(t.y), double(t.z));
            p *= scale;
            if (!p.allFinite())
                throw FormatError(fmt::format(
                    "{}: node '{}' transform makes vertex {} of mesh {} "
                    "non-finite",
                    path.string(), node->mName.C_Str(), i, node->mMeshes[k]));
            soup.v.push_back(p);
        }
        for (unsigned i = 0; i < m->mNumFaces; ++i) {
            const aiFace& face = m->mFaces[i];
            if (face.mNumIndices != 3) {
                ++r.non_triangle_primitives;
                continue;
            }
            Eigen::Vector3i t(base + int(face.mIndices[0]),
                              base + int(face.mIndices[1]),
                              base + int(face.mIndices[2]));
            if (det < 0) std::swap(t[1], t[2]);
            soup.f.push_back(t);
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
        flatten(scene, node->mChildren[c], T, scale, path, soup, r);
}

}  // namespace

std::string supported_extensions() {
    Assimp::Importer imp;
    std::string s;
    imp.GetExtensionList(s);
    return s;
}

ImportResult import_mesh(const std::filesystem::path& path,
                         const ImportParams& params) {
    ImportResult r;
    auto user_scale = metres_per_unit(params.unit);
    if (!user_scale)
        throw InputError("unknown unit '" + params.unit + "' (use " +
                         unit_names() + ")");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw FormatError(path.string() + ": no such file");
    if (std::filesystem::is_directory(path, ec))
        throw FormatError(path.string() + ": is a directory");
    {
        std::ifstream probe(path, std::ios::binary);
        if (!probe)
            throw FormatError(path.string() + ": cannot be opened for reading");
    }
    const auto size = std::filesystem::file_size(path, ec);
    if (ec)
        throw FormatError(path.string() +
                          ": cannot read the file size: " + ec.message());
    if (size == 0) throw FormatError(path.string() + ": the file is empty");

    const std::string ext0 = lower_ext(path);
    check_header_counts(path, ext0, size);
    if (ext0 == ".obj") check_obj_statements(path, r.warnings);

    Assimp::Importer importer;
    // Keep all geometry as written: our own cleaning counts what it merges and
    // drops.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, 0);
    // Keep the file's own axes: no Y-up conversion of Collada Z_UP files.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION,
                             true);
    const unsigned flags = aiProcess_Triangulate |
                           aiProcess_ValidateDataStructure |
                           aiProcess_SortByPType;
    const aiScene* scene = nullptr;
    try {
        scene = importer.ReadFile(path.string(), flags);
    } catch (const std::exception& e) {
        throw FormatError(path.string() + ": assimp failed: " + e.what());
    }
    if (!scene) {
        std::string why = importer.GetErrorString();
        if (why.empty()) why = "unknown error";
        throw FormatError(path.string() +
                          ": cannot be read as a 3-D model: " + why);
    }
    if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
        throw FormatError(path.string() +
                          ": the file is incomplete (assimp flagged the scene "
                          "as incomplete)");
    {
        const std::string ext = lower_ext(path);
        const aiImporterDesc* desc =
            importer.GetImporterInfo(importer.GetImporterIndex(ext.c_str()));
        r.format = desc ? desc->mName : ext;
    }
    r.meshes = scene->mNumMeshes;
    if (scene->mNumMeshes == 0 || !scene->mRootNode)
        throw FormatError(path.string() + ": contains no meshes");

    // Units.
    const std::string ext = lower_ext(path);
    double scale = *user_scale;
    r.unit = params.unit;
    r.unit_source = "option";
    double declared = 0;
    if (ext == ".gltf" || ext == ".glb")
        declared = 1.0;  // glTF 2.0 spec: units are metres
    if (ext == ".dae") declared = collada_unit(path);
    if (declared > 0) {
        // assimp's Collada loader already scales the root node by <unit meter>,
        // so the flattened coordinates are metres; glTF is metres as written.
        // Either way nothing is left to apply.
        scale = 1.0;
        r.unit = unit_name_for(declared);
        r.unit_source = "file";
        if (params.unit_is_explicit &&
            std::abs(*user_scale - declared) > 1e-12 * declared)
            r.warnings.push_back(fmt::format(
                "{}: the file declares its unit ({}); --unit {} ignored",
                path.string(), r.unit, params.unit));
    }
    r.metres_per_unit = declared > 0 ? declared : scale;

    Soup soup;
    aiMatrix4x4 parent;  // identity
    if (ext == ".3ds") {
        // assimp's 3DS loader always rotates the root by -90 deg about x (Z-up
        // to Y-up) and has no switch for it; undo it so the model keeps the
        // axes it was authored in.
        parent = aiMatrix4x4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
    }
    flatten(scene, scene->mRootNode, parent, scale, path, soup, r);
    if (soup.f.empty())
        throw FormatError(fmt::format(
            "{}: contains no triangles ({} meshes, {} non-triangle primitives)",
            path.string(), r.meshes, r.non_triangle_primitives));
    Points3 V(static_cast<Eigen::Index>(soup.v.size()), 3);
    for (std::size_t i = 0; i < soup.v.size(); ++i)
        V.row(static_cast<Eigen::Index>(i)) = soup.v[i];
    Faces3 F(static_cast<Eigen::Index>(soup.f.size()), 3);
    for (std::size_t i = 0; i < soup.f.size(); ++i)
        F.row(static_cast<Eigen::Index>(i)) = soup.f[i];
    CleanResult cleaned;
    try {
        cleaned = clean_triangle_soup(V, F, params.clean);
    } catch (const InputError& e) {
        throw FormatError(path.string() + ": " + e.what());
    }
    if (cleaned.mesh.n_faces() == 0)
        throw FormatError(
            path.string() +
            ": no valid triangles left after removing degenerate faces");
    r.mesh = std::move(cleaned.mesh);
    r.clean = cleaned.report;
    return r;
}

}  // namespace artisan::import
