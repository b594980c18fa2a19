#pragma once
/// \file
/// Where along its axis a fitted cylinder's surface is seen in the scan: the
/// length of a pipe run. A pipe's section is seen over the arc facing the
/// sensor (120 to 180 degrees); a plane the pipe lies on touches its surface
/// only along a strip, whose points within `band` of the surface span an arc
/// of 2 asin(sqrt(2 band / r)) about the axis (37 degrees at band = r / 20).
/// So the pipe goes on where a slice of the surface is seen over a wider arc
/// than that, and not along the floor beside it.
#include "artisan/core/types.h"
#include "artisan/pose/fit_cylinder.h"

namespace artisan {

/// Parameters of cylinder_extent().
struct CylinderExtentParams {
    /// Points within this distance of the cylinder's surface count, m; 0 =
    /// max(1 mm, 2.5 x rms_m given), at most radius / 20.
    double band_m = 0;
    double slice_fraction = 0.5;  ///< slice length along the axis = this x the radius
    /// A slice is the pipe's when its points span at least this arc about
    /// the axis, degrees (above the floor strip's 37 at the widest band).
    double min_arc_deg = 60.0;
    int min_points = 5;      ///< ... and it holds at least this many points
    int max_gap_slices = 2;  ///< gaps up to this many slices are bridged (a support, occlusion)
};

/// Result of cylinder_extent(): axial coordinates along the cylinder's axis
/// from its centre, m.
struct CylinderExtent {
    double from_m = 0, to_m = 0;  ///< the seen run of the surface; from = to = 0: none
    int slices = 0;               ///< slices from end to end (gaps included)
    int covered = 0;              ///< of them, those seen over min_arc_deg
    double length_m() const { return to_m - from_m; }
};

/// The run of slices seen over at least min_arc_deg that holds (or, when it is
/// not seen, lies nearest within half the cylinder's length to) the axial
/// coordinate `start_m`, extended both ways over gaps of at most
/// max_gap_slices; every point of the scan near the infinite cylinder is
/// looked at, so the run may be far longer than `cylinder`.
/// \param rms_m the fit's RMS residual, for the default band
/// \throws InputError for a cylinder without a positive radius or a field of
///         `params` out of range
CylinderExtent cylinder_extent(const Points3& points, const Cylinder& cylinder, double start_m,
                               double rms_m, const CylinderExtentParams& params = {});

}  // namespace artisan
