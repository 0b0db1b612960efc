#pragma once
// Single scattering by opaque specular spheres: the closed form that checks how the Monte Carlo
// turns polarisation from the sheet's plane of incidence into each sphere point's own.
//
// Derivation. A ray of incident direction k = -wi that meets a sphere of radius r at the point
// with outward normal n leaves in the mirror direction wo = k - 2 (k . n) n, so n is the half
// vector h = (wi + wo) / |wi + wo| and the local angle of incidence is cos(theta) = wi . h. In
// geometrical optics the rays that reach a solid angle dOmega around wo come through the patch of
// the sphere around h of projected area (r^2 / 4) dOmega (the classical result that a mirror sphere
// scatters isotropically; van de Hulst 1957, "Light Scattering by Small Particles", sec. 12.21),
// each with the Fresnel reflectance of its local plane of incidence, the plane of wi and wo:
//   dsigma/dOmega (wi -> wo) = (r^2 / 4) [ (E_s'^2) R_s(theta) + (E_p'^2) R_p(theta) ] / |E|^2,
// E_s', E_p' the incident field's components along the local s axis e' = wi x wo / |wi x wo|
// and the local p axis. The incident light's own s axis e (perpendicular to the sheet's plane of
// incidence, the plane of wi and z) differs from e' by the angle chi about wi, cos(chi) = e . e':
//   s light:        cos^2 chi R_s + sin^2 chi R_p
//   p light:        sin^2 chi R_s + cos^2 chi R_p
//   unpolarised:    (R_s + R_p) / 2
// A tracer that kept the sheet's s/p labels instead of rotating them would give R_s for s light
// and R_p for p light everywhere. The light that enters an opaque sphere is absorbed, so nothing
// else leaves it.
//
// A layer of n_A such spheres per unit area, sparse enough that no sphere shades or lights
// another, reflects the fraction
//   rho(cell) = n_A / cos(theta_i) * integral over the cell of dsigma/dOmega dOmega
// of the light incident on the sheet (irradiance E cos(theta_i) per unit area, each sphere
// intercepting E pi r^2) into a cell of exit directions; its BRDF is
// f = n_A dsigma/dOmega / (cos theta_i cos theta_o).
#include "folio/polarization.h"
#include "folio/vec3.h"

namespace folio::theory {

/// Fresnel intensity reflectances (s, p) from air into a real index n at cos(theta) = cos_i.
struct FresnelRsRp {
    double rs, rp;
};
FresnelRsRp fresnel_real_index(double cos_i, double n);

/// dsigma/dOmega (um^2 / sr) for reflection of light from wi into wo by a sphere of radius r and
/// real index n; `s_axis` is the incident light's s axis (unit, perpendicular to wi).
double sphere_cross_section(const Vec3& wi, const Vec3& wo, const Vec3& s_axis, double radius_um, double n,
                            Polarization pol);

/// The fraction of the incident light that a sparse layer of spheres (spheres_per_um2) reflects
/// into the exit cell theta in [theta0, theta1], phi in [phi0, phi1] (radians), by quadrature.
double sphere_layer_reflectance(const Vec3& wi, const Vec3& s_axis, double radius_um, double n,
                                double spheres_per_um2, Polarization pol, double theta0, double theta1,
                                double phi0, double phi1);

}  // namespace folio::theory
