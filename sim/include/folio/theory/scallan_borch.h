#pragma once
// Scallan & Borch (1972, 1974): a sheet as n flat, incoherent cell-wall layers in air.
// Equation numbers are those of Schramm & Meyer's summary.
#include <cstdint>
#include <vector>

namespace folio::theory {

/// Reflectance, transmittance and absorptance of a layer or a stack (A = 1 - R - T, computed
/// without cancellation).
struct LayerRT {
    double reflectance = 0, transmittance = 1, absorptance = 0;
};

/// One layer (Eq. 1-2): two interfaces of reflectance r and single-pass transmittance f,
/// multiple reflections summed as a geometric series:
///   R1 = r + r (1-r)^2 f^2 / (1 - r^2 f^2),   T1 = (1-r)^2 f / (1 - r^2 f^2),
///   A1 = 1 - R1 - T1 = (1-r)(1-f) / (1 - r f).
/// one_minus_f is 1 - f passed separately (e.g. -expm1(-a t / cos)) so weak absorption keeps
/// its digits.
LayerRT single_layer(double r, double f, double one_minus_f);
LayerRT single_layer(double r, double f);

/// Two layers, each reflecting alike from either side, lit on `top`: the adding equations
/// (Stokes 1862, "On the intensity of the light reflected from or transmitted through a pile of
/// plates"), multiple reflections between them summed as a geometric series:
///   R = R_t + T_t^2 R_b / (1 - R_t R_b),   T = T_t T_b / (1 - R_t R_b).
/// R depends on which layer is lit; T does not.
LayerRT add_layers(const LayerRT& top, const LayerRT& bottom);

/// Number of layers from the basis weight (Eq. 3): n = V W / t, with V the specific volume of
/// the cell-wall material (cm^3/g), W the basis weight (g/m^2) and t the layer thickness (um);
/// V W is then a thickness in um.
double layer_count_from_basis_weight(double basis_weight_gsm, double specific_volume_cm3_per_g,
                                     double thickness_um);

/// Eq. 4 evaluated as its recursion R_n = R1 + R_{n-1} T1^2 / (1 - R1 R_{n-1}),
/// T_n = T_{n-1} T1 / (1 - R1 R_{n-1}). O(n); the reference the closed form is tested against.
LayerRT stack_recursive(const LayerRT& layer, int64_t n);

/// The closed form of Eq. 4 for n identical layers (Stokes' pile of plates), stable for any n:
/// with a = (1 + R1^2 - T1^2) / (2 R1), b = sqrt(a^2 - 1) and tanh(kappa) = 2 R1 b / (1 - R1^2 + T1^2),
///   R_n = tanh(n kappa) / (a tanh(n kappa) + b),   T_n = b sech(n kappa) / (a tanh(n kappa) + b).
/// a - 1 = A1 (1 - R1 + T1) / (2 R1) is formed from the absorptance, so there is no 1 - R1 R_n
/// cancellation. Without absorption it is exactly R_n = n R1 / (1 + (n-1) R1), i.e.
/// 2 n r / (1 + (2n - 1) r) for a layer of two interfaces r.
LayerRT stack_closed_form(const LayerRT& layer, int64_t n);

/// R_infinity: the limit of R_n as n grows (a - b, or 1 without absorption).
double stack_r_infinity(const LayerRT& layer);

/// Eq. 5: the area-weighted sum of point reflectances, fractions[k] the area fraction with k
/// layers (k = 0 contributes `r_zero`, the reflectance where there is no layer).
double formation_reflectance(const LayerRT& layer, const std::vector<double>& fractions, double r_zero = 0.0);
double formation_transmittance(const LayerRT& layer, const std::vector<double>& fractions);

/// Eq. 6: Eq. 5 with Poisson-distributed layer counts of mean n_mean,
///   R = e^(-n) [R1 n/1! + R2 n^2/2! + ...].
double poisson_formation_reflectance(const LayerRT& layer, double n_mean);
double poisson_formation_transmittance(const LayerRT& layer, double n_mean);

/// Poisson probabilities P(k; mean) for k = 0..k_max, computed in log space (no overflow).
std::vector<double> poisson_pmf(double mean, int k_max);

}  // namespace folio::theory
