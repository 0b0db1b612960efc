#include "folio/render/materials.h"

#include <algorithm>
#include <cmath>

#include "folio/check.h"
#include "folio/cie.h"
#include "folio/lobes/ggx.h"
#include "folio/sampling.h"

namespace folio::render {
namespace {

double luminance(const Rgb& c) {
    return linear_srgb_luminance(c[0], c[1], c[2]);
}

}  // namespace

MetallicRoughnessMaterial::MetallicRoughnessMaterial(const MaterialDesc& desc, const SceneDesc& scene,
                                                     const ColorSystem& colour)
    : m_desc(desc), m_colour(colour) {
    if (desc.base_color_texture >= 0)
        m_base_texture = &scene.textures[static_cast<size_t>(desc.base_color_texture)];
    if (desc.metallic_roughness_texture >= 0)
        m_mr_texture = &scene.textures[static_cast<size_t>(desc.metallic_roughness_texture)];
    m_textured = m_base_texture || m_mr_texture;
    m_constant = params_of(desc.base_color, desc.metallic, desc.roughness);
}

MetallicRoughnessMaterial::Params MetallicRoughnessMaterial::params_of(const Rgb& base_in, double metallic,
                                                                       double roughness) const {
    Rgb base;
    for (size_t c = 0; c < 3; ++c)
        base[c] = std::clamp(base_in[c], 0.0, 1.0);
    metallic = std::clamp(metallic, 0.0, 1.0);
    roughness = std::clamp(roughness, 0.0, 1.0);
    const double dielectric_f0 = std::clamp(0.04 * m_desc.specular, 0.0, 1.0);
    Rgb diffuse, f0;
    for (size_t c = 0; c < 3; ++c) {
        diffuse[c] = (1 - metallic) * (1 - dielectric_f0) * base[c];
        f0[c] = dielectric_f0 * (1 - metallic) + base[c] * metallic;
    }
    Params p{m_colour.from_rgb_reflectance(diffuse), m_colour.from_rgb_reflectance(f0),
             std::max(roughness * roughness, 1e-3), 0};
    const double f0_lum = luminance(f0), diffuse_lum = luminance(diffuse);
    if (!(f0_lum > 0))
        p.specular_probability = 0;
    else if (!(diffuse_lum > 0))
        p.specular_probability = 1;
    else
        p.specular_probability =
            std::clamp(2 * f0_lum / (f0_lum + diffuse_lum), 0.1, 0.9);  // speculars are peaked: favour them
    return p;
}

const MetallicRoughnessMaterial::Params& MetallicRoughnessMaterial::params(const ShadingPoint& sp,
                                                                           Params& scratch) const {
    if (!m_textured) return m_constant;
    Rgb base = m_desc.base_color;
    double metallic = m_desc.metallic, roughness = m_desc.roughness;
    if (m_base_texture) {
        const auto t = m_base_texture->lookup(sp.u, sp.v);
        for (size_t c = 0; c < 3; ++c)
            base[c] *= t[c];
    }
    if (m_mr_texture) {
        const auto t = m_mr_texture->lookup(sp.u, sp.v);
        roughness *= t[1];
        metallic *= t[2];
    }
    scratch = params_of(base, metallic, roughness);
    return scratch;
}

Channels MetallicRoughnessMaterial::f(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    Params scratch;
    return f_of(params(sp, scratch), wi, wo);
}

double MetallicRoughnessMaterial::pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    Params scratch;
    return pdf_of(params(sp, scratch), wi, wo);
}

Channels MetallicRoughnessMaterial::f_pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo,
                                          double& pdf_out) const {
    Params scratch;
    const Params& p = params(sp, scratch);
    pdf_out = pdf_of(p, wi, wo);
    return f_of(p, wi, wo);
}

Channels MetallicRoughnessMaterial::f_of(const Params& p, const Vec3& wi, const Vec3& wo) const {
    const int n = m_colour.channels();
    if (!(wi.z > 0) || !(wo.z > 0)) return Channels(n);
    Channels out = p.diffuse * kInvPi;
    if (p.specular_probability > 0) {
        const Vec3 h = normalize(wi + wo);
        const double shape = GgxShape(p.alpha, p.alpha).value(wi, wo);
        // Schlick: F = F0 + (1 - F0) (1 - wo.h)^5.
        const double x = std::clamp(1 - dot(wo, h), 0.0, 1.0), x2 = x * x;
        const float m = static_cast<float>(x2 * x2 * x);
        for (int c = 0; c < n; ++c)
            out[c] += (p.f0[c] + (1.0f - p.f0[c]) * m) * static_cast<float>(shape);
    }
    return out;
}

bool MetallicRoughnessMaterial::sample(const ShadingPoint& sp, const Vec3& wo, double uc, double u1,
                                       double u2, Vec3& wi, double& pdf_out, Channels& f_out) const {
    pdf_out = 0;
    if (!(wo.z > 0)) return false;
    Params scratch;
    const Params& p = params(sp, scratch);
    if (uc < p.specular_probability) {
        if (!GgxShape(p.alpha, p.alpha).sample(wo, u1, u2, wi)) return false;
    } else {
        wi = sample_cosine_hemisphere(u1, u2);
    }
    pdf_out = pdf_of(p, wi, wo);
    f_out = f_of(p, wi, wo);
    return pdf_out > 0;
}

double MetallicRoughnessMaterial::pdf_of(const Params& p, const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    double pdf = (1 - p.specular_probability) * wi.z * kInvPi;
    if (p.specular_probability > 0) pdf += p.specular_probability * GgxShape(p.alpha, p.alpha).pdf(wo, wi);
    return pdf;
}

SheetMaterial::SheetMaterial(std::shared_ptr<const BxDF> paper, std::shared_ptr<const BxDF> inked,
                             std::shared_ptr<const Texture> coverage, const ColorSystem& colour,
                             bool cosine_sampling)
    : m_paper(std::move(paper)), m_inked(std::move(inked)), m_coverage(std::move(coverage)), m_colour(colour),
      m_cosine(cosine_sampling) {}

double SheetMaterial::coverage(const ShadingPoint& sp) const {
    if (!m_inked) return 0;
    if (!m_coverage) return 1;
    if (sp.coverage < 0) {
        const auto t = m_coverage->lookup(sp.u, sp.v);
        sp.coverage = std::clamp(1.0 - linear_srgb_luminance(t[0], t[1], t[2]), 0.0, 1.0);
    }
    return sp.coverage;
}

Channels SheetMaterial::f(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    double unused;
    return f_pdf(sp, wi, wo, unused);
}

Channels SheetMaterial::f_pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo, double& pdf_out) const {
    const int n = m_colour.channels();
    pdf_out = 0;
    if (!(wi.z > 0) || !(wo.z > 0)) return Channels(n);
    double values[kMaxBxdfWavelengths];
    const double c = coverage(sp);
    Channels out(n);
    double pdf = 0;
    if (c < 1) {
        pdf += (1 - c) * m_paper->f_pdf(wo, wi, values);
        out = m_colour.from_table(values, m_paper->wavelength_count()) * (1 - c);
    }
    if (c > 0) {
        pdf += c * m_inked->f_pdf(wo, wi, values);
        out += m_colour.from_table(values, m_inked->wavelength_count()) * c;
    }
    FOLIO_DCHECK(!std::isnan(pdf));
    pdf_out = m_cosine ? wi.z * kInvPi : (std::isfinite(pdf) ? pdf : 0.0);
    return out;
}

bool SheetMaterial::sample(const ShadingPoint& sp, const Vec3& wo, double uc, double u1, double u2, Vec3& wi,
                           double& pdf_out, Channels& f_out) const {
    pdf_out = 0;
    if (!(wo.z > 0)) return false;
    if (m_cosine) {
        wi = sample_cosine_hemisphere(u1, u2);
        f_out = f_pdf(sp, wi, wo, pdf_out);
        return pdf_out > 0;
    }
    const double c = coverage(sp);
    // The table samples "wo given wi"; with the viewer as its incidence it draws the light.
    const bool inked = uc < c;
    const double uc2 = inked ? uc / c : (uc - c) / (1 - c);
    BxdfSample s;
    const BxDF& chosen = inked ? *m_inked : *m_paper;
    if (!chosen.sample_f(wo, std::clamp(uc2, 0.0, std::nextafter(1.0, 0.0)), u1, u2, s)) return false;
    wi = s.wo;
    const double w_chosen = inked ? c : 1 - c;
    Channels f = m_colour.from_table(s.f.data(), chosen.wavelength_count()) * w_chosen;
    double pdf = w_chosen * s.pdf;
    if (c > 0 && c < 1) {  // the other BxDF's share at wi
        double values[kMaxBxdfWavelengths];
        const BxDF& other = inked ? *m_paper : *m_inked;
        pdf += (1 - w_chosen) * other.f_pdf(wo, wi, values);
        f += m_colour.from_table(values, other.wavelength_count()) * (1 - w_chosen);
    }
    FOLIO_DCHECK(!std::isnan(pdf));
    pdf_out = std::isfinite(pdf) ? pdf : 0.0;
    f_out = f;
    return pdf_out > 0;
}

double SheetMaterial::pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    if (m_cosine) return wi.z * kInvPi;
    const double c = coverage(sp);
    double p = 0;
    if (c < 1) p += (1 - c) * m_paper->pdf(wo, wi);
    if (c > 0) p += c * m_inked->pdf(wo, wi);
    FOLIO_DCHECK(!std::isnan(p));
    return std::isfinite(p) ? p : 0.0;
}

}  // namespace folio::render
