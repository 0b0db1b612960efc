#include "folio/blend_bsdf.h"

#include <algorithm>
#include <cmath>

#include "folio/check.h"
#include "folio/conventions.h"
#include "folio/sampling.h"

namespace folio {
namespace {

// A density that is not a finite non-negative number is a bug upstream; 0 keeps it out.
double checked_pdf(double p) {
    FOLIO_DCHECK(!std::isnan(p));
    return std::isfinite(p) && p > 0 ? p : 0.0;
}

}  // namespace

BlendBsdf::BlendBsdf(const Bsdf& a, const Bsdf& b, double weight_b)
    : m_a(a), m_b(b), m_c(std::isfinite(weight_b) ? std::clamp(weight_b, 0.0, 1.0) : 0.0) {
    FOLIO_CHECK(a.wavelength_count() == b.wavelength_count());
}

BsdfEval BlendBsdf::eval(const Vec3& wi, const Vec3& wo) const {
    BsdfEval out{Spectrum(wavelength_count()), 0};
    if (m_c < 1) {
        const BsdfEval a = m_a.eval(wi, wo);
        out.f += a.f * (1 - m_c);
        out.pdf += (1 - m_c) * a.pdf;
    }
    if (m_c > 0) {
        const BsdfEval b = m_b.eval(wi, wo);
        out.f += b.f * m_c;
        out.pdf += m_c * b.pdf;
    }
    out.pdf = checked_pdf(out.pdf);
    return out;
}

Spectrum BlendBsdf::f(const Vec3& wi, const Vec3& wo) const {
    Spectrum out(wavelength_count());
    if (m_c < 1) out += m_a.f(wi, wo) * (1 - m_c);
    if (m_c > 0) out += m_b.f(wi, wo) * m_c;
    return out;
}

double BlendBsdf::pdf(const Vec3& wi, const Vec3& wo) const {
    double p = 0;
    if (m_c < 1) p += (1 - m_c) * m_a.pdf(wi, wo);
    if (m_c > 0) p += m_c * m_b.pdf(wi, wo);
    return checked_pdf(p);
}

std::optional<BsdfSample> BlendBsdf::sample(const Vec3& wo, double uc, double u1, double u2) const {
    const double weights[2] = {1 - m_c, m_c};
    double w_chosen = 0, uc_chosen = 0;
    const bool pick_b = sample_discrete(weights, 2, uc, &w_chosen, &uc_chosen) == 1;
    const Bsdf& chosen = pick_b ? m_b : m_a;
    std::optional<BsdfSample> s = chosen.sample(wo, std::min(uc_chosen, std::nextafter(1.0, 0.0)), u1, u2);
    if (!s) return std::nullopt;
    s->f *= w_chosen;
    s->pdf *= w_chosen;
    if (!s->delta && w_chosen < 1) {  // the other BSDF's share at wi
        const BsdfEval other = (pick_b ? m_a : m_b).eval(s->wi, wo);
        s->f += other.f * (1 - w_chosen);
        s->pdf += (1 - w_chosen) * other.pdf;
    }
    s->pdf = checked_pdf(s->pdf);
    if (!(s->pdf > 0)) return std::nullopt;
    return s;
}

double CosineSampledBsdf::pdf(const Vec3& wi, const Vec3& wo) const {
    if (!(wo.z > 0)) return 0.0;
    if (m_inner.transmits()) return 0.5 * cosine_hemisphere_pdf(std::fabs(wi.z));
    return wi.z > 0 ? cosine_hemisphere_pdf(wi.z) : 0.0;
}

std::optional<BsdfSample> CosineSampledBsdf::sample(const Vec3& wo, double uc, double u1, double u2) const {
    if (!(wo.z > 0)) return std::nullopt;
    Vec3 wi = sample_cosine_hemisphere(u1, u2);
    if (m_inner.transmits() && uc < 0.5) wi.z = -wi.z;
    std::optional<BsdfSample> s = make_sample(wi, {m_inner.f(wi, wo), pdf(wi, wo)});
    if (s) s->transmission = wi.z < 0;
    return s;
}

}  // namespace folio
