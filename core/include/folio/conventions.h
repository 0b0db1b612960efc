#pragma once
// Folio's conventions, written once (docs/conventions.md):
//  - local frame: z is the sheet normal, x the machine direction (MD), y the cross direction (CD);
//  - theta from the normal, phi from +x; degrees at every interface a person touches, radians inside;
//  - directions point away from the surface: wi towards the light, wo towards the viewer, so the
//    mirror of wi = (theta, phi) is (theta, phi + 180 deg) and the retro direction is wi itself;
//  - f(wi, wo) is the BRDF in 1/sr without the cosine;
//  - every BSDF implements bsdf.h: sample(wo, ...) fixes wo, the direction the path arrived
//    along, and draws wi; pdf(wi, wo) is the solid-angle density of wi given wo. A table is
//    indexed by the light's incidence and samples exits; it meets this convention by
//    reciprocity in one place (table_bsdf.h);
//  - lengths in micrometres (_um), wavelengths in nanometres (_nm), absorption per micrometre;
//  - a sheet's back is described in the frame of the sheet turned over about its machine
//    direction x: flip_side (x, y, z) -> (x, -y, -z) takes a direction between the two frames,
//    so the back's incidences and exits have z > 0 towards the back's side exactly as the front's;
//  - in-plane curves: signed exit angle in degrees, positive on the specular side (mirror at
//    +theta_i), negative on the light's side (retro at -theta_i).
#include <cmath>

#include "folio/vec3.h"

namespace folio {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInvPi = 1.0 / kPi;

constexpr double radians(double deg) {
    return deg * (kPi / 180.0);
}
constexpr double degrees(double rad) {
    return rad * (180.0 / kPi);
}

/// Unit direction from polar angle theta and azimuth phi (radians), local sheet frame.
inline Vec3 spherical_direction(double theta_rad, double phi_rad) {
    const double st = std::sin(theta_rad);
    return {st * std::cos(phi_rad), st * std::sin(phi_rad), std::cos(theta_rad)};
}

/// Unit direction from (theta, phi) in degrees. Directions below the sheet have theta > 90.
inline Vec3 direction_deg(double theta_deg, double phi_deg) {
    return spherical_direction(radians(theta_deg), radians(phi_deg));
}

/// Polar angle of a unit vector in radians, [0, pi]; stable near the poles.
inline double theta_of(const Vec3& w) {
    return std::atan2(std::sqrt(w.x * w.x + w.y * w.y), w.z);
}

/// Azimuth of a vector in radians, [0, 2 pi).
inline double phi_of(const Vec3& w) {
    const double p = std::atan2(w.y, w.x);
    return p < 0 ? p + 2 * kPi : p;
}

/// The mirror direction of wi about the sheet normal: (theta, phi + 180 deg).
constexpr Vec3 mirror_direction(const Vec3& wi) {
    return {-wi.x, -wi.y, wi.z};
}

/// A direction in the frame of the sheet turned over about x (the back's frame), or back again.
constexpr Vec3 flip_side(const Vec3& w) {
    return {w.x, -w.y, -w.z};
}

/// In-plane exit direction of a lab sweep for the incidence (theta_i, phi_i): signed exit angle
/// in degrees, positive towards the mirror side, negative towards the light.
inline Vec3 in_plane_exit_direction(double phi_i_deg, double exit_deg) {
    const double phi = exit_deg >= 0 ? phi_i_deg + 180.0 : phi_i_deg;
    return direction_deg(std::fabs(exit_deg), phi);
}

}  // namespace folio
