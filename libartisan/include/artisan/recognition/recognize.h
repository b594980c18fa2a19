#pragma once
/// \file
/// Object recognition with spin images (Johnson and Hebert, PAMI 1999; the
/// Artisan paper, section 4). Recognizer::recognize() runs the stages of
/// recognize_params.h in order: scene context, point selection, matching,
/// hypotheses, verification, acceptance (a second pass over what is left),
/// duplicates, turns and polish (docs/modules/recognition.md). libartisan
/// knows no database: the caller hands over the models (tools/ loads them
/// from modeldb).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "artisan/core/types.h"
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

/// Holds the models (and what is derived from them: adjacency, detailed
/// surface samples, near-symmetries) for repeated recognition.
class Recognizer {
public:
    /// \throws InputError naming the model when it is empty, its stack does
    /// not match its points or parameters, or its faces are out of range;
    /// naming the field when `params` fails validate()
    Recognizer(std::vector<RecognitionModel> models,
               const RecognizeParams& params = {});
    ~Recognizer();
    Recognizer(Recognizer&&) noexcept;
    Recognizer& operator=(Recognizer&&) noexcept;

    const std::vector<RecognitionModel>& models() const;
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
