#pragma once
// The stack of plates per polarisation: Scallan-Borch's flat incoherent layers of index n in
// air at oblique incidence. Every interface of a flat stack has the same angle of incidence and
// the same plane of incidence, so s and p light never mix and each obeys Eq. 1-4 with its own
// interface reflectance r_s or r_p. Unpolarised light is the mean of the s and p stacks (never
// one averaged Fresnel coefficient: the stack is non-linear in r).
#include <cstdint>

#include "folio/polarization.h"
#include "folio/theory/scallan_borch.h"

namespace folio::theory {

struct SheetSpec {
    int64_t layers = 1;
    double ior = 1.56;
    double thickness_um = 5;
    double absorption_per_um = 0;
    double theta_deg = 0;  ///< incidence angle in air
};

/// One layer of the sheet for one linear polarisation (S or P): r from Fresnel at theta_i,
/// single-pass transmittance f = exp(-a t / cos theta_t).
LayerRT sheet_layer(const SheetSpec& sheet, Polarization pol);

/// The stack's reflectance and transmittance for s, p or unpolarised light.
LayerRT stack_of_plates(const SheetSpec& sheet, Polarization pol);

/// The same stack computed with one Fresnel coefficient averaged over s and p, the shortcut
/// docs/conventions.md rules out; kept so a test can show how far off it is.
LayerRT stack_of_plates_averaged_fresnel(const SheetSpec& sheet);

/// Eq. 6 for the sheet: Poisson-distributed layer counts with mean n_mean.
LayerRT poisson_sheet(const SheetSpec& sheet, double n_mean, Polarization pol);

}  // namespace folio::theory
