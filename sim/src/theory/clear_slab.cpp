#include "folio/theory/clear_slab.h"

#include <cmath>

#include "folio/conventions.h"
#include "folio/optics/fresnel.h"

namespace folio::theory {

namespace {
double fresnel_r(double n, double theta, Polarization pol) {
    const optics::FresnelIntensities f = optics::fresnel_intensities(std::cos(theta), 1.0, n);
    return pol == Polarization::S ? f.Rs : pol == Polarization::P ? f.Rp : f.R_unpolarized();
}
}  // namespace

double hemispherical_fresnel_reflectance(double n) {
    // Midpoint rule in u = sin^2(theta) (2 sin cos dtheta = du), 20000 steps.
    constexpr int kSteps = 20000;
    double sum = 0;
    for (int k = 0; k < kSteps; ++k) {
        const double u = (k + 0.5) / kSteps;
        sum += fresnel_r(n, std::asin(std::sqrt(u)), Polarization::Unpolarized);
    }
    return sum / kSteps;
}

ClearSlabOnWhite::ClearSlabOnWhite(double n) : m_n(n), m_r_bar(hemispherical_fresnel_reflectance(n)) {}

double ClearSlabOnWhite::diffuse_brdf(double theta_i, double theta_o, Polarization pol) const {
    return (1 - fresnel_r(m_n, theta_i, pol)) * (1 - fresnel_r(m_n, theta_o, Polarization::Unpolarized)) /
           (kPi * (1 - m_r_bar));
}

double ClearSlabOnWhite::specular(double theta_i, Polarization pol) const {
    return fresnel_r(m_n, theta_i, pol);
}

}  // namespace folio::theory
