#include "folio/frame.h"

#include <cmath>

namespace folio {

namespace {

// M = R_z(phi) R_y(alpha) R_z(-phi), written out.
SpecularFrame make(double alpha, double phi, double (&m)[3][3]) {
    const double ca = std::cos(alpha), sa = std::sin(alpha), cp = std::cos(phi), sp = std::sin(phi);
    // R_y(alpha) = [[ca, 0, sa], [0, 1, 0], [-sa, 0, ca]]  (x' = x ca + z sa, z' = -x sa + z ca)
    const double ry[3][3] = {{ca, 0, sa}, {0, 1, 0}, {-sa, 0, ca}};
    const double rz[3][3] = {{cp, -sp, 0}, {sp, cp, 0}, {0, 0, 1}};
    const double rzi[3][3] = {{cp, sp, 0}, {-sp, cp, 0}, {0, 0, 1}};
    double t[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            t[i][j] = 0;
            for (int k = 0; k < 3; ++k)
                t[i][j] += ry[i][k] * rzi[k][j];
        }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            m[i][j] = 0;
            for (int k = 0; k < 3; ++k)
                m[i][j] += rz[i][k] * t[k][j];
        }
    return {};
}

void rodrigues(const Vec3& wi, double sign, double (&m)[3][3]) {
    const double c = wi.z, kx = -sign * wi.y, ky = sign * wi.x;
    const double inv = 1.0 / (1.0 + c);
    // [k]x = [[0, -kz, ky], [kz, 0, -kx], [-ky, kx, 0]] with kz = 0.
    m[0][0] = c + kx * kx * inv;
    m[0][1] = kx * ky * inv;
    m[0][2] = ky;
    m[1][0] = kx * ky * inv;
    m[1][1] = c + ky * ky * inv;
    m[1][2] = -kx;
    m[2][0] = -ky;
    m[2][1] = kx;
    m[2][2] = c;
}

}  // namespace

SpecularFrame SpecularFrame::reflection_towards(const Vec3& wi) {
    SpecularFrame f;
    rodrigues(wi, 1.0, f.m);
    return f;
}

SpecularFrame SpecularFrame::transmission_towards(const Vec3& wi) {
    SpecularFrame f;
    rodrigues(wi, -1.0, f.m);
    return f;
}

SpecularFrame SpecularFrame::reflection(double theta_rad, double phi_rad) {
    SpecularFrame f;
    make(theta_rad, phi_rad, f.m);
    return f;
}

SpecularFrame SpecularFrame::transmission(double theta_rad, double phi_rad) {
    SpecularFrame f;
    make(-theta_rad, phi_rad, f.m);
    return f;
}

}  // namespace folio
