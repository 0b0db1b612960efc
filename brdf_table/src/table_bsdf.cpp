#include "folio/table_bsdf.h"

namespace folio {

BsdfEval TableBsdf::eval(const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) && !transmits()) return {Spectrum(wavelength_count()), 0};
    return m_baked ? m_baked->scatter_eval(wo, wi) : m_table->scatter_eval(wo, wi);
}

std::optional<BsdfSample> TableBsdf::sample(const Vec3& wo, double uc, double u1, double u2) const {
    bool transmitted = false;
    const std::optional<ExitSample> s = m_baked ? m_baked->sample_scatter(wo, uc, u1, u2, &transmitted)
                                                : m_table->sample_scatter(wo, uc, u1, u2, &transmitted);
    if (!s) return std::nullopt;
    BsdfSample out;
    out.f = s->f;
    out.wi = s->wo;
    out.pdf = s->pdf;
    out.transmission = transmitted;
    return out;
}

}  // namespace folio
