#pragma once
// The mixture of two BSDFs (a printed sheet: paper where there is no ink, the inked sheet where
// there is, at coverage c):
//   f   = (1 - c) f_a + c f_b
//   pdf = (1 - c) pdf_a + c pdf_b
// sample picks b with probability c (and remaps uc onto [0, 1) for the chosen one), samples
// it, and returns the whole mixture's f and pdf at the drawn wi -- the one-sample model of
// multiple importance sampling with the balance heuristic (Veach 1997, section 9.2.4), so the
// estimate f cos / pdf stays unbiased for any c. Both BSDFs carry the same wavelengths.
#include "folio/bsdf.h"

namespace folio {

class BlendBsdf final : public Bsdf {
  public:
    /// weight_b in [0, 1] (clamped); a and b must outlive the blend.
    BlendBsdf(const Bsdf& a, const Bsdf& b, double weight_b);
    int wavelength_count() const override { return m_a.wavelength_count(); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;
    BsdfEval eval(const Vec3& wi, const Vec3& wo) const override;
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;
    bool transmits() const override { return m_a.transmits() || m_b.transmits(); }

  private:
    const Bsdf& m_a;
    const Bsdf& m_b;
    double m_c;
};

/// Another BSDF's f drawn from the cosine instead of its own sampling (pdf = cos(wi) / pi, or
/// for a transmitting one either side with probability 1/2, pdf = |cos(wi)| / (2 pi)): a
/// reference for importance-sampling comparisons.
class CosineSampledBsdf final : public Bsdf {
  public:
    explicit CosineSampledBsdf(const Bsdf& inner) : m_inner(inner) {}
    int wavelength_count() const override { return m_inner.wavelength_count(); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override { return m_inner.f(wi, wo); }
    double pdf(const Vec3& wi, const Vec3& wo) const override;
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;
    bool transmits() const override { return m_inner.transmits(); }

  private:
    const Bsdf& m_inner;
};

}  // namespace folio
