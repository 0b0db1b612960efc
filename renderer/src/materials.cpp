#include "folio/render/materials.h"

#include <algorithm>
#include <cmath>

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
    if (!m_base_texture && !m_mr_texture)
        m_constant = std::make_unique<GltfPbrBsdf>(params_of(desc.base_color, desc.metallic, desc.roughness));
}

GltfPbrBsdf::Params MetallicRoughnessMaterial::params_of(const Rgb& base_in, double metallic,
                                                         double roughness) const {
    Rgb base, f0;
    for (size_t c = 0; c < 3; ++c)
        base[c] = std::clamp(base_in[c], 0.0, 1.0);
    metallic = std::clamp(metallic, 0.0, 1.0);
    roughness = std::clamp(roughness, 0.0, 1.0);
    const double specular = std::clamp(m_desc.specular, 0.0, 1.0), f0_ior = gltf_f0_of_ior(m_desc.ior);
    for (size_t c = 0; c < 3; ++c)
        f0[c] = std::min(f0_ior * std::max(0.0, m_desc.specular_color[c]), 1.0) * specular;
    auto spectrum = [](const Channels& ch) {
        Spectrum s(ch.n);
        for (int i = 0; i < ch.n; ++i)
            s[i] = static_cast<double>(ch[i]);
        return s;
    };
    GltfPbrBsdf::Params p;
    p.base = spectrum(m_colour.from_rgb_reflectance(base));
    p.dielectric_f0 = spectrum(m_colour.from_rgb_reflectance(f0));
    p.dielectric_f90 = specular;
    p.metallic = metallic;
    p.alpha = std::max(roughness * roughness, 1e-3);
    // The specular lobe's share of the energy at normal incidence, against the diffuse's.
    Rgb spec, diffuse;
    for (size_t c = 0; c < 3; ++c) {
        spec[c] = (1 - metallic) * f0[c] + metallic * base[c];
        diffuse[c] = (1 - metallic) * (1 - f0[c]) * base[c];
    }
    const double spec_lum = luminance(spec), diffuse_lum = luminance(diffuse);
    if (!(spec_lum > 0))
        p.specular_probability = 0;
    else if (!(diffuse_lum > 0))
        p.specular_probability = 1;
    else
        p.specular_probability = std::clamp(2 * spec_lum / (spec_lum + diffuse_lum), 0.1,
                                            0.9);  // speculars are peaked: favour them
    return p;
}

const Bsdf& MetallicRoughnessMaterial::bsdf(const ShadingPoint& sp, Side, BsdfArena& arena) const {
    if (m_constant) return *m_constant;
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
    return arena.make<GltfPbrBsdf>(params_of(base, metallic, roughness));
}

Channels MetallicRoughnessMaterial::to_channels(const Spectrum& f) const {
    Channels out(f.n);
    for (int c = 0; c < f.n; ++c)
        out[c] = static_cast<float>(f[c]);
    return out;
}

SheetMaterial::SheetMaterial(SheetSide front, SheetSide back, const ColorSystem& colour, bool cosine_sampling)
    : m_side{std::move(front), std::move(back)}, m_colour(colour), m_cosine(cosine_sampling) {}

double SheetMaterial::coverage(const ShadingPoint& sp, Side side) const {
    const SheetSide& s = m_side[side == Side::Back ? 1 : 0];
    if (!s.inked) return 0;
    if (!s.coverage) return 1;
    const auto t = s.coverage->lookup(sp.u, sp.v);
    return std::clamp(1.0 - linear_srgb_luminance(t[0], t[1], t[2]), 0.0, 1.0);
}

const Bsdf& SheetMaterial::bsdf(const ShadingPoint& sp, Side side, BsdfArena& arena) const {
    const bool back = side == Side::Back;
    const SheetSide& a = m_side[back ? 1 : 0];
    const SheetSide& b = m_side[back ? 0 : 1];
    const auto blend = [&](const Bsdf* x, const Bsdf* y, double c) {
        return c <= 0 ? x : c >= 1 ? y : &arena.make<BlendBsdf>(*x, *y, c);
    };
    const Bsdf* under = a.paper.get();
    if (b.inked_from_behind)
        under = blend(under, b.inked_from_behind.get(), coverage(sp, back ? Side::Front : Side::Back));
    const Bsdf* out = a.inked ? blend(under, a.inked.get(), coverage(sp, side)) : under;
    if (m_cosine) out = &arena.make<CosineSampledBsdf>(*out);
    return *out;
}

Channels SheetMaterial::to_channels(const Spectrum& f) const {
    return m_colour.from_table(f.data(), f.n);
}

}  // namespace folio::render
