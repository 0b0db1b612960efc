#pragma once
// Closed forms and exact solutions of radiative transfer in a plane-parallel turbid slab
// (index-matched boundaries, collimated light at normal incidence unless stated), the oracles of
// the `turbid` component. Optical depth tau = (mu_s + mu_a) d, single-scattering albedo
// w = mu_s / (mu_s + mu_a), Henyey-Greenstein asymmetry g.
#include <vector>

namespace folio::theory {

/// Light scattered exactly once, leaving a slab at normal incidence (Chandrasekhar 1960, ch. I;
/// van de Hulst 1980, ch. 9): with p the HG phase function per steradian and mu the cosine of
/// the exit direction,
///   R1 = w 2 pi int_0^1 p(-mu) mu / (1 + mu) (1 - exp(-tau (1 + 1/mu))) d mu,
///   T1 = w 2 pi int_0^1 p(mu) mu / (mu - 1) (exp(-tau / mu) - exp(-tau)) d mu,
/// (the T1 integrand tends to tau exp(-tau) as mu -> 1).
struct SingleScattering {
    double reflectance = 0, transmittance = 0;
};
SingleScattering single_scattering_slab(double tau, double albedo, double g);

/// Chandrasekhar's H function of isotropic scattering with albedo w (0 < w <= 1), at mu in
/// [0, 1]: the solution of
///   H(mu) = 1 + (w / 2) mu H(mu) int_0^1 H(mu') / (mu + mu') d mu'
/// (Chandrasekhar 1960, ch. V), solved once on 96 Gauss-Legendre nodes by iterating the
/// equivalent form 1 / H(mu) = sqrt(1 - w) + (w / 2) int_0^1 mu' H(mu') / (mu + mu') d mu'
/// (fast for w < 0.999), or the form above (slow but convergent at w = 1).
class ChandrasekharH {
  public:
    explicit ChandrasekharH(double albedo);
    double operator()(double mu) const;

  private:
    double m_albedo;
    bool m_conservative_form;
    std::vector<double> m_h;  // at the nodes
};

/// The plane albedo of a semi-infinite isotropically scattering medium lit at cosine mu0: all
/// the light it reflects, exactly,
///   A(mu0) = 1 - H(mu0) sqrt(1 - w)    (Chandrasekhar 1960, eq. IV.(55)).
double semi_infinite_isotropic_albedo(double albedo, double mu0);

/// The similarity relation (van de Hulst 1980, ch. 14): a medium of albedo w and asymmetry g
/// reflects like an isotropic one of albedo w* = w (1 - g) / (1 - w g) (and optical depth
/// tau* = (1 - w g) tau). Exact in the diffusion limit (w* -> 1), a few per cent off for the
/// semi-infinite plane albedo at w* = 0.9.
double similar_isotropic_albedo(double albedo, double g);

}  // namespace folio::theory
