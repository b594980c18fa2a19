#pragma once
/// \file
/// The grid sub-sampling of a scan for recognition. Two bounds:
/// - noise: range noise sigma lengthens the grid mesh's edges along the lines
///   of sight (by sqrt(2) sigma between two pixels) and tilts its normals;
///   past about one sample spacing h, the mesh's discontinuity test
///   (GridMeshParams::max_edge_ratio) cuts edges of smooth surfaces and the
///   incidence test removes vertices of surfaces facing the sensor, so the
///   scene falls apart into patches. A scan whose noise is large against its
///   spacing (a depth camera: sigma of one to several pixel spacings) is
///   sub-sampled by the smallest k that brings sigma / (k h) down to
///   max_noise_ratio;
/// - models: the scene is never made coarser than the models' median mesh
///   resolution (Johnson and Hebert match the scene's resolution to the
///   models'; a coarser scene's spin images are sampled more sparsely than the
///   models').
/// A quiet scan finer than the models stays at full resolution: its spin
/// images are the most accurate, and the recognizer samples it at the models'
/// resolution (SelectionParams::at_model_resolution).
#include <vector>

namespace artisan {

/// Parameters of choose_subsample().
struct SubsampleParams {
    /// Largest range noise, in units of the sample spacing, left at a
    /// sub-sampling: 1.37 = sqrt(4^2 - 1) / (2 sqrt(2)), where two sigma of
    /// the noise added to an edge between two pixels of a surface facing the
    /// sensor (sqrt(2) sigma along the line of sight) still leave it within
    /// the grid mesh's edge test (4 spacings; the edge's own length across
    /// the line of sight is one). Chosen on tuning scenes against one sigma
    /// (0.66: grid normals tilted by at most 15 degrees) and three (0.91),
    /// which sub-sample laser scans dominated by a floor seen obliquely and
    /// lose objects there (docs/evaluation.md). 0 = no noise bound (the
    /// coarsest sub-sampling the models allow).
    double max_noise_ratio = 1.37;
};

/// The chosen sub-sampling and its two bounds.
struct SubsampleChoice {
    int subsample = 1;     ///< min(for_noise, for_models)
    int for_noise = 1;     ///< smallest k with noise_ratio / k <= max_noise_ratio
    int for_models = 1;    ///< largest k no coarser than the median model
    double median_model_resolution_m = 0;  ///< the models' median, m
};

/// for_models = max(1, floor(median model resolution / full resolution));
/// for_noise = max(1, ceil(noise_ratio / max_noise_ratio)); the choice is
/// the smaller.
/// \param full_resolution_m the scene's mesh resolution at sub-sampling 1, m
/// \param model_resolutions_m the resolutions of the models looked for, m
/// \param noise_ratio the scan's range noise over its spacing at full
///        resolution (estimate_range_noise()); 0 = quiet
/// \throws InputError when a resolution is not positive, there is no model,
///         or a ratio is negative or not finite
SubsampleChoice choose_subsample(double full_resolution_m,
                                 std::vector<double> model_resolutions_m,
                                 double noise_ratio,
                                 const SubsampleParams& params = {});

}  // namespace artisan
