#pragma once
// Oracles for thin films (the tests compare the simulator's film interfaces with these):
//  - the characteristic-matrix method (Abeles; Born & Wolf 1.6, Macleod "Thin-Film Optical
//    Filters" 2.2): each layer j is
//        M_j = [[cos d_j, -i sin d_j / eta_j], [-i eta_j sin d_j, cos d_j]],
//        d_j = 2 pi N_j t_j cos(theta_j) / lambda,
//    with tilted admittances eta = N cos(theta) (s) or N / cos(theta) (p), N cos(theta) from
//    Snell's invariant N sin(theta) = N_0 sin(theta_0) (complex indices allowed, the root with
//    Im >= 0 for decaying waves); [B, C] = (prod M_j) [1, eta_sub], r = (eta_0 B - C)/(eta_0 B + C),
//    t = 2 eta_0 / (eta_0 B + C), R = |r|^2, T = 4 eta_0 Re(eta_sub) / |eta_0 B + C|^2;
//  - the Airy formula for one film: r = (r01 + r12 e^{2 i d}) / (1 + r01 r12 e^{2 i d});
//  - incoherent layers: intensities only, the pile-of-plates sum with the single-pass
//    transmittance exp(-4 pi k t / (lambda cos theta)).
#include <complex>
#include <vector>

namespace folio::theory {

using Complex = std::complex<double>;

struct FilmLayerSpec {
    Complex n;  ///< complex index n + i k
    double thickness_nm = 0;
};

struct FilmRT {
    Complex r, t;         ///< amplitude coefficients (coherent results only)
    double R = 0, T = 0;  ///< reflectance and transmittance (A = 1 - R - T)
};

/// Characteristic-matrix response of the stack (top to bottom) between an incidence medium of
/// real index n0 and a substrate n_sub, at incidence angle theta0 (cos_theta0) from n0.
/// s: true for s polarisation, false for p.
FilmRT characteristic_matrix(double n0, const std::vector<FilmLayerSpec>& layers, Complex n_sub,
                             double cos_theta0, double lambda_nm, bool s);

/// Airy's formula for one film n1 of thickness d between n0 and n2.
FilmRT airy_single_film(double n0, Complex n1, double d_nm, Complex n2, double cos_theta0, double lambda_nm,
                        bool s);

/// One film treated incoherently (intensities of its two interfaces and the attenuation
/// across it summed over all internal reflections).
FilmRT incoherent_single_film(double n0, Complex n1, double d_nm, Complex n2, double cos_theta0,
                              double lambda_nm, bool s);

}  // namespace folio::theory
