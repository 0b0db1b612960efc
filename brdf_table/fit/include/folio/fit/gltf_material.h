#pragma once
// A glTF 2.0 material for a table (folio-fit --export-gltf; docs/gltf-export.md): its factors,
// its BRDF on the three linear-sRGB channels (lobes/gltf_pbr.h: what glTF viewers draw and
// folio-render renders glTF materials with), the table's values in linear sRGB, and the glTF
// document that carries it. The fit that finds the factors is gltf_export.h's.
#include <string>

#include <nlohmann/json.hpp>

#include "folio/cie.h"
#include "folio/fit/fit_samples.h"
#include "folio/lobes/gltf_pbr.h"

namespace folio::fit {

struct GltfMaterialParams {
    std::string name = "paper";
    Rgb3 base_color{1, 1, 1};  ///< linear sRGB
    double roughness = 1, specular = 1, ior = 1.5;
};

/// The material's BRDF on the three linear-sRGB channels (metallic 0, specularColor 1).
GltfPbrBsdf gltf_bsdf(const GltfMaterialParams& m);

/// The samples with their values and errors turned into linear sRGB (3 channels) by the CIE
/// 1931 observer (cie.h), negative channels at 0, the errors propagated.
std::vector<FitSample> to_linear_srgb(const std::vector<FitSample>& samples,
                                      const std::vector<double>& wavelengths_nm);

struct GltfFit {
    GltfMaterialParams material;
    FitErrors errors;       ///< of the glTF material, over the table's linear-sRGB values
    FitErrors lobe_errors;  ///< of the fitted lobes over the same values
    double seconds = 0;
    size_t samples = 0;  ///< RGB values fitted (facets x 3)
};

/// A glTF 2.0 document: the material on an A4 sheet (0.210 x 0.297 m in the plane y = 0, normal
/// +y, u along x), with KHR_materials_specular and KHR_materials_ior, its errors and `origin` in
/// the material's extras.folio.
std::string gltf_material_document(const GltfFit& fit, const nlohmann::json& origin);

}  // namespace folio::fit
