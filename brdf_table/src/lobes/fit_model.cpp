#include "folio/lobes/fit_model.h"

#include <algorithm>
#include <cmath>

#include "folio/check.h"
#include "folio/error.h"
#include "folio/lobes/ggx.h"
#include "folio/lobes/lobe_math.h"
#include "folio/sampling.h"

namespace folio {
namespace {

lobes::V3<double> v(const Vec3& a) {
    return {a.x, a.y, a.z};
}

double mean(const std::vector<double>& a) {
    double s = 0;
    for (double x : a)
        s += std::max(0.0, x);
    return a.empty() ? 0.0 : s / static_cast<double>(a.size());
}

// Direction at angle acos(cos_t) around axis a (unit), azimuth phi.
Vec3 around(const Vec3& a, double cos_t, double phi) {
    const double sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
    return Basis(a).to_world({sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t});
}

}  // namespace

LobeParams LobeParams::of_model(const std::string& model, const std::vector<double>& wl) {
    LobeParams p;
    p.wavelengths_nm = wl;
    const size_t n = wl.size();
    p.kd.assign(n, 0.5);
    p.ks.assign(n, 0.1);
    p.kr.assign(n, 0.0);
    p.kl.assign(n, 0.0);
    if (model == "lambert+ggx") {
        p.lobes = {Lobe::Diffuse, Lobe::Specular};
    } else if (model == "lambert+ggx+retro") {
        p.lobes.insert(Lobe::Retro);
        p.kr.assign(n, 0.05);
    } else if (model == "oren-nayar+ggx+retro") {
        p.oren_nayar = true;
        p.sigma = 0.3;
        p.lobes.insert(Lobe::Retro);
        p.kr.assign(n, 0.05);
    } else if (model == "lambert+ggx+retro+lafortune") {
        p.lobes = {Lobe::Diffuse, Lobe::Specular, Lobe::Retro, Lobe::Lafortune};
        p.kr.assign(n, 0.05);
        p.kl.assign(n, 0.05);
    } else {
        throw Error("unknown model \"" + model +
                    "\" (lambert+ggx, lambert+ggx+retro, oren-nayar+ggx+retro, lambert+ggx+retro+lafortune)");
    }
    return p;
}

std::string LobeParams::model_name() const {
    std::string s = oren_nayar ? "oren-nayar+ggx" : "lambert+ggx";
    if (lobes.contains(Lobe::Retro)) s += "+retro";
    if (lobes.contains(Lobe::Lafortune)) s += "+lafortune";
    return s;
}

const std::vector<double>& LobeParams::amplitude(Lobe l) const {
    switch (l) {
    case Lobe::Diffuse:
        return kd;
    case Lobe::Specular:
        return ks;
    case Lobe::Retro:
        return kr;
    default:
        return kl;
    }
}
std::vector<double>& LobeParams::amplitude(Lobe l) {
    return const_cast<std::vector<double>&>(static_cast<const LobeParams&>(*this).amplitude(l));
}

FitModel::FitModel(LobeParams params) : m_p(std::move(params)) {
    const size_t n = m_p.wavelengths_nm.size();
    for (int l = 0; l < kLobeCount; ++l) {
        std::vector<double>& a = m_p.amplitude(static_cast<Lobe>(l));
        a.resize(n, 0.0);
        for (double& x : a)
            x = std::isfinite(x) ? std::max(0.0, x) : 0.0;
        m_on[l] = m_p.lobes.contains(static_cast<Lobe>(l));
    }
    const auto finite_or = [](double x, double d) { return std::isfinite(x) ? x : d; };
    m_p.alpha_x = std::clamp(finite_or(m_p.alpha_x, 0.2), 1e-4, 10.0);
    m_p.alpha_y = std::clamp(finite_or(m_p.alpha_y, 0.2), 1e-4, 10.0);
    m_p.alpha_r = std::clamp(finite_or(m_p.alpha_r, 0.3), 1e-4, 10.0);
    m_p.sigma = std::clamp(finite_or(m_p.sigma, 0.0), 0.0, 3.0);
    m_p.cx = std::clamp(finite_or(m_p.cx, -1.0), -1.0, 1.0);
    m_p.cy = std::clamp(finite_or(m_p.cy, -1.0), -1.0, 1.0);
    m_p.cz = std::clamp(finite_or(m_p.cz, 1.0), -1.0, 1.0);
    m_p.n = std::clamp(finite_or(m_p.n, 10.0), 0.0, 1e4);
    update_weights();
}

void FitModel::set_enabled(Lobe l, bool on) {
    m_on[index(l)] = on && m_p.lobes.contains(l);
    update_weights();
}

void FitModel::update_weights() {
    double total = 0;
    for (int l = 0; l < kLobeCount; ++l) {
        m_weight[l] = m_on[l] ? mean(m_p.amplitude(static_cast<Lobe>(l))) : 0.0;
        total += m_weight[l];
    }
    for (double& w : m_weight)
        w = total > 0 ? w / total : 0.0;
}

double FitModel::lobe_shape(Lobe l, const Vec3& wi, const Vec3& wo) const {
    double s = 0;
    switch (l) {
    case Lobe::Diffuse:
        s = m_p.oren_nayar ? lobes::oren_nayar_value(m_p.sigma, v(wi), v(wo))
                           : ((wi.z > 0 && wo.z > 0) ? kInvPi : 0.0);
        break;
    case Lobe::Specular:
        s = lobes::ggx_value(m_p.alpha_x, m_p.alpha_y, v(wi), v(wo));
        break;
    case Lobe::Retro:
        s = lobes::retro_value(m_p.alpha_r, m_p.alpha_r, v(wi), v(wo));
        break;
    case Lobe::Lafortune:
        s = lobes::lafortune_value(m_p.cx, m_p.cy, m_p.cz, m_p.n, v(wi), v(wo));
        break;
    }
    FOLIO_DCHECK(!std::isnan(s));  // a NaN is a bug; overflow as cos -> 0 is a limit, kept finite
    return std::isfinite(s) ? s : 0.0;
}

Spectrum FitModel::f(const Vec3& wi, const Vec3& wo) const {
    Spectrum out(wavelength_count());
    for (int l = 0; l < kLobeCount; ++l) {
        if (!m_on[l]) continue;
        const double s = lobe_shape(static_cast<Lobe>(l), wi, wo);
        if (s == 0) continue;
        const std::vector<double>& a = m_p.amplitude(static_cast<Lobe>(l));
        for (int k = 0; k < out.n; ++k)
            out[k] += a[static_cast<size_t>(k)] * s;
    }
    return out;
}

// The Lafortune lobe's axis for the fixed direction: C * w, normalised (none when it vanishes).
std::optional<Vec3> FitModel::lafortune_axis(const Vec3& w) const {
    const Vec3 s{m_p.cx * w.x, m_p.cy * w.y, m_p.cz * w.z};
    const double len = length(s);
    if (!(len > 0)) return std::nullopt;
    return s / len;
}

double FitModel::lobe_pdf(Lobe l, const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    switch (l) {
    case Lobe::Diffuse:
        return cosine_hemisphere_pdf(wi.z);
    case Lobe::Specular:
        return GgxShape(m_p.alpha_x, m_p.alpha_y).pdf(wi, wo);
    case Lobe::Retro:
        return GgxShape(m_p.alpha_r, m_p.alpha_r).pdf(mirror_direction(wi), wo);
    case Lobe::Lafortune: {
        const std::optional<Vec3> axis = lafortune_axis(wo);
        if (!axis) return 0;
        const double c = dot(*axis, wi);
        return c > 0 ? (m_p.n + 1) / (2 * kPi) * std::pow(c, m_p.n) : 0.0;
    }
    }
    return 0;
}

double FitModel::pdf(const Vec3& wi, const Vec3& wo) const {
    double p = 0;
    for (int l = 0; l < kLobeCount; ++l)
        if (m_weight[l] > 0) p += m_weight[l] * lobe_pdf(static_cast<Lobe>(l), wi, wo);
    FOLIO_DCHECK(!std::isnan(p));
    return std::isfinite(p) ? p : 0.0;
}

std::optional<Vec3> FitModel::sample_lobe(Lobe l, const Vec3& wo, double u1, double u2) const {
    switch (l) {
    case Lobe::Diffuse:
        return sample_cosine_hemisphere(u1, u2);
    case Lobe::Specular:
        return GgxShape(m_p.alpha_x, m_p.alpha_y).sample(wo, u1, u2);
    case Lobe::Retro: {
        const std::optional<Vec3> w = GgxShape(m_p.alpha_r, m_p.alpha_r).sample(wo, u1, u2);
        if (!w) return std::nullopt;
        return mirror_direction(*w);
    }
    case Lobe::Lafortune: {
        const std::optional<Vec3> axis = lafortune_axis(wo);
        if (!axis) return std::nullopt;
        // cos^n around the axis: cos = u^(1 / (n + 1)).
        return around(*axis, std::pow(u1, 1.0 / (m_p.n + 1)), 2 * kPi * u2);
    }
    }
    return std::nullopt;
}

std::optional<BsdfSample> FitModel::sample(const Vec3& wo, double uc, double u1, double u2) const {
    if (!(wo.z > 0)) return std::nullopt;
    const int l = sample_discrete(m_weight, kLobeCount, uc);
    if (l < 0) return std::nullopt;
    const std::optional<Vec3> wi = sample_lobe(static_cast<Lobe>(l), wo, u1, u2);
    if (!wi || !(wi->z > 0)) return std::nullopt;
    return make_sample(*wi, eval(*wi, wo));
}

}  // namespace folio
