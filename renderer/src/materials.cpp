#include "folio/render/materials.h"

#include <algorithm>
#include <cmath>

#include "folio/lobes/ggx.h"

namespace folio::render {
namespace {

double luminance(const Rgb& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

}  // namespace

MetallicRoughnessMaterial::MetallicRoughnessMaterial(const MaterialDesc& desc, const SceneDesc& scene, const ColorSystem& colour)
    : m_desc(desc), m_colour(colour) {
    if (desc.base_color_texture >= 0) m_base_texture = &scene.textures[static_cast<size_t>(desc.base_color_texture)];
    if (desc.metallic_roughness_texture >= 0) m_mr_texture = &scene.textures[static_cast<size_t>(desc.metallic_roughness_texture)];
}

MetallicRoughnessMaterial::Params MetallicRoughnessMaterial::params(const ShadingPoint& sp) const {
    Params p{m_desc.base_color, m_desc.metallic, m_desc.roughness};
    if (m_base_texture) {
        const auto t = m_base_texture->lookup(sp.u, sp.v);
        for (int c = 0; c < 3; ++c) p.base[static_cast<size_t>(c)] *= t[static_cast<size_t>(c)];
    }
    double roughness = m_desc.roughness;
    if (m_mr_texture) {
        const auto t = m_mr_texture->lookup(sp.u, sp.v);
        roughness *= t[1];
        p.metallic *= t[2];
    }
    for (double& b : p.base) b = std::clamp(b, 0.0, 1.0);
    p.metallic = std::clamp(p.metallic, 0.0, 1.0);
    roughness = std::clamp(roughness, 0.0, 1.0);
    p.alpha = std::max(roughness * roughness, 1e-3);
    return p;
}

double MetallicRoughnessMaterial::specular_probability(const Params& p) const {
    if (m_desc.specular <= 0 && p.metallic <= 0) return 0;
    const double f0 = 0.04 * m_desc.specular * (1 - p.metallic) + p.metallic * luminance(p.base);
    const double diffuse = (1 - p.metallic) * luminance(p.base);
    if (!(diffuse > 0)) return 1;
    return std::clamp(f0 / (f0 + diffuse) * 2, 0.1, 0.9);  // speculars are peaked: favour them
}

Channels MetallicRoughnessMaterial::f(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    const int n = m_colour.channels();
    if (!(wi.z > 0) || !(wo.z > 0)) return Channels(n);
    const Params p = params(sp);
    Rgb diffuse, f0;
    const double dielectric_f0 = std::clamp(0.04 * m_desc.specular, 0.0, 1.0);
    for (size_t c = 0; c < 3; ++c) {
        diffuse[c] = (1 - p.metallic) * (1 - dielectric_f0) * p.base[c] * kInvPi;
        f0[c] = dielectric_f0 * (1 - p.metallic) + p.base[c] * p.metallic;
    }
    Channels out = m_colour.from_rgb_reflectance({diffuse[0] * kPi, diffuse[1] * kPi, diffuse[2] * kPi}) * kInvPi;
    if (f0[0] > 0 || f0[1] > 0 || f0[2] > 0) {
        const Vec3 h = normalize(wi + wo);
        const double shape = GgxShape(p.alpha, p.alpha).value(wi, wo);
        // Schlick: F = F0 + (1 - F0) (1 - wo.h)^5.
        const double m = std::pow(std::clamp(1 - dot(wo, h), 0.0, 1.0), 5);
        Rgb fr;
        for (size_t c = 0; c < 3; ++c) fr[c] = f0[c] + (1 - f0[c]) * m;
        out += m_colour.from_rgb_reflectance(fr) * shape;
    }
    return out;
}

bool MetallicRoughnessMaterial::sample(const ShadingPoint& sp, const Vec3& wo, double uc, double u1, double u2, Vec3& wi,
                                       double& pdf_out) const {
    pdf_out = 0;
    if (!(wo.z > 0)) return false;
    const Params p = params(sp);
    const double ps = specular_probability(p);
    if (uc < ps) {
        if (!GgxShape(p.alpha, p.alpha).sample(wo, u1, u2, wi)) return false;
    } else {
        wi = cosine_hemisphere(u1, u2);
    }
    pdf_out = pdf(sp, wi, wo);
    return pdf_out > 0;
}

double MetallicRoughnessMaterial::pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    const Params p = params(sp);
    const double ps = specular_probability(p);
    double pdf = (1 - ps) * wi.z * kInvPi;
    if (ps > 0) pdf += ps * GgxShape(p.alpha, p.alpha).pdf(wo, wi);
    return pdf;
}

TableMaterial::TableMaterial(std::shared_ptr<const BrdfTable> paper, std::shared_ptr<const BrdfTable> inked,
                             std::shared_ptr<const Texture> coverage, const ColorSystem& colour, bool cosine_sampling)
    : m_paper(std::move(paper)), m_inked(std::move(inked)), m_coverage(std::move(coverage)), m_colour(colour),
      m_cosine(cosine_sampling) {}

double TableMaterial::coverage(const ShadingPoint& sp) const {
    if (!m_inked) return 0;
    if (!m_coverage) return 1;
    const auto t = m_coverage->lookup(sp.u, sp.v);
    return std::clamp(1.0 - (0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2]), 0.0, 1.0);
}

Channels TableMaterial::f(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    const int n = m_colour.channels();
    if (!(wi.z > 0) || !(wo.z > 0)) return Channels(n);
    double values[kMaxBxdfWavelengths];
    const double c = coverage(sp);
    Channels out(n);
    if (c < 1) {
        m_paper->f(wi, wo, values);
        out = m_colour.from_table(values, m_paper->wavelength_count()) * (1 - c);
    }
    if (c > 0) {
        m_inked->f(wi, wo, values);
        out += m_colour.from_table(values, m_inked->wavelength_count()) * c;
    }
    return out;
}

bool TableMaterial::sample(const ShadingPoint& sp, const Vec3& wo, double uc, double u1, double u2, Vec3& wi,
                           double& pdf_out) const {
    pdf_out = 0;
    if (!(wo.z > 0)) return false;
    if (m_cosine) {
        wi = cosine_hemisphere(u1, u2);
    } else {
        const double c = coverage(sp);
        // The table samples "wo given wi"; with the viewer as its incidence it draws the light.
        const bool inked = uc < c;
        const double uc2 = inked ? uc / c : (uc - c) / (1 - c);
        BxdfSample s;
        if (!(inked ? m_inked : m_paper)->sample_f(wo, std::clamp(uc2, 0.0, std::nextafter(1.0, 0.0)), u1, u2, s)) return false;
        wi = s.wo;
    }
    pdf_out = pdf(sp, wi, wo);
    return pdf_out > 0;
}

double TableMaterial::pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    if (m_cosine) return wi.z * kInvPi;
    const double c = coverage(sp);
    double p = 0;
    if (c < 1) p += (1 - c) * m_paper->pdf(wo, wi);
    if (c > 0) p += c * m_inked->pdf(wo, wi);
    return std::isfinite(p) ? p : 0.0;
}

}  // namespace folio::render
