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
