#pragma once
// Folio's one BSDF interface (the convention is stated in conventions.h): every material that
// the renderer, the viewer, the fit and the tests evaluate -- a table, the fitted lobes, glTF's
// metallic-roughness, the paper/ink coverage blend -- implements it.
//
//   f(wi, wo)              BSDF in 1/sr without the cosine, per wavelength
//   sample(wo, uc, u1, u2) draws wi given wo: the direction the path arrived along (the viewer,
//                          wo) is fixed and the direction towards the light (wi) is drawn
//   pdf(wi, wo)            the solid-angle density with which sample(wo) produces wi
//   eval(wi, wo)           f and pdf together (tables share one lookup between them)
//   transmits()            wi may lie below the surface (wi.z < 0: light passing through a
//                          thin sheet from its far side); the cosine factor is then |wi.z|
//
// Local frame of conventions.h: z the normal, x the machine direction, both directions away
// from the surface. No NaN or Inf leaves any of these: a direction the BSDF cannot produce has
// pdf 0, a sample that produces none is std::nullopt.
#include <optional>

#include "folio/conventions.h"
#include "folio/spectrum.h"

namespace folio {

/// A direction drawn by Bsdf::sample and what an estimator needs there.
struct BsdfSample {
    Spectrum f;                 ///< f(wi, wo) per wavelength (1/sr)
    Vec3 wi;                    ///< the drawn direction, towards the light
    double pdf = 0;             ///< solid-angle density of wi (> 0 in every returned sample)
    bool delta = false;         ///< a specular event: f and pdf are Dirac factors, not densities
    bool transmission = false;  ///< wi lies on the other side of the surface from wo
};

/// f and pdf at one pair of directions.
struct BsdfEval {
    Spectrum f;
    double pdf = 0;
};

class Bsdf {
  public:
    virtual ~Bsdf() = default;
    virtual int wavelength_count() const = 0;
    virtual Spectrum f(const Vec3& wi, const Vec3& wo) const = 0;
    /// Density of wi given wo: what sample(wo, ...) draws.
    virtual double pdf(const Vec3& wi, const Vec3& wo) const = 0;
    /// Draws wi for wo from a 1-D choice uc and a 2-D (u1, u2), all in [0, 1).
    virtual std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const = 0;
    virtual BsdfEval eval(const Vec3& wi, const Vec3& wo) const { return {f(wi, wo), pdf(wi, wo)}; }
    /// Whether light from the far side (wi.z < 0) passes: a renderer then looks for lights and
    /// samples directions behind the surface too. Otherwise f and pdf are 0 there.
    virtual bool transmits() const { return false; }
};

/// A sample record from a drawn direction: empty unless the density is positive and finite.
inline std::optional<BsdfSample> make_sample(const Vec3& wi, BsdfEval e) {
    if (!(e.pdf > 0) || !std::isfinite(e.pdf)) return std::nullopt;
    BsdfSample s;
    s.f = e.f;
    s.wi = wi;
    s.pdf = e.pdf;
    return s;
}

}  // namespace folio
