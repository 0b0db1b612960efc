#include "folio/theory/lambertian_backing.h"

#include <algorithm>
#include <cmath>

#include "folio/conventions.h"
#include "folio/optics/fresnel.h"

namespace folio::theory {

namespace {

struct Channel {
    double R_top, T_in_g;
};

// The stack of walls 2..N at air angle theta (cosine cos_air) for one polarisation, and the
// interface reflectance r at that angle.
void upper_system(const SheetSpec& sheet, double cos_air, Polarization pol, double& r, double& Rs,
                  double& Ts) {
    const optics::FresnelIntensities f = optics::fresnel_intensities(cos_air, 1.0, sheet.ior);
    r = pol == Polarization::P ? f.Rp : f.Rs;
    SheetSpec above = sheet;
    above.layers = sheet.layers - 1;
    above.theta_deg = degrees(std::acos(std::clamp(cos_air, 0.0, 1.0)));
    const LayerRT s = stack_of_plates(above, pol);
    Rs = s.reflectance;
    Ts = s.transmittance;
}

double one_polarization(const SheetSpec& sheet, Polarization pol) {
    const double n = sheet.ior, a = sheet.absorption_per_um, t = sheet.thickness_um;
    // Incident light down to the reflector.
    const double cos_i = std::cos(radians(sheet.theta_deg));
    double r, Rs, Ts;
    upper_system(sheet, cos_i, pol, r, Rs, Ts);
    const double R_top = Rs + Ts * Ts * r / (1 - Rs * r);
    const double T_in = Ts * (1 - r) / (1 - Rs * r);
    const double cos_wall_i = optics::snell_cos_t(cos_i, 1.0, n);
    const double g_i = std::exp(-a * t / cos_wall_i);

    // Lambertian re-emission, averaged over u = sin^2(theta') by the midpoint rule, split at
    // the critical angle u_c = 1/n^2, and over s and p.
    const double u_c = 1.0 / (n * n);
    double escape = 0, back = 0;
    constexpr int kSteps = 20000;
    for (int part = 0; part < 2; ++part) {
        const double u0 = part == 0 ? 0.0 : u_c, u1 = part == 0 ? u_c : 1.0;
        const double du = (u1 - u0) / kSteps;
        for (int k = 0; k < kSteps; ++k) {
            const double u = u0 + (k + 0.5) * du;
            const double cos_wall = std::sqrt(1 - u);
            const double g = std::exp(-a * t / cos_wall);
            if (part == 1) {  // total internal reflection at wall 1's top
                back += g * g * du;
                continue;
            }
            const double cos_air = std::sqrt(std::max(0.0, 1 - n * n * u));
            for (Polarization q : {Polarization::S, Polarization::P}) {
                double rq, Rq, Tq;
                upper_system(sheet, cos_air, q, rq, Rq, Tq);
                const double R_up = rq + (1 - rq) * (1 - rq) * Rq / (1 - rq * Rq);
                const double T_up = (1 - rq) * Tq / (1 - rq * Rq);
                escape += 0.5 * g * T_up * du;
                back += 0.5 * g * g * R_up * du;
            }
        }
    }
    return R_top + T_in * g_i * escape / (1 - back);
}

}  // namespace

double reflectance_over_lambertian(const SheetSpec& sheet, Polarization pol) {
    if (pol == Polarization::Unpolarized)
        return 0.5 * (one_polarization(sheet, Polarization::S) + one_polarization(sheet, Polarization::P));
    return one_polarization(sheet, pol);
}

}  // namespace folio::theory
