#pragma once
/// \file
/// A library index: Johnson and Hebert's compressed combined spin stack. The
/// spin images of many models, all made with one parameter set, are
/// normalized and projected onto shared principal components
/// (spin/spin_pca.h), and a FLANN forest of randomized kd-trees is built over
/// the projections. A scene image is projected the same way; its nearest
/// neighbours in the S-dimensional space are the library images most
/// correlated with it (for normalized images the squared distance is
/// 2 (1 - R), R their correlation over all bins, up to the components
/// dropped). Those whose similarity stands out from the scene image's
/// similarity to the library as a whole (the boxplot rule of
/// match/correspondences.h, on a fixed sample of the library) become
/// correspondences, of whichever model each belongs to.
///
/// Symmetric reduction: a model of revolution (a flange, a pipe) has rings of
/// points with nearly the same image. Within each model, images closer than
/// IndexBuildParams::duplicate_distance to one already kept are not stored;
/// the kept one (the representative) lists the points it stands for, and a
/// match to it is a match to each of them.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "artisan/core/types.h"
#include "artisan/match/correspondences.h"
#include "artisan/spin/spin_pca.h"

namespace artisan {

/// Parameters of build_library_index().
struct IndexBuildParams {
    SpinPcaParams pca;  ///< components kept: energy 0.95 or a fixed count
    int trees = 4;      ///< randomized kd-trees in the FLANN forest
    /// Images of one model whose projections lie within this distance of a
    /// representative's are represented by it (dimensionless: the distance
    /// between normalized images; 0.2 is a correlation of at least 0.98);
    /// 0 = every image is stored.
    double duplicate_distance = 0.2;
    Seed seed = 1;  ///< of the kd-trees' random split choices
};

/// Parameters of LibraryIndex::match().
struct IndexQueryParams {
    int neighbours = 64;  ///< nearest library images looked at per scene image
    int checks = 256;     ///< kd-tree leaves FLANN visits per query (more = closer to exact)
    /// Library images each scene image's similarity distribution is
    /// estimated from (evenly spread over the index's rows; all when fewer).
    int distribution_sample = 2048;
    /// The outlier rule and the cap per scene point
    /// (outlier_fourth_spreads, max_per_scene_point).
    CorrespondenceParams correspondence;
};

/// One stored row: a model's image.
struct IndexEntry {
    int model = 0;  ///< index of the model (in the order the stacks were given)
    int point = 0;  ///< row of that model's oriented points (the representative)
};

/// How far the symmetric reduction went for one model.
struct IndexModelStats {
    int points = 0;           ///< images of the model
    int representatives = 0;  ///< rows stored for it
};

/// The index: basis, projections, entries, the points each entry stands for,
/// and the FLANN forest over the projections.
class LibraryIndex {
public:
    /// From stored parts. `members_offset` (#entries + 1, starting at 0) and
    /// `members` list the points each entry stands for (CSR); `flann_blob` is
    /// serialize_forest()'s output for these projections, empty = the forest
    /// is built anew with `params`. `model_count` = models the entries refer
    /// to. \throws InputError when sizes disagree or an entry is out of range;
    /// FormatError when the blob is not a forest over these projections
    LibraryIndex(SpinPca pca, Projections projections, std::vector<IndexEntry> entries,
                 std::vector<std::int64_t> members_offset, std::vector<int> members,
                 int model_count, const std::vector<std::uint8_t>& flann_blob,
                 const IndexBuildParams& params = {});
    ~LibraryIndex();
    LibraryIndex(LibraryIndex&&) noexcept;
    LibraryIndex& operator=(LibraryIndex&&) noexcept;

    const SpinPca& pca() const;
    const Projections& projections() const;
    const std::vector<IndexEntry>& entries() const;
    const std::vector<std::int64_t>& members_offset() const;
    const std::vector<int>& members() const;
    int model_count() const;
    /// The FLANN forest as bytes (stored beside the projections).
    std::vector<std::uint8_t> serialize_forest() const;

    /// The index over only the entries of `models` (sorted, unique indices);
    /// their model indices are kept. \throws InputError when one is out of
    /// range or has no entries
    LibraryIndex subset(const std::vector<int>& models, const IndexBuildParams& params = {}) const;

    /// Per row of `scene` (spin images made with the index's parameters), its
    /// correspondences: the matched representatives most similar first, then
    /// the points they stand for, one of each representative a round, until
    /// the cap (max_per_scene_point); `scene` = that row, `model` and
    /// `model_point` from the entries and the points they stand for,
    /// `similarity` = atanh(max(R, 0))^2 with R = 1 - d^2 / 2 from the
    /// projected distance d. In parallel; the result does not depend on the
    /// thread count. \throws InputError if the width differs from the basis
    std::vector<std::vector<PointCorrespondence>> match(const SpinStack& scene,
                                                        const IndexQueryParams& params = {},
                                                        int threads = 0) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The stacks of one parameter set, one per model, in model order, as the
/// index build reads them: twice (covariance, then projections), so that
/// only one stack at a time need be in memory.
class StackSource {
public:
    virtual ~StackSource() = default;
    virtual int models() const = 0;
    /// Model k's stack (#points by D).
    virtual SpinStack stack(int k) const = 0;
};

/// What build_library_index() measured.
struct IndexBuildReport {
    std::int64_t images = 0;  ///< images of all models
    std::vector<IndexModelStats> per_model;
};

/// Builds the index: the covariance of all normalized images in one pass,
/// the principal components, then each model's projections with its
/// symmetric reduction, then the forest. `progress(k)` is called after model
/// k of each pass. \throws InputError when there are no models, a stack is
/// empty or stacks differ in width
LibraryIndex build_library_index(const StackSource& stacks, const IndexBuildParams& params,
                                 IndexBuildReport* report = nullptr,
                                 const std::function<void(int pass, int k)>& progress = {});

/// The representatives of one model's projections: greedy over the rows in
/// order, each row not yet represented becomes a representative of itself
/// and of every unrepresented row within `distance`. Returns, per
/// representative, its row first and then the rows it stands for.
std::vector<std::vector<int>> symmetric_representatives(const Projections& rows,
                                                        double distance);

}  // namespace artisan
