#pragma once
// glTF 2.0's metallic-roughness BRDF (glTF 2.0 specification, Appendix B) with
// KHR_materials_specular and KHR_materials_ior, per channel -- what a glTF viewer draws, and
// what folio-render renders glTF materials with and folio-fit exports a table's fit to:
//   F(h)  = F0 + (F90 - F0) (1 - wo.h)^5            (Schlick; wo.h = wi.h)
//   F0    = mix(min(((ior - 1) / (ior + 1))^2 specularColor, 1) specular, base, metallic)
//   F90   = mix(specular, 1, metallic)
//   f     = (1 - metallic) (1 - F_d(h)) base / pi + F(h) D G2 / (4 cos_i cos_o),
// F_d the dielectric Fresnel alone (F0 and F90 before the metallic mix): the spec's
// mix(diffuse, specular, F) for the dielectric, mixed with the conductor by metallic; GGX with
// alpha = roughness^2 and height-correlated Smith masking (lobe_math.h, as the spec's V).
// Sampling picks the GGX lobe with probability `specular_probability`, else the cosine.
#include <optional>

#include "folio/bsdf.h"
#include "folio/lobes/lobe_math.h"

namespace folio {

namespace lobes {
/// (1 - c)^5 for c = wo.h in [0, 1].
template <class T> T schlick_weight(const T& c) {
    const T x = T(1) - c, x2 = x * x;
    return x2 * x2 * x;
}
/// The dielectric glTF BRDF of one channel (metallic 0): (1 - F) base / pi + F D G2 / (4 cos cos).
template <class T>
T gltf_dielectric_value(const T& base, const T& f0, const T& f90, const T& alpha, const V3<T>& wi,
                        const V3<T>& wo) {
    using std::sqrt;
    if (!(wi.z > T(0)) || !(wo.z > T(0))) return T(0);
    const V3<T> s{wi.x + wo.x, wi.y + wo.y, wi.z + wo.z};
    const T c = (wo.x * s.x + wo.y * s.y + wo.z * s.z) / sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
    const T F = f0 + (f90 - f0) * schlick_weight(c);
    return (T(1) - F) * base * T(kInvPi) + F * ggx_value(alpha, alpha, wi, wo);
}
}  // namespace lobes

/// The ((ior - 1) / (ior + 1))^2 of KHR_materials_ior (1.5, the core spec's: 0.04).
double gltf_f0_of_ior(double ior);

class GltfPbrBsdf final : public Bsdf {
  public:
    struct Params {
        Spectrum base;              ///< baseColor per channel, [0, 1]
        Spectrum dielectric_f0;     ///< min(F0(ior) specularColor, 1) specular per channel
        double dielectric_f90 = 1;  ///< specular
        double metallic = 0;
        double alpha = 1;  ///< roughness^2 (>= 1e-3)
        double specular_probability = 0.5;
    };
    explicit GltfPbrBsdf(const Params& p);
    int wavelength_count() const override { return m_p.base.n; }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;
    const Params& params() const { return m_p; }

  private:
    Params m_p;
};

}  // namespace folio
