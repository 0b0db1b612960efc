#include "folio/fit/gltf_material.h"

#include <algorithm>
#include <cmath>

#include "folio/fit/gltf_builder.h"

namespace folio::fit {

GltfPbrBsdf gltf_bsdf(const GltfMaterialParams& m) {
    GltfPbrBsdf::Params p;
    p.base = Spectrum(3);
    p.dielectric_f0 = Spectrum(3);
    const double specular = std::clamp(m.specular, 0.0, 1.0);
    for (int c = 0; c < 3; ++c) {
        p.base[c] = std::clamp(m.base_color[static_cast<size_t>(c)], 0.0, 1.0);
        p.dielectric_f0[c] = std::min(gltf_f0_of_ior(m.ior), 1.0) * specular;
    }
    p.dielectric_f90 = specular;
    p.alpha = std::max(m.roughness * m.roughness, 1e-3);
    return GltfPbrBsdf(p);
}

std::vector<FitSample> to_linear_srgb(const std::vector<FitSample>& samples,
                                      const std::vector<double>& wavelengths_nm) {
    const SpectralWeights w = spectral_weights(wavelengths_nm);
    std::vector<FitSample> out;
    out.reserve(samples.size());
    for (const FitSample& s : samples) {
        FitSample r = s;
        r.value.assign(3, 0.0);
        r.stderr_.assign(3, 0.0);
        for (size_t c = 0; c < 3; ++c) {
            double v = 0, e2 = 0;
            for (size_t l = 0; l < s.value.size(); ++l) {
                v += w.rgb[l][c] * s.value[l];
                e2 += (w.rgb[l][c] * s.stderr_[l]) * (w.rgb[l][c] * s.stderr_[l]);
            }
            r.value[c] = std::max(0.0, v);
            r.stderr_[c] = std::sqrt(e2);
        }
        out.push_back(std::move(r));
    }
    return out;
}

std::string gltf_material_document(const GltfFit& fit, const nlohmann::json& origin) {
    const GltfMaterialParams& m = fit.material;
    auto errors = [](const FitErrors& e) {
        return nlohmann::json{
            {"l2_cos", e.l2_cos}, {"log_rmse", e.log_rmse}, {"log_rmse_below_80", e.log_rmse_below_80}};
    };
    nlohmann::json extras = origin;
    extras["errors_linear_srgb"] = errors(fit.errors);
    extras["lobe_errors_linear_srgb"] = errors(fit.lobe_errors);
    nlohmann::json material = {
        {"name", m.name},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", {m.base_color[0], m.base_color[1], m.base_color[2], 1.0}},
          {"metallicFactor", 0.0},
          {"roughnessFactor", m.roughness}}},
        {"extensions",
         {{"KHR_materials_specular",
           {{"specularFactor", m.specular}, {"specularColorFactor", {1.0, 1.0, 1.0}}}},
          {"KHR_materials_ior", {{"ior", m.ior}}}}},
        {"extras", {{"folio", extras}}}};
    GltfBuilder b;
    b.json()["asset"]["generator"] = "folio-fit --export-gltf";
    const int id = b.material(material);
    b.mesh("sheet", quad_xz(0.210, 0.297), id);
    return b.text(1);
}

}  // namespace folio::fit
