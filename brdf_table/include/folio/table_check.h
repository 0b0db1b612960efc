#pragma once
// The checks `folio-table check` runs on a table: energy (the albedo, the table's own integral
// and R + T at most 1 within their errors, on each side) and reciprocity judged by the values'
// standard errors (reflection on each side; transmission between the sides).
//
// Reciprocity, f(a, b) = f(b, a), over every pair of the sampled incidence directions and their
// mirror sides (for an isotropic table, pairs that differ by a turn about the normal once):
// z = |f(a, b) - f(b, a)| / sqrt(s(a, b)^2 + s(b, a)^2), f the mean over wavelengths of the
// table's point estimate and s its standard error (the wavelengths share their rays, so one
// statistic per pair). A reciprocal table fails when
//  - more pairs have z > 4 than noise explains: under noise alone a pair exceeds 4 sigma with
//    probability at most p0 = kReciprocityTailProbability (a heavy-tailed allowance, see below),
//    and the table fails when the binomial probability of seeing at least as many such pairs
//    among all of them falls below kReciprocitySignificance; or
//  - any pair has z > 8 (more than noise of any plausible tail gives).
// p0: for Gaussian errors P(|Z| > 4) = 6.3e-5, but a facet reached by few rays has a
// skewed, heavy-tailed estimate and a standard error estimated from those few rays; a
// Student t with 5 degrees of freedom, a fair model of that, gives P(|T| > 4) = 0.0103.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "folio/brdf_table.h"

namespace folio {

inline constexpr double kReciprocityTailProbability = 0.0103;  ///< P(|t_5| > 4)
inline constexpr double kReciprocitySignificance = 1e-3;       ///< binomial test level
inline constexpr double kReciprocityHardLimitSigma = 8.0;      ///< any pair beyond this fails

struct EnergyCheck {
    double largest_albedo = 0;
    double largest_reflected_and_transmitted = 0;  ///< R + T (tables with transmission)
    std::vector<std::string> failures;             ///< one line per failing incidence and wavelength
    bool passed() const { return failures.empty(); }
};

struct ReciprocityCheck {
    size_t pairs = 0;           ///< (direction pair, wavelength) with a non-zero mean
    size_t beyond_4_sigma = 0;  ///< pairs with z > 4
    size_t beyond_8_sigma = 0;  ///< pairs with z > 8
    double largest_z = 0;
    double median_relative_deviation = 0;  ///< median of |f(a,b) - f(b,a)| / mean
    double p_value = 1;                    ///< binomial P(at least beyond_4_sigma | pairs, p0)
    /// sum of the signed z over the pairs / sqrt(pairs): ~ N(0, 1) under noise alone, so one side
    /// biased against the other shows even where each pair's deviation is within its noise.
    /// Judged (|pooled_z| <= 4) where the sign means something: transmission, front minus back.
    double pooled_z = 0;
    bool judge_pooled = false;
    bool passed() const {
        return beyond_8_sigma == 0 && p_value >= kReciprocitySignificance &&
               (!judge_pooled || std::fabs(pooled_z) <= 4);
    }
};

/// Every side of the table: albedo <= 1, the table's integral <= 1 and R + T <= 1, within 4 sigma.
EnergyCheck check_energy(const BrdfTable& table);
/// Reflection reciprocity of one side (a two-sided table's back: check_reciprocity(*t.back())).
ReciprocityCheck check_reciprocity(const BrdfTable& table);
/// Transmission reciprocity between the sides of a two-sided table, f_T,front(a, w) =
/// f_T,back(flip_side(w), flip_side(a)), judged as check_reciprocity from the stored facet
/// averages, their errors and the variation inside the facets; no pairs for a one-sided table.
ReciprocityCheck check_transmission_reciprocity(const BrdfTable& table);

/// P(X >= k) for X ~ Binomial(n, p), summed in log space (exact, no normal approximation).
double binomial_upper_tail(size_t k, size_t n, double p);

}  // namespace folio
