// artisan world export: the accepted detections of a workspace as a glTF 2
// scene (see world_export.h).
#include "artisan/world_export.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <unistd.h>

#include "artisan/core/error.h"
#include "artisan/mesh/compute_vertex_normals.h"
#include "artisan/mesh/mesh.h"
#include "artisan/modeldb/model_database.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// One accepted detection and where it came from.
struct WorldObject {
    modeldb::DetectionRecord det;
    modeldb::ScanRecord scan;
    modeldb::RunRecord run;
    json fit;  ///< the stored fit, null = none
    std::string mesh_key;  ///< "model:<db>|<name>" or "cylinder"
};

/// A triangle mesh to store once: float32 positions and normals, uint32
/// indices.
struct MeshData {
    std::string name;
    std::vector<float> positions, normals;
    std::vector<std::uint32_t> indices;
};

std::vector<WorldObject> collect_objects(const modeldb::Workspace& ws,
                                         const WorldExportOptions& options) {
    std::map<std::int64_t, modeldb::RunRecord> runs;
    for (auto& r : ws.runs()) runs[r.id] = r;
    std::map<std::int64_t, modeldb::ScanRecord> scans;
    for (auto& s : ws.scans()) scans[s.id] = s;
    std::vector<WorldObject> out;
    for (const modeldb::DetectionRecord& d : ws.accepted()) {
        WorldObject o{d, scans.at(runs.at(d.run_id).scan_id), runs.at(d.run_id), nullptr, ""};
        if (!d.fit_json.empty()) o.fit = json::parse(d.fit_json, nullptr, false);
        if (o.fit.is_discarded())
            throw FormatError(fmt::format("{}: detection {}: its stored fit is not JSON",
                                          ws.path().string(), d.id));
        const bool cylinder = o.fit.is_object() && o.fit.value("kind", "") == "cylinder";
        const std::string db = options.db.empty() ? o.run.db_path : options.db;
        o.mesh_key = cylinder ? std::string("cylinder") : "model:" + db + "|" + d.found.model;
        out.push_back(std::move(o));
    }
    return out;
}

MeshData mesh_data(const std::string& name, const Mesh& mesh) {
    MeshData m;
    m.name = name;
    const Points3 V = mesh_vertices(mesh);
    const Faces3 F = mesh_faces(mesh);
    const Normals3 N = compute_vertex_normals(mesh);
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
        Eigen::Vector3d n = N.row(i).transpose();
        // glTF asks for unit normals: a vertex of degenerate faces only gets
        // one pointing anywhere.
        if (!(n.norm() > 1e-12) || !n.allFinite()) n = Eigen::Vector3d::UnitZ();
        n.normalize();
        for (int c = 0; c < 3; ++c) {
            m.positions.push_back(float(V(i, c)));
            m.normals.push_back(float(n(c)));
        }
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int c = 0; c < 3; ++c) m.indices.push_back(std::uint32_t(F(f, c)));
    return m;
}

/// A closed cylinder of radius 1 and length 1 along z, centred on the origin
/// (scaled per node): 48 sides, flat caps, normals per side and cap.
MeshData unit_cylinder() {
    constexpr int kSides = 48;
    MeshData m;
    m.name = "cylinder (fitted, unit)";
    auto vertex = [&](double x, double y, double z, const Eigen::Vector3d& n) {
        m.positions.insert(m.positions.end(), {float(x), float(y), float(z)});
        m.normals.insert(m.normals.end(), {float(n.x()), float(n.y()), float(n.z())});
        return std::uint32_t(m.positions.size() / 3 - 1);
    };
    for (int k = 0; k < kSides; ++k) {  // sides: two vertices per angle
        const double a = 2 * M_PI * k / kSides;
        const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
        vertex(n.x(), n.y(), -0.5, n);
        vertex(n.x(), n.y(), 0.5, n);
    }
    for (int k = 0; k < kSides; ++k) {
        const std::uint32_t a = 2 * k, b = 2 * ((k + 1) % kSides);
        m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
    for (double z : {-0.5, 0.5}) {  // caps
        const Eigen::Vector3d n(0, 0, z < 0 ? -1 : 1);
        const std::uint32_t c = vertex(0, 0, z, n);
        const std::uint32_t first = c + 1;
        for (int k = 0; k < kSides; ++k) {
            const double a = 2 * M_PI * k / kSides;
            vertex(std::cos(a), std::sin(a), z, n);
        }
        for (int k = 0; k < kSides; ++k) {
            const std::uint32_t a = first + k, b = first + (k + 1) % kSides;
            if (z < 0)
                m.indices.insert(m.indices.end(), {c, b, a});
            else
                m.indices.insert(m.indices.end(), {c, a, b});
        }
    }
    return m;
}

/// The distinct meshes the objects use, in first-use order.
std::vector<MeshData> load_meshes(const std::vector<WorldObject>& objects,
                                  const WorldExportOptions& options,
                                  std::map<std::string, int>& index_of) {
    std::vector<MeshData> meshes;
    std::map<std::string, std::unique_ptr<modeldb::ModelDatabase>> dbs;
    for (const WorldObject& o : objects) {
        if (index_of.count(o.mesh_key)) continue;
        if (o.mesh_key == "cylinder") {
            meshes.push_back(unit_cylinder());
        } else {
            const std::string db = options.db.empty() ? o.run.db_path : options.db;
            auto& handle = dbs[db];
            if (!handle)
                handle = std::make_unique<modeldb::ModelDatabase>(
                    db, modeldb::OpenOptions{.create = false, .read_only = true});
            if (!handle->find(o.det.found.model))
                throw InputError(fmt::format("{}: accepted model '{}' (detection {}) is not in it",
                                             db, o.det.found.model, o.det.id));
            const modeldb::ModelRecord rec = handle->load(o.det.found.model, false);
            const bool cad = options.surface == "cad" && rec.detail.n_faces() > 0;
            meshes.push_back(mesh_data(o.det.found.model, cad ? rec.detail : rec.mesh));
        }
        index_of[o.mesh_key] = int(meshes.size()) - 1;
    }
    return meshes;
}

/// Appends the meshes' bytes to `bin` with their accessors and buffer views.
json append_meshes(const std::vector<MeshData>& meshes, std::vector<std::uint8_t>& bin,
                   json& accessors, json& views) {
    auto view = [&](const void* data, std::size_t bytes, int target) {
        while (bin.size() % 4) bin.push_back(0);
        const std::size_t offset = bin.size();
        bin.resize(offset + bytes);
        std::memcpy(bin.data() + offset, data, bytes);
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes},
                         {"target", target}});
        return int(views.size()) - 1;
    };
    json out = json::array();
    for (const MeshData& m : meshes) {
        const std::size_t n = m.positions.size() / 3;
        Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) {
                lo(c) = std::min(lo(c), m.positions[3 * i + c]);
                hi(c) = std::max(hi(c), m.positions[3 * i + c]);
            }
        const int pv = view(m.positions.data(), m.positions.size() * 4, 34962);
        accessors.push_back({{"bufferView", pv}, {"componentType", 5126}, {"count", n},
                             {"type", "VEC3"}, {"min", {lo.x(), lo.y(), lo.z()}},
                             {"max", {hi.x(), hi.y(), hi.z()}}});
        const int pa = int(accessors.size()) - 1;
        const int nv = view(m.normals.data(), m.normals.size() * 4, 34962);
        accessors.push_back(
            {{"bufferView", nv}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
        const int na = int(accessors.size()) - 1;
        const int iv = view(m.indices.data(), m.indices.size() * 4, 34963);
        accessors.push_back({{"bufferView", iv}, {"componentType", 5125},
                             {"count", m.indices.size()}, {"type", "SCALAR"}});
        const int ia = int(accessors.size()) - 1;
        out.push_back({{"name", m.name},
                       {"primitives",
                        {{{"attributes", {{"POSITION", pa}, {"NORMAL", na}}},
                          {"indices", ia},
                          {"mode", 4}}}}});
    }
    return out;
}

/// The node transform of a fitted cylinder: the unit cylinder's frame (z =
/// the axis, origin = the centre, in the scan frame) scaled by radius and
/// length, then into the world.
Eigen::Matrix4d cylinder_to_world(const json& fit, const modeldb::ScanRecord& scan,
                                  std::int64_t id) {
    try {
        const Eigen::Vector3d c(fit.at("centre_m").at(0).get<double>(),
                                fit.at("centre_m").at(1).get<double>(),
                                fit.at("centre_m").at(2).get<double>());
        const Eigen::Vector3d z = Eigen::Vector3d(fit.at("axis").at(0).get<double>(),
                                                  fit.at("axis").at(1).get<double>(),
                                                  fit.at("axis").at(2).get<double>())
                                      .normalized();
        const double r = fit.at("radius_m").get<double>(), L = fit.at("length_m").get<double>();
        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
        T.topLeftCorner<3, 3>() =
            Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).toRotationMatrix() *
            Eigen::Vector3d(r, r, L).asDiagonal();
        T.topRightCorner<3, 1>() = c;
        return scan.sensor_to_world * T;
    } catch (const json::exception& e) {
        throw FormatError(fmt::format("detection {}: its cylinder fit lacks a field: {}", id,
                                      e.what()));
    }
}

/// What a node's extras and the summary say of an object.
json object_json(const WorldObject& o, const std::string& node_name) {
    return {{"node", node_name},
            {"model", o.det.found.model},
            {"detection_id", o.det.id},
            {"run_id", o.det.run_id},
            {"source_scan", o.scan.path},
            {"source_scan_sha256", o.scan.sha256},
            {"model_db", o.run.db_path},
            {"score", o.det.found.score},
            {"decision", modeldb::to_string(o.det.decision)},
            {"adjusted", o.det.adjusted_pose.has_value()},
            {"adjusted_how", o.det.adjusted_how},
            {"model_to_world", pose_to_json(model_to_world(o.det, o.scan))},
            {"model_to_scan", pose_to_json(o.det.pose())},
            {"found_model_to_scan", pose_to_json(o.det.found.pose)},
            {"fit", o.fit}};
}

/// A file name as a relative URI reference (RFC 3986: unreserved characters
/// kept, every other byte percent-encoded).
std::string uri_encoded(const std::string& name) {
    std::string out;
    for (unsigned char c : name) {
        if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~')
            out += char(c);
        else
            out += fmt::format("%{:02X}", c);
    }
    return out;
}

void write_file(const fs::path& path, const void* data, std::size_t bytes) {
    const fs::path tmp = path.string() + fmt::format(".tmp{}", ::getpid());
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw FormatError(tmp.string() + ": cannot be written");
        f.write(static_cast<const char*>(data), std::streamsize(bytes));
        f.flush();
        if (!f) throw FormatError(tmp.string() + ": writing failed (disk full?)");
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw FormatError(fmt::format("{}: cannot be replaced: {}", path.string(), ec.message()));
}

}  // namespace

Eigen::Matrix4d model_to_world(const modeldb::DetectionRecord& d, const modeldb::ScanRecord& s) {
    return s.sensor_to_world * d.pose();
}

WorldExportReport export_world(const modeldb::Workspace& ws, const fs::path& out,
                               const WorldExportOptions& options) {
    if (out.extension() != ".gltf")
        throw InputError(out.string() + ": the world model is written as a .gltf file");
    if (options.surface != "cad" && options.surface != "remeshed")
        throw InputError("--surface " + options.surface + ": expected cad or remeshed");
    const std::vector<WorldObject> objects = collect_objects(ws, options);
    std::map<std::string, int> mesh_of;
    const std::vector<MeshData> meshes = load_meshes(objects, options, mesh_of);

    std::vector<std::uint8_t> bin;
    json accessors = json::array(), views = json::array();
    json gltf_meshes = append_meshes(meshes, bin, accessors, views);
    json nodes = json::array(), scene_nodes = json::array(), summary = json::array();
    for (const WorldObject& o : objects) {
        const std::string name = fmt::format("{} #{}", o.det.found.model, o.det.id);
        const Eigen::Matrix4d M = o.mesh_key == "cylinder"
                                      ? cylinder_to_world(o.fit, o.scan, o.det.id)
                                      : model_to_world(o.det, o.scan);
        json matrix = json::array();  // glTF: column-major
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) matrix.push_back(M(r, c));
        json extras = object_json(o, name);
        nodes.push_back({{"name", name},
                         {"mesh", mesh_of.at(o.mesh_key)},
                         {"matrix", matrix},
                         {"extras", extras}});
        scene_nodes.push_back(int(nodes.size()) - 1);
        summary.push_back(std::move(extras));
    }
    fs::path bin_path = out, summary_path = out;
    bin_path.replace_extension(".bin");
    summary_path.replace_extension(".json");
    // glTF asks a scene's node list to be non-empty when present.
    json scene = {{"name", "world model"}};
    if (!scene_nodes.empty()) scene["nodes"] = scene_nodes;
    json gltf = {{"asset", {{"version", "2.0"}, {"generator", "artisan world export"}}},
                 {"scene", 0},
                 {"scenes", json::array({scene})},
                 {"extras",
                  {{"workspace", fs::absolute(ws.path()).string()},
                   {"frame", "the world frame of each scan's sensor_to_world; metres"}}}};
    if (!nodes.empty()) gltf["nodes"] = nodes;
    if (!gltf_meshes.empty()) {
        gltf["meshes"] = gltf_meshes;
        gltf["accessors"] = accessors;
        gltf["bufferViews"] = views;
        gltf["buffers"] = {{{"uri", uri_encoded(bin_path.filename().string())},
                            {"byteLength", bin.size()}}};
    }
    WorldExportReport report{out, bin.empty() ? fs::path() : bin_path, summary_path,
                             int(objects.size()), int(meshes.size()), json()};
    report.json = {{"gltf", out.string()},
                   {"bin", report.bin.string()},
                   {"workspace", fs::absolute(ws.path()).string()},
                   {"objects", summary},
                   {"meshes", meshes.size()}};
    if (!bin.empty()) write_file(bin_path, bin.data(), bin.size());
    const std::string text = gltf.dump(1);
    write_file(out, text.data(), text.size());
    const std::string sum = report.json.dump(2) + "\n";
    write_file(summary_path, sum.data(), sum.size());
    return report;
}

}  // namespace artisan::tools
