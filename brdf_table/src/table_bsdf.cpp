#include "folio/table_bsdf.h"

#include <algorithm>

namespace folio {

BsdfEval TableBsdf::eval(const Vec3& wi, const Vec3& wo) const {
    if (wi.z > 0) {
        BsdfEval e = m_table->f_and_exit_pdf(wo, wi);
        if (transmits()) e.pdf *= 1 - m_table->transmitted_share(wo);
        return e;
    }
    if (!transmits()) return {Spectrum(wavelength_count()), 0};
    BsdfEval e = m_table->f_and_transmission_exit_pdf(wo, wi);
    e.pdf *= m_table->transmitted_share(wo);
    return e;
}

std::optional<BsdfSample> TableBsdf::sample(const Vec3& wo, double uc, double u1, double u2) const {
    const double share = transmits() ? m_table->transmitted_share(wo) : 0.0;
    const bool transmit = uc < share;
    // uc, rescaled onto [0, 1) within the part chosen, picks the neighbour and leaf.
    const double u = std::min(transmit ? uc / share : (uc - share) / (1 - share), std::nextafter(1.0, 0.0));
    const std::optional<ExitSample> s =
        transmit ? m_table->sample_transmission_exit(wo, u, u1, u2) : m_table->sample_exit(wo, u, u1, u2);
    if (!s) return std::nullopt;
    BsdfSample out;
    out.f = s->f;
    out.wi = s->wo;
    out.pdf = s->pdf * (transmit ? share : 1 - share);
    out.transmission = transmit;
    if (!(out.pdf > 0)) return std::nullopt;
    return out;
}

}  // namespace folio
