#pragma once
// The specular-aligned frame of an incidence (docs/table-format.md).
//
// The two rotations of docs/table-format.md -- by -phi_i about z, so the plane of incidence becomes x-z, then
// by theta_i about y, so the mirror direction (theta_i, phi_i + 180) becomes the pole -- are
// followed by a rotation of +phi_i about the pole:
//   M(theta, phi) = R_z(phi) R_y(theta) R_z(-phi).
// The mirror still lands on the pole (R_z leaves it fixed), and M is now the minimal rotation
// about the axis z x mirror, continuous in wi everywhere: at theta_i = 0 it is the identity
// whatever phi_i, so a table has no pole artefact at normal incidence.
// Transmission uses M_t(theta, phi) = R_z(phi) R_y(-theta) R_z(-phi), which takes the
// straight-through direction -wi to the south pole.
#include "folio/vec3.h"

namespace folio {

class SpecularFrame {
  public:
    SpecularFrame() = default;
    /// Reflection frame of the incidence (theta_i, phi_i), radians.
    static SpecularFrame reflection(double theta_rad, double phi_rad);
    /// Transmission frame of the incidence (theta_i, phi_i), radians.
    static SpecularFrame transmission(double theta_rad, double phi_rad);
    /// The same frames from the unit direction wi (wi.z >= 0) without trigonometry: M is the
    /// rotation by theta_i about u = (-sin phi_i, cos phi_i, 0) (Rodrigues), with k = sin(theta) u
    /// = (-wi.y, wi.x, 0) and c = cos(theta) = wi.z:
    ///   M = c I + [k]x + k k^T / (1 + c);   transmission: k -> -k.
    static SpecularFrame reflection_towards(const Vec3& wi);
    static SpecularFrame transmission_towards(const Vec3& wi);

    /// A sheet-frame direction expressed in this frame.
    Vec3 to_frame(const Vec3& w) const {
        return {m[0][0] * w.x + m[0][1] * w.y + m[0][2] * w.z, m[1][0] * w.x + m[1][1] * w.y + m[1][2] * w.z,
                m[2][0] * w.x + m[2][1] * w.y + m[2][2] * w.z};
    }
    /// A frame direction back in the sheet frame (the transpose: M is a rotation).
    Vec3 to_sheet(const Vec3& v) const {
        return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z, m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
                m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
    }
    /// The sheet normal in this frame.
    Vec3 normal() const { return {m[0][2], m[1][2], m[2][2]}; }

  private:
    double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
};

}  // namespace folio
