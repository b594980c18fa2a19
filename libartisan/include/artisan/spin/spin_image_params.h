#pragma once
/// \file
/// Parameters of spin images (Johnson and Hebert, PAMI 1999). A model's spin
/// stack is stored with the resolved values, and stacks made with different
/// values are never compared.
#include <string>

namespace artisan {

/// Spin-image parameters. The defaults follow Johnson's thesis: a bin as large
/// as the mesh resolution spreads each point over about one bin (so the image
/// is not aliased and is insensitive to sampling), a 15-bin image covers a
/// support distance of 15 resolutions (local enough to tolerate clutter, global
/// enough to be descriptive), and a 60 degree support angle drops points on
/// surfaces facing away (which self-occlusion hides in a scan).
struct SpinImageParams {
    double bin_size_m =
        0.0;  ///< bin edge in metres; 0 = the mesh resolution (median edge)
    int image_width_bins =
        15;  ///< bins per side; alpha in [0, w*b), beta in [-w*b/2, w*b/2)
    double support_angle_deg =
        60.0;  ///< points whose normal is more than this from n are skipped
};

/// Throws InputError unless bin_size_m > 0 (resolved), 2 <= image_width_bins <=
/// 256 and 0 < support_angle_deg <= 180.
void validate(const SpinImageParams& params);

/// Canonical text of resolved parameters, e.g. "bin=0.004000000m w=15
/// angle=60deg": the key under which a stack is stored; equal text means
/// comparable stacks.
std::string params_key(const SpinImageParams& params);

}  // namespace artisan
