#pragma once
// The samplers every part of Folio draws directions and choices with, each beside its density
// (the pattern of pbrt-v4's util/sampling.h). Inputs u are uniform in [0, 1).
#include <algorithm>
#include <cmath>

#include "folio/conventions.h"

namespace folio {

/// Cosine-weighted direction on the upper hemisphere (z up), by Malley's method: a uniform
/// point of the unit disk (r = sqrt(u1), phi = 2 pi u2) lifted onto the hemisphere.
///   pdf(w) = cos(theta) / pi
inline Vec3 sample_cosine_hemisphere(double u1, double u2) {
    const double r = std::sqrt(u1), phi = 2 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u1))};
}
inline double cosine_hemisphere_pdf(double cos_theta) {
    return cos_theta > 0 ? cos_theta * kInvPi : 0.0;
}

/// The Henyey-Greenstein phase function (Henyey & Greenstein 1941) of asymmetry g in (-1, 1),
/// per steradian, at the cosine mu of the scattering angle:
///   p(mu) = (1 - g^2) / (4 pi (1 + g^2 - 2 g mu)^(3/2)),  mean cosine g.
inline double henyey_greenstein_pdf(double g, double mu) {
    const double d = std::max(1e-300, 1 + g * g - 2 * g * mu);
    return (1 - g * g) / (4 * kPi * d * std::sqrt(d));
}

/// The cosine of a Henyey-Greenstein scattering angle from u, by inverting its CDF:
///   mu = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g).
/// That form cancels catastrophically as g -> 0; multiplied out with v = 2u - 1 it is
///   mu = (2v + g (v^2 + 3) + 2 g^2 v + g^3 (v^2 - 1)) / (2 (1 + g v)^2),
/// exact at g = 0 (mu = v) and free of cancellation for small |g|, while the first form is the
/// accurate one near g = +-1 (its fraction runs from 1 + g to 1 - g). Each is used where it is
/// accurate; both are the same function.
inline double sample_henyey_greenstein_cos(double g, double u) {
    const double v = 2 * u - 1;
    double mu;
    if (std::abs(g) < 0.5) {
        const double a = 1 + g * v;
        mu = (2 * v + g * (v * v + 3) + 2 * g * g * v + g * g * g * (v * v - 1)) / (2 * a * a);
    } else {
        const double s = (1 - g) * (1 + g) / (1 - g + 2 * g * u);
        mu = (1 + g * g - s * s) / (2 * g);
    }
    return std::clamp(mu, -1.0, 1.0);
}

/// Chooses index i of `count` non-negative weights with probability w_i / sum w, from u. Returns
/// -1 when the weights sum to nothing. `pmf` receives the chosen probability, `u_remapped` the
/// position of u inside the chosen interval rescaled to [0, 1] -- a fresh uniform for the next
/// decision, so one random number serves both.
inline int sample_discrete(const double* weights, int count, double u, double* pmf = nullptr,
                           double* u_remapped = nullptr) {
    double total = 0;
    for (int i = 0; i < count; ++i)
        total += weights[i];
    if (!(total > 0)) return -1;
    const double target = u * total;
    double below = 0;
    int chosen = count - 1;
    for (int i = 0; i < count; ++i) {
        if (weights[i] > 0 && (target < below + weights[i] || i == count - 1)) {
            chosen = i;
            break;
        }
        below += weights[i];
    }
    while (chosen > 0 && !(weights[chosen] > 0))
        below -= weights[--chosen];  // the last non-empty one
    if (pmf) *pmf = weights[chosen] / total;
    if (u_remapped) *u_remapped = std::clamp((target - below) / weights[chosen], 0.0, 1.0);
    return chosen;
}

}  // namespace folio
