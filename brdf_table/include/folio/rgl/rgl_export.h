#pragma once
// A Folio table written as an RGL measured-BSDF file (rgl_bsdf.h; docs/rgl-export.md) for
// pbrt-v4 and Mitsuba 3, and how faithful the file is to the table.
//
// The construction follows the format's own (Dupuy & Jakob 2018, sections 4-5), from the table
// instead of a measurement:
//  1. The NDF from the retro-reflection. For a microfacet surface with Smith shadowing,
//     G1(w) = cos theta / sigma(w), the retro-reflection is f(w, w) = F D(w) / (4 cos theta sigma(w))
//     with the projected area sigma(w) = int D(m) <w . m> dm; so D(w) ~ f(w, w) cos theta sigma(w),
//     whose right side depends on D: power iteration from D_0 = f(w, w) cos theta, normalised
//     to int D cos theta_m dm = 1 (the paper's Eq. 11; a few iterations converge). f is the
//     table's luminance, retro-reflected. D is floored at 1e-4 of its peak, so every half vector
//     keeps a positive density and the division in 3 stays finite.
//  2. sigma from D by the same integral (quadrature on the NDF grid, 4 points a cell), and per
//     incidence wi the visible NDF D_wi(m) = D(m) <wi . m> / sigma(wi), tabulated as a density on
//     the unit square of u_m (times the Jacobian 2 pi^2 u sin theta_m), so that its warp draws
//     half vectors in proportion to D_wi in solid angle.
//  3. The spectra on the VNDF-warped grid: the node s of the unit square is warped to u_m, its
//     half vector reflects wi to wo, and S(s) = f(wi, wo) cos theta_o 4 sigma(wi) / D(u_m), D and
//     sigma read back from the file's own grids, so the file reproduces the table exactly at
//     every node and interpolates in between; 0 where wo falls below the sheet (f cos -> 0 at
//     the horizon). jacobian = 1 (S holds f cos / (D / 4 sigma)), which pbrt-v4 and Mitsuba 3
//     then both evaluate alike.
//  4. The luminance on the same grid, Y of S from the table's own wavelengths (CIE 1931, cie.h),
//     floored at 1e-6 of each grid's peak, for the renderers' importance sampling.
// The incidences: theta_i at theta_count nodes evenly over [0, 89] deg (the file holds what the
// table answers there, extrapolation included); an anisotropic table also phi_i at phi_count
// nodes over [-180, 180] deg. The file holds the front's reflection only: a table's
// transmission and back are not in the format (the summary says so).
#include <cstdint>
#include <string>
#include <vector>

#include "folio/brdf_table.h"
#include "folio/rgl/rgl_bsdf.h"
#include "folio/rgl/tensor_file.h"

namespace folio {

struct RglExportOptions {
    int resolution = 32;  ///< nodes a side of the ndf, sigma, vndf, luminance and spectra grids
    int theta_count = 0;  ///< theta_i nodes; 0: resolution + 1
    int phi_count = 0;    ///< phi_i nodes of an anisotropic table; 0: resolution / 2 + 1
    bool rgb = false;     ///< an `rgb` field (linear sRGB, cie.h) instead of `spectra`
    int ndf_iterations = 8;
    std::string description;  ///< the `description` field
};

struct RglExportSummary {
    int theta_count = 0, phi_count = 0, resolution = 0, channels = 0;
    int ndf_iterations = 0;
    double ndf_last_change = 0;        ///< max |D_k+1 - D_k| / max D of the last iteration
    std::vector<std::string> dropped;  ///< what the table holds that the format cannot
};

/// Throws folio::Error on options out of range (resolution 4..256, theta_count 2..256,
/// phi_count 3..256).
TensorFile export_rgl(const BrdfTable& table, const RglExportOptions& options,
                      RglExportSummary* summary = nullptr);

/// How far the file's f is from the table's at random direction pairs: per pair the relative
/// difference |f_file - f_table| / |f_table|, the norms over the channels (the table's
/// wavelengths, or its linear sRGB for an RGB file), so that a channel in which the sheet is
/// nearly black weighs by what it holds rather than dividing by nearly nothing.
struct RglFidelity {
    int pairs = 0;
    double max_theta_deg = 80;
    double rms_rel = 0, median_abs_rel = 0, p90_abs_rel = 0;
    double retro_rms_rel = 0;   ///< at wo = wi, over incidences drawn the same way
    double mirror_rms_rel = 0;  ///< at wo = the mirror of wi
};
/// pairs pairs of wi and wo drawn uniformly in solid angle with theta <= max_theta_deg (and as
/// many retro and mirror exits), from the seed.
RglFidelity compare_rgl(const RglBsdf& file, const BrdfTable& table, int pairs = 10000, uint64_t seed = 1,
                        double max_theta_deg = 80);

}  // namespace folio
