#pragma once
// A table in the convention of bsdf.h. The table is indexed by the light's incidence and samples
// exits (brdf_table.h); a Bsdf fixes the viewer and draws the light. The tabulated BSDF is
// reciprocal -- f(wi, wo) = f(wo, wi) by Helmholtz reciprocity, which folio-table check tests
// every table for (reflection on each side, and transmission between the two sides of a
// two-sided table) -- so TableBsdf looks the viewer up as the table's incidence:
//   f(wi, wo) = table.f(wo, wi)               wi above the sheet (reflection)
//             = table.f_transmission(wo, wi)  wi below it (light from the far side, transmitted)
//   sample(wo): transmission with the table's transmitted share P_T = T / (R + T) at wo, else
//               reflection, each drawn as the table's exit for the incidence wo;
//   pdf(wi, wo) = (1 - P_T) exit_pdf(wo, wi) above, P_T times the transmission dome's own
//               mixture density below (BrdfTable::scatter_eval, sample_scatter),
// and one lookup of wo's neighbouring incidences serves f and pdf together. A table without a
// transmission dome is opaque (P_T = 0). The viewer's side of a two-sided sheet is the table's
// side: the back is TableBsdf(table.back()) in the frame of the sheet turned over.
// Built from a BakedTable (baked_table.h), it looks up and samples the bake instead: the same
// conventions, several times faster, what the renderer uses.
#include <memory>

#include "folio/baked_table.h"
#include "folio/brdf_table.h"

namespace folio {

class TableBsdf final : public Bsdf {
  public:
    explicit TableBsdf(std::shared_ptr<const BrdfTable> table) : m_table(std::move(table)) {}
    /// The bake `baked` (owned by `owner`, e.g. the front's bake for its back side).
    TableBsdf(std::shared_ptr<const void> owner, const BakedTable* baked)
        : m_owner(std::move(owner)), m_baked(baked),
          m_table(std::shared_ptr<const BrdfTable>(m_owner, &baked->table())) {}
    const BrdfTable& table() const { return *m_table; }
    const std::shared_ptr<const BrdfTable>& table_ptr() const { return m_table; }
    /// The bake looked up, or null when the table is looked up itself.
    const BakedTable* baked() const { return m_baked; }

    int wavelength_count() const override { return m_table->wavelength_count(); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override {
        if (m_baked) return wi.z > 0 ? m_baked->f(wo, wi) : m_baked->f_transmission(wo, wi);
        return wi.z > 0 ? m_table->f(wo, wi) : m_table->f_transmission(wo, wi);
    }
    double pdf(const Vec3& wi, const Vec3& wo) const override { return eval(wi, wo).pdf; }
    BsdfEval eval(const Vec3& wi, const Vec3& wo) const override;
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;
    bool transmits() const override { return m_table->data().has_transmission; }

  private:
    std::shared_ptr<const void> m_owner;  // keeps m_baked alive
    const BakedTable* m_baked = nullptr;
    std::shared_ptr<const BrdfTable> m_table;
};

}  // namespace folio
