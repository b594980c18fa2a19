#include "common/pose_json.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "artisan/core/error.h"

namespace artisan::tools {

nlohmann::json pose_to_json(const Eigen::Matrix4d& M) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({M(r, 0), M(r, 1), M(r, 2), M(r, 3)});
    return rows;
}

nlohmann::json pose_to_json(const Eigen::Isometry3d& T) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < 4; ++c) row.push_back(r == 3 ? (c == 3 ? 1.0 : 0.0) : T.matrix()(r, c));
        rows.push_back(row);
    }
    return rows;
}

Eigen::Isometry3d pose_from_json(const nlohmann::json& j, const std::string& where) {
    if (!j.is_array() || j.size() != 4)
        throw InputError(where + ": a 4x4 pose needs 4 rows");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 4; ++r) {
        const nlohmann::json& row = j[std::size_t(r)];
        if (!row.is_array() || row.size() != 4)
            throw InputError(where + ": a 4x4 pose needs 4 numbers per row");
        for (int c = 0; c < 4; ++c) {
            if (!row[std::size_t(c)].is_number())
                throw InputError(where + ": a 4x4 pose holds numbers only");
            T.matrix()(r, c) = row[std::size_t(c)].get<double>();
        }
    }
    const Eigen::Matrix3d R = T.linear();
    if (!T.matrix().allFinite() ||
        (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0 ||
        (T.matrix().row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
        throw InputError(where + ": the 4x4 pose is not a rigid transform");
    return T;
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
    std::ifstream is(path);
    if (!is) throw FormatError(path + ": cannot open the " + what);
    try {
        return nlohmann::json::parse(is);
    } catch (const nlohmann::json::exception& e) {
        throw FormatError(path + ": not valid JSON: " + e.what());
    }
}

Eigen::Isometry3d read_pose_file(const std::string& path) {
    nlohmann::json j = read_json_file(path, "pose");
    if (j.is_object() && j.contains("pose")) j = j["pose"];
    return pose_from_json(j, path);
}

std::vector<Eigen::Isometry3d> read_view_poses(const std::string& path,
                                         const std::vector<std::string>& views) {
    const nlohmann::json j = read_json_file(path, "poses");
    if (!j.is_object() || !j.contains("views") || !j["views"].is_array() || j["views"].size() != views.size())
        throw FormatError(fmt::format("{}: needs \"views\" with one entry per view ({})",
                                      path, views.size()));
    std::vector<Eigen::Isometry3d> poses;
    for (std::size_t k = 0; k < views.size(); ++k) {
        const nlohmann::json& v = j["views"][k];
        if (!v.is_object())
            throw FormatError(fmt::format("{}: view {} is not an object", path, k));
        // The file as written (relative to where register ran) or relative
        // to the poses file's folder (as `artisan scan --turntable` writes).
        const std::string file = v.value("file", std::string());
        namespace fs = std::filesystem;
        const fs::path view = fs::weakly_canonical(views[k]);
        if (fs::weakly_canonical(file) != view &&
            fs::weakly_canonical(fs::path(path).parent_path() / file) != view)
            throw FormatError(fmt::format("{}: view {} is '{}', not '{}'", path, k, file, views[k]));
        if (!v.contains("pose"))
            throw FormatError(fmt::format("{}: view {} needs a 4 x 4 \"pose\"", path, k));
        const Eigen::Isometry3d T =
            pose_from_json(v["pose"], fmt::format("{}: view {}", path, k));
        poses.push_back(T);
    }
    return poses;
}

}  // namespace artisan::tools
