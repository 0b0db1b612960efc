#pragma once
// Anisotropic GGX (Trowbridge-Reitz) microfacet reflection with height-correlated Smith
// masking-shadowing (Heitz 2014, "Understanding the Masking-Shadowing Function"); the formulas
// are lobe_math.h's (one copy, which the fit also differentiates):
//   f = amplitude * D(h) G2(wi, wo) / (4 cos_i cos_o),  G2 = 1 / (1 + L(wi) + L(wo))
// x along the machine direction. sample draws h from D(h) cos(theta_h) by stretching the
// unit-roughness slope distribution (r^2 = u / (1 - u)), then reflects wo about it:
//   pdf(wi | wo) = D(h) cos(theta_h) / (4 wo.h)   (wo.h = wi.h, so the density is symmetric).
#include <optional>
#include <vector>

#include "folio/bsdf.h"

namespace folio {

/// The lobe's shape alone: a value type without allocation, for renderers that shade with a
/// roughness that changes from hit to hit.
struct GgxShape {
    double ax, ay;
    /// alpha_x, alpha_y > 0 (clamped to >= 1e-4).
    GgxShape(double alpha_x, double alpha_y);
    double distribution(const Vec3& h) const;
    double lambda(const Vec3& w) const;
    /// D G2 / (4 cos_i cos_o), 0 below the surface.
    double value(const Vec3& wi, const Vec3& wo) const;
    /// Draws the direction reflected from `fixed` about h ~ D(h) cos(theta_h); none below.
    std::optional<Vec3> sample(const Vec3& fixed, double u1, double u2) const;
    /// Density of `drawn` given `fixed` (symmetric in the two).
    double pdf(const Vec3& drawn, const Vec3& fixed) const;
};

class GgxLobe final : public Bsdf {
  public:
    /// alpha_x, alpha_y > 0 (clamped to >= 1e-4); amplitude per wavelength.
    GgxLobe(double alpha_x, double alpha_y, std::vector<double> amplitude);

    int wavelength_count() const override { return static_cast<int>(m_amplitude.size()); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;

    /// The scalar lobe shape D G2 / (4 cos_i cos_o), before the amplitude.
    double shape(const Vec3& wi, const Vec3& wo) const { return m_shape.value(wi, wo); }
    double distribution(const Vec3& h) const { return m_shape.distribution(h); }
    double lambda(const Vec3& w) const { return m_shape.lambda(w); }

  private:
    GgxShape m_shape;
    std::vector<double> m_amplitude;
};

/// Lambertian reflection f = albedo / pi, cosine-weighted sampling (pdf = cos(wi) / pi).
class LambertLobe final : public Bsdf {
  public:
    explicit LambertLobe(std::vector<double> albedo) : m_albedo(std::move(albedo)) {}
    int wavelength_count() const override { return static_cast<int>(m_albedo.size()); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;

  private:
    std::vector<double> m_albedo;
};

}  // namespace folio
