#pragma once
/// \file
/// The whole scene processing of the Artisan paper (section 2): region of
/// interest, grid mesh, incidence-angle removal, small-patch removal, Taubin
/// smoothing, normals towards the sensor.
#include <string>
#include <vector>

#include "artisan/mesh/oriented_points.h"
#include "artisan/scene/grid_mesh.h"
#include "artisan/scene/scene_surface.h"
#include "artisan/scene/taubin_smooth.h"

namespace artisan {

/// Parameters of process_scene(); each step can be switched off.
struct ProcessSceneParams {
    GridMeshParams grid;  ///< region of interest, sub-sampling, discontinuities
    double max_incidence_deg =
        75.0;  ///< vertices seen at more than this are removed; 90 = off
    int min_component_vertices =
        50;               ///< smaller isolated patches are removed; 0 = off
    TaubinParams taubin;  ///< smoothing; iterations 0 = off
};

/// One step's effect.
struct ProcessStep {
    std::string name;  ///< "grid mesh", "incidence", "small patches", "smooth",
                       ///< "normals"
    Eigen::Index vertices_removed = 0;
    Eigen::Index vertices = 0;  ///< after the step
    Eigen::Index faces = 0;     ///< after the step
    double seconds = 0;
};

/// Result of process_scene().
struct ProcessedScene {
    SceneSurface surface;     ///< final mesh (sensor frame)
    OrientedPoints points;    ///< its vertices with normals towards the sensor
    double resolution_m = 0;  ///< median edge length after processing
    Eigen::Index input_valid = 0;  ///< valid pixels of the input cloud
    std::vector<ProcessStep> steps;
};

/// Runs the steps in order. \throws InputError on bad parameters or when
/// nothing is left
ProcessedScene process_scene(const OrganizedCloud& cloud,
                             const ProcessSceneParams& params = {});

/// The steps after the grid mesh, for a surface that is already a mesh (a PLY
/// scene mesh in the sensor frame); params.grid is not used. \throws InputError
/// as process_scene()
ProcessedScene process_surface(SceneSurface surface,
                               const ProcessSceneParams& params = {});

}  // namespace artisan
