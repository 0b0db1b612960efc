#pragma once
// The closest glTF 2.0 material to a table (folio-fit --export-gltf; docs/gltf-export.md):
// metallic-roughness with KHR_materials_specular and KHR_materials_ior (gltf_material.h).
//
// glTF colours are linear sRGB, so the table is judged in linear sRGB: every facet value of the
// fit's samples (fit_samples.h) turned into R, G, B by the CIE 1931 observer (cie.h), its
// standard error propagated. The material -- base colour (R, G, B in [0, 1]), roughness
// ([0.02, 1]), specularFactor ([0, 1]; the Fresnel's F90) and ior ([1, 5]; F0 = ((ior - 1) /
// (ior + 1))^2 specularFactor), metallic 0 -- is fitted to those values with the fit's own
// residuals (lobe_fit.h: log-relative, weighted by solid angle and standard error; Ceres, from
// three roughnesses), directly to the table rather than to the fitted lobes: the lobes' retro
// lobe has no glTF counterpart, and converting lobe by lobe would carry each lobe's error
// twice. Its errors are the fit's metrics over the same RGB values, given beside the lobes'
// errors over them, so the cost of the glTF material model is the difference.
//
// KHR_materials_sheen is not exported. Fitted alongside (Charlie distribution, Neubelt-Pettineo
// visibility, without the extension's albedo scaling of the base, so an upper bound), a sheen
// lobe lowers the fit's cost by 16 % on the default sheet -- at sheenRoughness 1, a broad lobe
// rising towards grazing that stands in for part of the diffuse -- and by nothing on the cyan
// print; folio-render does not render the extension, so the loop could not be closed with it.
// Paper's retro-reflection peak has no glTF counterpart at all: the lobes' retro lobe lowers
// their own l2_cos by about a tenth (0.293 -> 0.262 on the default sheet).
#include <string>

#include "folio/fit/gltf_material.h"

namespace folio::fit {

/// `lobes` (the fitted lobes, evaluated per table wavelength) only for lobe_errors.
GltfFit fit_gltf_material(const BrdfTable& table, const Bsdf& lobes, const std::string& name,
                          int threads = 2);

}  // namespace folio::fit
