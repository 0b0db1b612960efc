#include "folio/theory/sphere_scattering.h"

#include <algorithm>
#include <cmath>

namespace folio::theory {

FresnelRsRp fresnel_real_index(double cos_i, double n) {
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    // Snell: sin t = sin i / n; from air into n > 1 there is always a transmitted wave.
    const double sin_t2 = (1 - cos_i * cos_i) / (n * n);
    const double cos_t = std::sqrt(std::max(0.0, 1 - sin_t2));
    const double rs = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    const double rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    return {rs * rs, rp * rp};
}

double sphere_cross_section(const Vec3& wi, const Vec3& wo, const Vec3& s_axis, double radius_um, double n,
                            Polarization pol) {
    const Vec3 sum = wi + wo;
    const double len = length(sum);
    if (!(len > 1e-12)) return 0.0;  // forward direction: grazing on the rim, no projected area
    const Vec3 h = sum / len;
    const FresnelRsRp f = fresnel_real_index(dot(wi, h), n);
    const Vec3 normal_of_plane = cross(wi, wo);
    const double plane = length(normal_of_plane);
    // Exact backscatter: theta = 0, R_s = R_p, the plane does not matter.
    const double cos_chi = plane > 1e-12 ? dot(s_axis, normal_of_plane / plane) : 1.0;
    const double c2 = cos_chi * cos_chi, s2 = 1 - c2;
    double r = 0;
    switch (pol) {
    case Polarization::S:
        r = c2 * f.rs + s2 * f.rp;
        break;
    case Polarization::P:
        r = s2 * f.rs + c2 * f.rp;
        break;
    default:
        r = 0.5 * (f.rs + f.rp);
        break;
    }
    return 0.25 * radius_um * radius_um * r;
}

double sphere_layer_reflectance(const Vec3& wi, const Vec3& s_axis, double radius_um, double n,
                                double spheres_per_um2, Polarization pol, double theta0, double theta1,
                                double phi0, double phi1) {
    // Midpoint rule in (cos theta, phi), where dOmega = d(cos theta) d(phi): smooth integrand.
    constexpr int kSteps = 64;
    const double c0 = std::cos(theta1), c1 = std::cos(theta0);
    const double dc = (c1 - c0) / kSteps, dp = (phi1 - phi0) / kSteps;
    double sum = 0;
    for (int i = 0; i < kSteps; ++i) {
        const double c = c0 + (i + 0.5) * dc, s = std::sqrt(std::max(0.0, 1 - c * c));
        for (int j = 0; j < kSteps; ++j) {
            const double phi = phi0 + (j + 0.5) * dp;
            sum += sphere_cross_section(wi, {s * std::cos(phi), s * std::sin(phi), c}, s_axis, radius_um, n,
                                        pol);
        }
    }
    return spheres_per_um2 * sum * dc * dp / wi.z;
}

}  // namespace folio::theory
