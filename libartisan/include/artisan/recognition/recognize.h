#pragma once
/// \file
/// Object recognition with spin images (Johnson and Hebert, PAMI 1999; the
/// Artisan paper, section 4). Recognizer::recognize() runs the stages of
/// recognize_params.h in order: scene context, point selection, matching,
/// hypotheses, verification, acceptance (a second pass over what is left),
/// duplicates, turns and polish (docs/modules/recognition.md). libartisan
/// knows no database: the caller hands over the models (tools/ loads them
/// from modeldb).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "artisan/core/types.h"
#include "artisan/match/correspondences.h"
#include "artisan/mesh/oriented_points.h"
#include "artisan/pose/near_symmetries.h"
#include "artisan/recognition/recognition_result.h"
#include "artisan/recognition/recognize_params.h"
#include "artisan/spin/compute_spin_images.h"
#include "artisan/spin/spin_image_params.h"

namespace artisan {

/// One model as the recognizer needs it.
struct RecognitionModel {
    std::string name;
    OrientedPoints points;    ///< mesh vertices with normals, model frame, m
    Faces3 faces;             ///< the remeshed triangles (for spreading)
    SpinImageParams params;   ///< resolved parameters of `stack`
    SpinStack stack;          ///< spin image of each point, #P by w*w
    double resolution_m = 0;  ///< mesh resolution (median edge), m
    /// The detailed surface the model was remeshed from (the imported CAD
    /// mesh; model frame, m). Poses that spin images cannot tell apart (a
    /// model's near-symmetric turns) are compared against it. Empty = the
    /// remeshed mesh (`points`, `faces`).
    Points3 detail_vertices;
    Faces3 detail_faces;
    /// The model's near-symmetries when already known (Recognizer::
    /// near_symmetries() of an earlier Recognizer with the same model and
    /// parameters); unset = found by the Recognizer (about 0.1-0.5 s a model).
    std::optional<std::vector<NearSymmetry>> near_symmetries;
};

/// The near-symmetries a Recognizer with `params` finds for `model` on its
/// detailed surface (empty when TurnParams::resolve_near_symmetries is
/// off): for RecognitionModel::near_symmetries, so that they are found once
/// (a library index stores them). \throws InputError when the surface has
/// no area
std::vector<NearSymmetry> find_near_symmetries(const RecognitionModel& model,
                                               const RecognizeParams& params = {});

/// The parameters find_near_symmetries() depends on, as canonical text:
/// equal text, equal near-symmetries.
std::string near_symmetry_key(const RecognizeParams& params);

/// Correspondences from outside the models' own stacks: a library index
/// (match/library_index.h) over all models, so that matching need not
/// compare every scene image with every model image. The Recognizer hands it
/// the spin images, made with params(), of the scene points it matches
/// (planar ones left out, as always).
class CorrespondenceSource {
public:
    virtual ~CorrespondenceSource() = default;
    /// The parameters the scene images must be made with.
    virtual const SpinImageParams& params() const = 0;
    /// Per row of `images`, its correspondences, best first (the order ranks
    /// them in the hypotheses' cap): `scene` = the row, `model` = an index
    /// into the Recognizer's models.
    virtual std::vector<std::vector<PointCorrespondence>> match(const SpinStack& images,
                                                                int threads) const = 0;
};

/// Model k in full, for a Recognizer given only its header (name and
/// resolution_m, no points): called when a pass's correspondences first name
/// it.
using ModelLoader = std::function<RecognitionModel(std::size_t k)>;

/// Holds the models (and what is derived from them: adjacency, detailed
/// surface samples, near-symmetries) for repeated recognition.
class Recognizer {
public:
    /// \throws InputError naming the model when it is empty, its stack does
    /// not match its points or parameters, or its faces are out of range;
    /// naming the field when `params` fails validate()
    Recognizer(std::vector<RecognitionModel> models,
               const RecognizeParams& params = {});
    /// Matching through `source` instead of the models' stacks (which may
    /// then be empty). With `loader`, a model given without points is a
    /// header, loaded when at least MatchingParams::index_min_scene_points
    /// scene points of a pass match it (the index_max_models most matched).
    /// With a loader, or with models whose near-symmetries were given (their
    /// detailed-surface samples are then made when first needed),
    /// recognize() must not be called from two threads at once.
    /// \throws InputError as above, when a header has no loader, or a loader
    /// has no source (headers have no stacks to compare)
    Recognizer(std::vector<RecognitionModel> models, const RecognizeParams& params,
               std::shared_ptr<const CorrespondenceSource> source, ModelLoader loader = {});
    ~Recognizer();
    Recognizer(Recognizer&&) noexcept;
    Recognizer& operator=(Recognizer&&) noexcept;

    /// The models (a header not yet loaded has no points).
    const std::vector<RecognitionModel>& models() const;
    /// Whether model k is loaded (always, without a loader).
    bool loaded(std::size_t k) const;
    const RecognizeParams& params() const;
    /// The near-symmetries found for model k (empty when
    /// TurnParams::resolve_near_symmetries is off or it has none).
    const std::vector<NearSymmetry>& near_symmetries(std::size_t k) const;
    /// Model k's axis of revolution, when it has one (TurnParams::use_rings).
    const std::optional<RevolutionAxis>& revolution_axis(std::size_t k) const;

    /// Recognizes the models in a scene: its oriented points (m, normals
    /// towards the sensor) and mesh resolution, seen from `sensor_origin`
    /// (the scene's frame; the origin for a scan in its sensor's frame). The
    /// free-space tests and the scene planes' sides look from there; poses
    /// are returned in the scene's frame. With `detail` (same frame), the
    /// near-symmetric turns of each detection (TurnParams::
    /// resolve_near_symmetries) are compared on it, surface fit and free
    /// space, rather than on `scene`.
    /// \throws InputError when the scene has fewer than 10 points or the
    ///         resolution is not positive, or `detail` has fewer than 10
    ///         points, a point that is not finite, or a resolution that is
    ///         not positive
    RecognitionResult recognize(const OrientedPoints& scene,
                                double scene_resolution_m,
                                const SceneDetail* detail = nullptr,
                                const Eigen::Vector3d& sensor_origin =
                                    Eigen::Vector3d::Zero()) const;

private:
    /// recognize() of a scene whose sensor is at its frame's origin.
    RecognitionResult recognize_from_origin(const OrientedPoints& scene,
                                            double scene_resolution_m,
                                            const SceneDetail* detail) const;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace artisan
