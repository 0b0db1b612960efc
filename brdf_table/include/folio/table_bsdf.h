#pragma once
// A table in the convention of bsdf.h. The table is indexed by the light's incidence and
// samples exits (brdf_table.h); a Bsdf fixes the viewer and draws the light. The tabulated BRDF
// is reciprocal -- f(wi, wo) = f(wo, wi) by Helmholtz reciprocity, which folio-table check tests
// every table for -- so TableBsdf looks the viewer up as the table's incidence:
//   f(wi, wo) = table.f(wo, wi),  pdf(wi, wo) = table.exit_pdf(wo, wi),
//   sample(wo) = the exit drawn for the incidence wo,
// and one lookup of wo's neighbouring incidences serves f, pdf and sampling together.
#include <memory>

#include "folio/brdf_table.h"

namespace folio {

class TableBsdf final : public Bsdf {
  public:
    explicit TableBsdf(std::shared_ptr<const BrdfTable> table) : m_table(std::move(table)) {}
    const BrdfTable& table() const { return *m_table; }

    int wavelength_count() const override { return m_table->wavelength_count(); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override { return m_table->f(wo, wi); }
    double pdf(const Vec3& wi, const Vec3& wo) const override { return m_table->exit_pdf(wo, wi); }
    BsdfEval eval(const Vec3& wi, const Vec3& wo) const override { return m_table->f_and_exit_pdf(wo, wi); }
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override {
        const std::optional<ExitSample> s = m_table->sample_exit(wo, uc, u1, u2);
        if (!s) return std::nullopt;
        BsdfSample out;
        out.f = s->f;
        out.wi = s->wo;
        out.pdf = s->pdf;
        return out;
    }

  private:
    std::shared_ptr<const BrdfTable> m_table;
};

}  // namespace folio
