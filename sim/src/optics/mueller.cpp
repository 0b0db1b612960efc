#include "folio/optics/mueller.h"

#include <algorithm>
#include <cmath>

namespace folio::optics {

FresnelMueller reflection_mueller(const FresnelAmplitudes& a) {
    FresnelMueller m;
    // |r| <= 1 (from an absorbing medium the complex formulas can exceed 1 for the
    // inhomogeneous wave this ray model does not carry); |r| = 1 under total internal reflection.
    double rs2 = std::min(std::norm(a.rs), 1.0), rp2 = std::min(std::norm(a.rp), 1.0);
    if (a.total_internal_reflection) rs2 = rp2 = 1.0;
    const Complex cross_term = a.rs * std::conj(a.rp);
    const double scale = (std::abs(cross_term) > 0) ? std::sqrt(rs2 * rp2) / std::abs(cross_term) : 0.0;
    m.A = 0.5 * (rs2 + rp2);
    m.B = 0.5 * (rs2 - rp2);
    m.C = cross_term.real() * scale;
    m.S = cross_term.imag() * scale;
    return m;
}

FresnelMueller transmission_mueller(const FresnelAmplitudes& a, const FresnelIntensities& f) {
    FresnelMueller m;
    m.A = 0.5 * (f.Ts + f.Tp);
    m.B = 0.5 * (f.Ts - f.Tp);
    const double magnitude = std::sqrt(f.Ts * f.Tp);
    const double delta = std::arg(a.ts * std::conj(a.tp));
    m.C = magnitude * std::cos(delta);
    m.S = magnitude * std::sin(delta);
    return m;
}

Stokes rotate_stokes(const Stokes& s, double cos_2psi, double sin_2psi) {
    return {s[0], cos_2psi * s[1] + sin_2psi * s[2], -sin_2psi * s[1] + cos_2psi * s[2], s[3]};
}

void rotation_double_angle(const Vec3& from, const Vec3& to, const Vec3& d, double& cos_2psi,
                           double& sin_2psi) {
    const double c = dot(from, to);
    const double s = dot(cross(from, to), d);
    const double norm2 = c * c + s * s;
    if (norm2 <= 0) {
        cos_2psi = 1;
        sin_2psi = 0;
        return;
    }
    cos_2psi = (c * c - s * s) / norm2;
    sin_2psi = 2 * c * s / norm2;
}

}  // namespace folio::optics
