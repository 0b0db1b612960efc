#pragma once
// Anisotropic GGX (Trowbridge-Reitz) microfacet reflection with height-correlated Smith
// masking-shadowing (Heitz 2014, "Understanding the Masking-Shadowing Function"):
//   D(h)   = 1 / (pi ax ay (hx^2/ax^2 + hy^2/ay^2 + hz^2)^2)                  (h unit, hz > 0)
//   L(w)   = (sqrt(1 + a) - 1) / 2 = a / (2 (1 + sqrt(1 + a))),  a = (wx^2 ax^2 + wy^2 ay^2) / wz^2
//            (the second form has no cancellation for small a)
//   G2     = 1 / (1 + L(wi) + L(wo))
//   f      = amplitude * D G2 / (4 cos_i cos_o)
// x along the machine direction. sample_f draws h from D(h) cos(theta_h) by stretching the
// unit-roughness slope distribution (r^2 = u / (1 - u)), then reflects wi: pdf = D cos_h / (4 wi.h).
#include <vector>

#include "folio/bxdf.h"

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
    /// Draws wo by reflecting wi about h ~ D(h) cos(theta_h); false when it lands below.
    bool sample(const Vec3& wi, double u1, double u2, Vec3& wo) const;
    double pdf(const Vec3& wi, const Vec3& wo) const;
};

class GgxLobe final : public BxDF {
  public:
    /// alpha_x, alpha_y > 0 (clamped to >= 1e-4); amplitude per wavelength.
    GgxLobe(double alpha_x, double alpha_y, std::vector<double> amplitude);

    int wavelength_count() const override { return static_cast<int>(m_amplitude.size()); }
    void f(const Vec3& wi, const Vec3& wo, double* out) const override;
    bool sample_f(const Vec3& wi, double uc, double u1, double u2, BxdfSample& out) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;

    /// The scalar lobe shape D G2 / (4 cos_i cos_o), before the amplitude.
    double shape(const Vec3& wi, const Vec3& wo) const { return m_shape.value(wi, wo); }
    double distribution(const Vec3& h) const { return m_shape.distribution(h); }
    double lambda(const Vec3& w) const { return m_shape.lambda(w); }

  private:
    GgxShape m_shape;
    std::vector<double> m_amplitude;
};

/// Lambertian reflection f = albedo / pi, cosine-weighted sampling (pdf = cos / pi).
class LambertLobe final : public BxDF {
  public:
    explicit LambertLobe(std::vector<double> albedo) : m_albedo(std::move(albedo)) {}
    int wavelength_count() const override { return static_cast<int>(m_albedo.size()); }
    void f(const Vec3& wi, const Vec3& wo, double* out) const override;
    bool sample_f(const Vec3& wi, double uc, double u1, double u2, BxdfSample& out) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;

  private:
    std::vector<double> m_albedo;
};

}  // namespace folio
