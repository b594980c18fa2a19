#pragma once
/// \file
/// A model database's library index (match/library_index.h): built from the
/// stored models, stored in the database (modeldb::ModelDatabase::put_index), loaded
/// back, and handed to the Recognizer as its CorrespondenceSource.
///
/// One parameter set is shared by every model's images, so that one scene
/// stack serves the whole library: the bin size is the median of the models'
/// mesh resolutions (or given), the image width and support angle the
/// defaults (or given). A model whose own stack was made with other
/// parameters (its bin size its own resolution) gets its images at the
/// shared ones from its remeshed surface, densely sampled
/// (spin/model_stack.h), so a model coarser or finer than the bin still
/// fills its images smoothly; only the support, 15 bins, is then larger or
/// smaller than 15 of its own resolutions.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "artisan/match/library_index.h"
#include "artisan/modeldb/model_database.h"
#include "artisan/pose/near_symmetries.h"
#include "artisan/recognition/recognize.h"
#include "artisan/spin/model_stack.h"

namespace artisan::tools {

/// What build_index() is given.
struct IndexBuildOptions {
    std::optional<double> bin_size_m;  ///< unset = median of the models' resolutions, m
    int image_width_bins = 15;
    double support_angle_deg = 60.0;
    IndexBuildParams index;  ///< components, forest, symmetric reduction
    ModelStackParams stack;  ///< for images not stored at the shared parameters
    int threads = 0;         ///< for computing images (0 = all cores)
    /// The near-symmetries of each model not yet stored are found with these
    /// parameters' turn settings and stored (put_near_symmetries), so that
    /// recognition does not find them at every scan.
    RecognizeParams recognize;
};

/// What the recognizer gets of a stored model: its points, faces, resolution,
/// `params` and `stack`, and with `cad_detail` its stored detailed surface
/// (the imported CAD mesh; none in a database of schema version 1).
RecognitionModel recognition_model(const modeldb::ModelRecord& record, const SpinImageParams& params,
                                   SpinStack stack, bool cad_detail);

/// The shared parameters of a library of `models` under `options`.
/// \throws InputError when there are no models
SpinImageParams library_spin_params(const std::vector<modeldb::ModelInfo>& models,
                                    const IndexBuildOptions& options);

/// Near-symmetries as the JSON text the database stores for them
/// (ModelDatabase::put_near_symmetries): an array of {"transform": 4 x 4
/// rows, "axis", "centre" (m), "angle_deg", "share", "exact"}.
std::string near_symmetries_json(const std::vector<NearSymmetry>& symmetries);
/// \throws FormatError naming `what` when the text is not such an array
std::vector<NearSymmetry> near_symmetries_from_json(const std::string& json,
                                                    const std::string& what);

/// The near-symmetries stored for `name` under the key of `params`, or
/// nullopt.
std::optional<std::vector<NearSymmetry>> stored_near_symmetries(const modeldb::ModelDatabase& db,
                                                                const std::string& name,
                                                                const RecognizeParams& params);

/// What build_index() measured.
struct IndexBuildSummary {
    IndexBuildReport report;
    int stacks_read = 0;      ///< models whose images at the shared parameters were stored
    int stacks_computed = 0;  ///< models whose images were computed (twice: one per pass)
    int symmetries_found = 0;   ///< models whose near-symmetries were found and stored
    double symmetry_seconds = 0;
    double seconds = 0;
};

/// Builds the index of every model of `db` (in name order), reading each
/// model's images twice (covariance, projections), and returns the record
/// to store with put_index(); stores the near-symmetries missing (pass 2).
/// `progress(pass, k, models)` after each model. \throws InputError when
/// the database has no models
modeldb::LibraryIndexRecord build_index(modeldb::ModelDatabase& db, const IndexBuildOptions& options,
                               IndexBuildSummary* summary = nullptr,
                               const std::function<void(int, int, int)>& progress = {});

/// The forest's build parameters recorded in a record's build_json.
IndexBuildParams index_build_params(const modeldb::LibraryIndexRecord& record);

/// The index of a stored record: its forest read from the record, or built
/// again when the record has none or its bytes do not load (FLANN's format
/// is the host's byte order). `rebuilt` gets which.
LibraryIndex make_index(const modeldb::LibraryIndexRecord& record, bool* rebuilt = nullptr);

/// A library index as the Recognizer's correspondence source. Its models
/// are mapped to the Recognizer's: `to_recognizer[k]` = the Recognizer's
/// index of the index's model k, -1 = not looked for (its matches dropped).
class IndexCorrespondences final : public CorrespondenceSource {
public:
    IndexCorrespondences(std::shared_ptr<const LibraryIndex> index, SpinImageParams params,
                         IndexQueryParams query, std::vector<int> to_recognizer);
    const SpinImageParams& params() const override { return params_; }
    std::vector<std::vector<PointCorrespondence>> match(const SpinStack& images,
                                                        int threads) const override;

private:
    std::shared_ptr<const LibraryIndex> index_;
    SpinImageParams params_;
    IndexQueryParams query_;
    std::vector<int> to_recognizer_;
};

}  // namespace artisan::tools
