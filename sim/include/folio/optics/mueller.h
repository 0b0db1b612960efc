#pragma once
// Stokes vectors and the Mueller matrices of a Fresnel interface.
//
// A Stokes vector (I, Q, U, V) is expressed in the ray's frame (s, p, d), s its reference axis:
// Q = I_s - I_p, U the excess at +45 deg from s towards p, V circular. In the (s, p) basis of a
// plane of incidence, a Fresnel interface has the Mueller matrix (Collett, Polarized Light, 2005)
//   | A  B  0  0 |    A = (|a_s|^2 + |a_p|^2) / 2,  B = (|a_s|^2 - |a_p|^2) / 2,
//   | B  A  0  0 |    C = Re(a_s a_p*),  S = Im(a_s a_p*)
//   | 0  0  C  S |    for the reflection amplitudes a = r; for transmission the intensities
//   | 0  0 -S  C |    T_s, T_p replace |a|^2 and sqrt(T_s T_p) carries the phase of t_s t_p*.
#include <array>

#include "folio/optics/fresnel.h"
#include "folio/vec3.h"

namespace folio::optics {

using Stokes = std::array<double, 4>;

inline constexpr Stokes kUnpolarized{1, 0, 0, 0};
inline constexpr Stokes kSPolarized{1, 1, 0, 0};
inline constexpr Stokes kPPolarized{1, -1, 0, 0};

/// The non-zero entries of a Fresnel Mueller matrix (see above).
struct FresnelMueller {
    double A = 1, B = 0, C = 1, S = 0;
    Stokes apply(const Stokes& s) const {
        return {A * s[0] + B * s[1], B * s[0] + A * s[1], C * s[2] + S * s[3], -S * s[2] + C * s[3]};
    }
    /// Outgoing intensity for incoming Stokes s.
    double intensity(const Stokes& s) const { return A * s[0] + B * s[1]; }
};

FresnelMueller reflection_mueller(const FresnelAmplitudes& a);
FresnelMueller transmission_mueller(const FresnelAmplitudes& a, const FresnelIntensities& f);

/// Rotates the reference axis of a Stokes vector by psi (radians, counter-clockwise about the
/// propagation direction d from the old axis to the new one):
///   Q' = cos(2 psi) Q + sin(2 psi) U,  U' = -sin(2 psi) Q + cos(2 psi) U.
Stokes rotate_stokes(const Stokes& s, double cos_2psi, double sin_2psi);

/// cos(2 psi) and sin(2 psi) of the angle from unit axis `from` to unit axis `to`, both
/// perpendicular to the unit direction d.
void rotation_double_angle(const Vec3& from, const Vec3& to, const Vec3& d, double& cos_2psi,
                           double& sin_2psi);

}  // namespace folio::optics
