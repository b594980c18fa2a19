#pragma once
/// \file
/// The recognition evaluation's model sets: a directory's models.json (the
/// schema of samples/models/models.json, plus "role": "model" or
/// "clutter"), its library models built as `artisan import` builds them, and
/// its clutter shapes.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "artisan/spin/model_stack.h"

#include "eval_common.h"

namespace artisan::eval {

/// One entry of a models.json.
struct ManifestEntry {
    std::string name;
    std::string file;  ///< file name inside the manifest's directory
    std::string unit;  ///< unit of the file's coordinates (m|cm|mm|in|ft)
    std::string role;  ///< "model" (also when the entry has none) or "clutter"
    /// "to_model" (optional, 4 x 4 rows): maps the file's frame (after its
    /// unit) into the frame of the library model of the same name; set for a
    /// captured model, whose frame is its first scan's.
    Eigen::Matrix4d to_model = Eigen::Matrix4d::Identity();
};

/// The entries of DIR/models.json, in file order.
/// \throws FormatError if it is missing or malformed, or a role is neither
/// "model" nor "clutter"
std::vector<ManifestEntry> read_manifest(const std::filesystem::path& dir);

/// Imports an entry's file (import::import_mesh with its unit) without
/// remeshing.
Mesh import_entry(const std::filesystem::path& dir, const ManifestEntry& e);

/// As tools/artisan/build_model.cpp with `artisan import` defaults: the
/// imported mesh, remesh_isotropic() with RemeshParams defaults, plane-fit
/// normals, one spin stack with the bin size equal to the mesh resolution
/// (compute_model_stack() with `stack`); with `cad_detail` the imported mesh
/// is the detailed surface.
LibraryModel build_library_model(const std::filesystem::path& dir,
                                 const ManifestEntry& e, int threads,
                                 bool cad_detail, const ModelStackParams& stack);

/// Replaces what the recognizer gets for `m` (its m.rec) by the model built
/// from the captured surface `e` of DIR (mapped by e.to_model into m's
/// frame), its detailed surface too; the scanner still sees m.cad.
void use_captured_model(LibraryModel& m, const std::filesystem::path& dir,
                        const ManifestEntry& e, int threads, const ModelStackParams& stack);

/// The role "clutter" shapes of DIR/models.json, imported.
std::vector<ClutterShape> load_clutter_shapes(const std::filesystem::path& dir);

}  // namespace artisan::eval
