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
        p.has[2] = p.has[3] = false;
    } else if (model == "lambert+ggx+retro") {
        p.has[2] = true;
        p.kr.assign(n, 0.05);
    } else if (model == "oren-nayar+ggx+retro") {
        p.oren_nayar = true;
        p.sigma = 0.3;
        p.has[2] = true;
        p.kr.assign(n, 0.05);
    } else if (model == "lambert+ggx+retro+lafortune") {
        p.has[2] = p.has[3] = true;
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
    if (has[2]) s += "+retro";
    if (has[3]) s += "+lafortune";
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
        m_on[l] = m_p.has[l];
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
    m_on[static_cast<int>(l)] = on && m_p.has[static_cast<int>(l)];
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

void FitModel::f(const Vec3& wi, const Vec3& wo, double* out) const {
    const size_t n = m_p.wavelengths_nm.size();
    std::fill(out, out + n, 0.0);
    for (int l = 0; l < kLobeCount; ++l) {
        if (!m_on[l]) continue;
        const double s = lobe_shape(static_cast<Lobe>(l), wi, wo);
        if (s == 0) continue;
        const std::vector<double>& a = m_p.amplitude(static_cast<Lobe>(l));
        for (size_t k = 0; k < n; ++k)
            out[k] += a[k] * s;
    }
}

double FitModel::lobe_pdf(Lobe l, const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    switch (l) {
    case Lobe::Diffuse:
        return wo.z * kInvPi;
    case Lobe::Specular:
        return GgxShape(m_p.alpha_x, m_p.alpha_y).pdf(wi, wo);
    case Lobe::Retro:
        return GgxShape(m_p.alpha_r, m_p.alpha_r).pdf(wi, Vec3{-wo.x, -wo.y, wo.z});
    case Lobe::Lafortune: {
        const Vec3 s{m_p.cx * wi.x, m_p.cy * wi.y, m_p.cz * wi.z};
        const double len = length(s);
        if (!(len > 0)) return 0;
        const double c = dot(s / len, wo);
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

bool FitModel::sample_f(const Vec3& wi, double uc, double u1, double u2, BxdfSample& out) const {
    out.pdf = 0;
    if (!(wi.z > 0)) return false;
    const int l = sample_discrete(m_weight, kLobeCount, uc);
    if (l < 0) return false;
    Vec3 wo;
    switch (static_cast<Lobe>(l)) {
    case Lobe::Diffuse:
        wo = sample_cosine_hemisphere(u1, u2);
        break;
    case Lobe::Specular:
        if (!GgxShape(m_p.alpha_x, m_p.alpha_y).sample(wi, u1, u2, wo)) return false;
        break;
    case Lobe::Retro:
        if (!GgxShape(m_p.alpha_r, m_p.alpha_r).sample(wi, u1, u2, wo)) return false;
        wo = {-wo.x, -wo.y, wo.z};
        break;
    case Lobe::Lafortune: {
        const Vec3 s{m_p.cx * wi.x, m_p.cy * wi.y, m_p.cz * wi.z};
        if (!(length(s) > 0)) return false;
        // cos^n around the axis: cos = u^(1 / (n + 1)).
        wo = around(normalize(s), std::pow(u1, 1.0 / (m_p.n + 1)), 2 * kPi * u2);
        break;
    }
    }
    if (!(wo.z > 0)) return false;
    out.wo = wo;
    out.pdf = pdf(wi, wo);
    f(wi, wo, out.f.data());
    return out.pdf > 0;
}

}  // namespace folio
