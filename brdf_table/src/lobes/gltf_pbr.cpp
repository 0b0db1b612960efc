#include "folio/lobes/gltf_pbr.h"

#include <algorithm>
#include <cmath>

#include "folio/lobes/ggx.h"
#include "folio/sampling.h"

namespace folio {

double gltf_f0_of_ior(double ior) {
    if (!(ior >= 1) || !std::isfinite(ior)) return 1.0;  // the extension's 0 (or inf): a mirror's F0
    const double r = (ior - 1) / (ior + 1);
    return r * r;
}

GltfPbrBsdf::GltfPbrBsdf(const Params& p) : m_p(p) {
    m_p.alpha = std::isfinite(p.alpha) ? std::max(p.alpha, 1e-3) : 1.0;
    m_p.metallic = std::clamp(std::isfinite(p.metallic) ? p.metallic : 0.0, 0.0, 1.0);
    m_p.dielectric_f90 = std::clamp(std::isfinite(p.dielectric_f90) ? p.dielectric_f90 : 1.0, 0.0, 1.0);
    m_p.specular_probability =
        std::clamp(std::isfinite(p.specular_probability) ? p.specular_probability : 0.5, 0.0, 1.0);
}

Spectrum GltfPbrBsdf::f(const Vec3& wi, const Vec3& wo) const {
    const int n = m_p.base.n;
    Spectrum out(n);
    if (!(wi.z > 0) || !(wo.z > 0)) return out;
    const Vec3 h = normalize(wi + wo);
    const double w = lobes::schlick_weight(std::clamp(dot(wo, h), 0.0, 1.0));
    const double shape = GgxShape(m_p.alpha, m_p.alpha).value(wi, wo), m = m_p.metallic;
    for (int c = 0; c < n; ++c) {
        const double base = m_p.base[c], f0d = m_p.dielectric_f0[c], f90d = m_p.dielectric_f90;
        const double Fd = f0d + (f90d - f0d) * w;
        const double f0 = (1 - m) * f0d + m * base, f90 = (1 - m) * f90d + m;
        out[c] = (1 - m) * (1 - Fd) * base * kInvPi + (f0 + (f90 - f0) * w) * shape;
    }
    return out;
}

double GltfPbrBsdf::pdf(const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    const double ps = m_p.specular_probability;
    double pdf = (1 - ps) * cosine_hemisphere_pdf(wi.z);
    if (ps > 0) pdf += ps * GgxShape(m_p.alpha, m_p.alpha).pdf(wi, wo);
    return pdf;
}

std::optional<BsdfSample> GltfPbrBsdf::sample(const Vec3& wo, double uc, double u1, double u2) const {
    if (!(wo.z > 0)) return std::nullopt;
    const std::optional<Vec3> wi = uc < m_p.specular_probability
                                       ? GgxShape(m_p.alpha, m_p.alpha).sample(wo, u1, u2)
                                       : std::optional<Vec3>(sample_cosine_hemisphere(u1, u2));
    if (!wi) return std::nullopt;
    return make_sample(*wi, eval(*wi, wo));
}

}  // namespace folio
