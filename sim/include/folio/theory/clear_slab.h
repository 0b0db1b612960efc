#pragma once
// A clear, non-absorbing slab of index n lying on an ideal white Lambertian reflector (optical
// contact): albedo 1, a mirror spike R(theta_i) from the top surface and a diffuse BRDF with a
// closed form in Fresnel terms.
//
// Derivation. Nothing in the slab absorbs or scatters, so the radiance travelling up inside it
// is exactly what the reflector emits: Lambertian (isotropic) and unpolarised, since the
// reflector depolarises and re-emits all it receives. Leaving through the top surface towards
// theta_o it keeps 1 - R_u(theta_o) of its power, R_u the unpolarised Fresnel reflectance
// (the same from either side, by Stokes' relations), and its radiance is divided by n^2
// (etendue), so the diffuse BRDF is proportional to 1 - R_u(theta_o). Light that is internally
// reflected goes back to the reflector and is re-emitted, so everything that entered,
// 1 - R(theta_i) for the incident polarisation, eventually leaves:
//   f_d(wi, wo) = (1 - R(theta_i)) (1 - R_u(theta_o)) / (pi (1 - R_bar)),
//   R_bar = integral_0^(pi/2) R_u(theta) 2 sin(theta) cos(theta) d(theta),
// which integrates to 1 - R(theta_i) against cos(theta_o) over the hemisphere.
#include "folio/polarization.h"

namespace folio::theory {

/// Hemispherical (cosine-weighted) average of the unpolarised Fresnel reflectance from air into n.
double hemispherical_fresnel_reflectance(double n);

/// The slab of index n on white; R_bar is computed once.
class ClearSlabOnWhite {
  public:
    explicit ClearSlabOnWhite(double n);
    /// Diffuse BRDF (1/sr) for incidence theta_i and exit theta_o (radians).
    double diffuse_brdf(double theta_i, double theta_o, Polarization pol) const;
    /// The mirror reflectance R(theta_i) of the top surface for the incident polarisation.
    double specular(double theta_i, Polarization pol) const;

  private:
    double m_n, m_r_bar;
};

}  // namespace folio::theory
