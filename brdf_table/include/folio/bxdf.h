#pragma once
// A pbrt-style BxDF interface in Folio's conventions (conventions.h): local frame with z the
// sheet normal, both directions pointing away from the surface, wi towards the light, wo
// towards the viewer, f without the cosine, per wavelength.
#include <array>

#include "folio/conventions.h"

namespace folio {

inline constexpr int kMaxBxdfWavelengths = 64;

struct BxdfSample {
    Vec3 wo;
    double pdf = 0;                               ///< solid-angle density of wo
    std::array<double, kMaxBxdfWavelengths> f{};  ///< f(wi, wo) per wavelength (1/sr)
};

class BxDF {
  public:
    virtual ~BxDF() = default;
    virtual int wavelength_count() const = 0;
    /// f(wi, wo) per wavelength into out[0 .. wavelength_count()).
    virtual void f(const Vec3& wi, const Vec3& wo, double* out) const = 0;
    /// Draws wo with density pdf(wi, wo) from a 1-D choice uc and a 2-D (u1, u2), all in [0, 1).
    /// False when no direction is produced (the sample then carries no energy).
    virtual bool sample_f(const Vec3& wi, double uc, double u1, double u2, BxdfSample& out) const = 0;
    /// Solid-angle density with which sample_f produces wo for wi.
    virtual double pdf(const Vec3& wi, const Vec3& wo) const = 0;
    /// f(wi, wo) into out and pdf(wi, wo) returned, in one go (tables share their lookup).
    virtual double f_pdf(const Vec3& wi, const Vec3& wo, double* out) const {
        f(wi, wo, out);
        return pdf(wi, wo);
    }
};

}  // namespace folio
