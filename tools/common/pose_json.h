#pragma once
/// \file
/// Poses in the commands' JSON: 4 x 4 nested row-major arrays, metres.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace artisan::tools {

/// [[r00, r01, r02, tx], ..., [0, 0, 0, 1]].
nlohmann::json pose_to_json(const Eigen::Isometry3d& T);
/// The same for a pose stored as a 4 x 4 matrix, every element as it is.
nlohmann::json pose_to_json(const Eigen::Matrix4d& M);

/// The 4 x 4 pose `j` as written by pose_to_json(). \throws InputError
/// naming `where` when it is not 4 rows of 4 numbers or not a rigid transform
/// (orthonormal rotation, determinant +1, last row 0 0 0 1; to 1e-6)
Eigen::Isometry3d pose_from_json(const nlohmann::json& j, const std::string& where);

/// The JSON document in `path`. \throws FormatError naming the file (and
/// `what` it should hold) when it cannot be read or parsed
nlohmann::json read_json_file(const std::string& path, const std::string& what);

/// A pose file: a 4 x 4 array, or an object with "pose". \throws FormatError
/// / InputError naming the file as read_json_file() and pose_from_json()
Eigen::Isometry3d read_pose_file(const std::string& path);

/// The poses of a poses.json (as `artisan register` or `scan --turntable`
/// write it: {"views": [{"file", "pose"}, ...]}), one per view of `views` in
/// the same order; each entry's file must be that view, as given or relative
/// to the poses file's folder. \throws FormatError naming `path` on a file
/// that cannot be read, a count or file that does not match, or a missing
/// pose; InputError on a pose that is not rigid
std::vector<Eigen::Isometry3d> read_view_poses(const std::string& path,
                                               const std::vector<std::string>& views);

}  // namespace artisan::tools
