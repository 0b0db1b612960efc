#pragma once
// Fresnel coefficients at a flat interface between media of complex refractive index
// n1 (incident side) and n2, and Snell's law for the propagation direction.
//
// Field basis (per ray): s perpendicular to the plane of incidence, p = d x s, so (s, p, d) is
// right-handed for the incident and for the outgoing ray. In this basis (Hecht, Optics, 4.4):
//   rs = (n1 cos_i - n2 cos_t) / (n1 cos_i + n2 cos_t)      ts = 2 n1 cos_i / (n1 cos_i + n2 cos_t)
//   rp = (n2 cos_i - n1 cos_t) / (n2 cos_i + n1 cos_t)      tp = 2 n1 cos_i / (n2 cos_i + n1 cos_t)
// with n1 sin_i = n2 sin_t and cos_t = sqrt(1 - sin_t^2) on the branch with Im(n2 cos_t) >= 0
// (the transmitted wave decays, or is evanescent under total internal reflection).
#include <complex>

namespace folio::optics {

using Complex = std::complex<double>;

struct FresnelAmplitudes {
    Complex rs, rp, ts, tp;
    Complex cos_t;                           ///< complex cosine of the transmission angle
    bool total_internal_reflection = false;  ///< no propagating transmitted wave
};

/// Amplitude coefficients for incidence cosine cos_i in [0, 1] (measured in medium n1).
/// Index-matched media (n1 == n2) give r = 0, t = 1 exactly; grazing incidence gives r = -1.
FresnelAmplitudes fresnel_amplitudes(double cos_i, Complex n1, Complex n2);

/// Intensity (power) reflectances and transmittances per polarisation; R + T = 1 per channel.
/// The transmitted power is 1 - R: the bulk absorption of an absorbing medium is applied along
/// the path (Bouguer-Beer), not at the interface.
struct FresnelIntensities {
    double Rs = 0, Rp = 0, Ts = 1, Tp = 1;
    double R_unpolarized() const { return 0.5 * (Rs + Rp); }
};
FresnelIntensities fresnel_intensities(double cos_i, Complex n1, Complex n2);
/// The same from amplitudes already computed (|r|^2 clamped to 1; 1 under total internal reflection).
FresnelIntensities fresnel_intensities(const FresnelAmplitudes& a);

/// Normal-incidence reflectance |(n1 - n2) / (n1 + n2)|^2.
double normal_incidence_reflectance(Complex n1, Complex n2);

/// Snell's law for real parts of the indices: the cosine of the refraction angle for incidence
/// cosine cos_i, or a negative value when the light is totally internally reflected.
double snell_cos_t(double cos_i, double eta1, double eta2);

/// Brewster angle (radians) from n1 into n2, real indices: tan(theta_B) = n2 / n1.
double brewster_angle(double n1, double n2);
/// Critical angle (radians) from n1 into n2 < n1: sin(theta_c) = n2 / n1; pi/2 when n2 >= n1.
double critical_angle(double n1, double n2);

}  // namespace folio::optics
