#include "folio/optics/fresnel.h"

#include <algorithm>
#include <cmath>

namespace folio::optics {

FresnelAmplitudes fresnel_amplitudes(double cos_i, Complex n1, Complex n2) {
    FresnelAmplitudes a;
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    if (n1 == n2) {
        a.rs = a.rp = 0.0;
        a.ts = a.tp = 1.0;
        a.cos_t = cos_i;
        return a;
    }
    const double sin2_i = std::max(0.0, 1.0 - cos_i * cos_i);
    const Complex ratio = n1 / n2;
    const Complex sin2_t = ratio * ratio * sin2_i;
    Complex cos_t = std::sqrt(Complex(1.0) - sin2_t);
    // The root of the transmitted wave: a propagating wave carries energy away from the
    // interface (Re(n2 cos_t) > 0), an evanescent one decays away from it (Im(n2 cos_t) > 0).
    // Deciding by the imaginary part alone picks the wrong root out of an absorbing medium into
    // a transparent one, where Im(cos_t) is tiny and of either sign.
    const Complex n2ct_root = n2 * cos_t;
    const bool evanescent = std::fabs(cos_t.imag()) > std::fabs(cos_t.real());
    if (evanescent ? n2ct_root.imag() < 0 : n2ct_root.real() < 0) cos_t = -cos_t;
    a.cos_t = cos_t;
    // Total internal reflection into a transparent medium, by the real parts of the indices
    // (the direction model of the transport; for real indices the exact condition). Into an
    // absorbing medium the complex coefficients hold (a metal reflects less than 1).
    a.total_internal_reflection =
        n2.imag() == 0 && (n1.real() / n2.real()) * (n1.real() / n2.real()) * sin2_i >= 1.0;

    const Complex n1ci = n1 * cos_i, n2ct = n2 * cos_t, n2ci = n2 * cos_i, n1ct = n1 * cos_t;
    const Complex ds = n1ci + n2ct, dp = n2ci + n1ct;
    // ds or dp vanishes only for grazing incidence into an index-matched medium, handled above;
    // keep a guard so no NaN can leave.
    if (std::abs(ds) == 0.0 || std::abs(dp) == 0.0) {
        a.rs = a.rp = -1.0;
        a.ts = a.tp = 0.0;
        return a;
    }
    a.rs = (n1ci - n2ct) / ds;
    a.rp = (n2ci - n1ct) / dp;
    a.ts = 2.0 * n1ci / ds;
    a.tp = 2.0 * n1ci / dp;
    return a;
}

FresnelIntensities fresnel_intensities(double cos_i, Complex n1, Complex n2) {
    return fresnel_intensities(fresnel_amplitudes(cos_i, n1, n2));
}

FresnelIntensities fresnel_intensities(const FresnelAmplitudes& a) {
    FresnelIntensities f;
    f.Rs = std::clamp(std::norm(a.rs), 0.0, 1.0);
    f.Rp = std::clamp(std::norm(a.rp), 0.0, 1.0);
    if (a.total_internal_reflection) f.Rs = f.Rp = 1.0;
    f.Ts = 1.0 - f.Rs;
    f.Tp = 1.0 - f.Rp;
    return f;
}

double normal_incidence_reflectance(Complex n1, Complex n2) {
    return std::norm((n1 - n2) / (n1 + n2));
}

double snell_cos_t(double cos_i, double eta1, double eta2) {
    const double sin2_i = std::max(0.0, 1.0 - cos_i * cos_i);
    const double sin2_t = (eta1 / eta2) * (eta1 / eta2) * sin2_i;
    if (sin2_t >= 1.0) return -1.0;
    return std::sqrt(1.0 - sin2_t);
}

double brewster_angle(double n1, double n2) {
    return std::atan2(n2, n1);
}

double critical_angle(double n1, double n2) {
    if (n2 >= n1) return 0.5 * 3.14159265358979323846;
    return std::asin(n2 / n1);
}

}  // namespace folio::optics
