#pragma once
// Numerically stable running mean and variance, and the standard error Folio reports with every
// Monte Carlo estimate.
//
// Welford (1962): after the n-th sample x,
//   delta = x - mean,  mean += delta / n,  m2 += delta (x - mean)
// keeps m2 = sum (x_i - mean)^2 without the cancellation of sum_sq / n - mean^2, which loses
// every digit once the spread is below sqrt(machine epsilon) of the mean.
// Chan, Golub & LeVeque (1979) merge two sets A, B of sizes na, nb:
//   n = na + nb,  delta = mean_B - mean_A,
//   mean = mean_A + delta nb / n,  m2 = m2_A + m2_B + delta^2 na nb / n.
// Tallies in which most samples are zero (a facet of the dome that few rays reach) keep the
// non-zero samples only and complete the set with zeros when asked (with_zeros), which is the
// same merge with a set of mean 0 and m2 0.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace folio {

struct RunningStats {
    int64_t n = 0;
    double mean = 0, m2 = 0;

    void add(double x) {
        ++n;
        const double delta = x - mean;
        mean += delta / static_cast<double>(n);
        m2 += delta * (x - mean);
    }
    void merge(const RunningStats& o) {
        if (o.n == 0) return;
        if (n == 0) {
            *this = o;
            return;
        }
        const double na = static_cast<double>(n), nb = static_cast<double>(o.n), nt = na + nb;
        const double delta = o.mean - mean;
        mean += delta * (nb / nt);
        m2 += o.m2 + delta * delta * (na * nb / nt);
        n += o.n;
    }
    /// The same statistics with samples of value 0 added until there are `total` samples.
    RunningStats with_zeros(int64_t total) const {
        RunningStats zeros;
        zeros.n = std::max<int64_t>(0, total - n);
        RunningStats all = *this;
        all.merge(zeros);
        return all;
    }
    double sum() const { return mean * static_cast<double>(n); }
    /// Sample variance m2 / (n - 1); 0 below two samples.
    double variance() const { return n > 1 ? std::max(0.0, m2) / static_cast<double>(n - 1) : 0.0; }
};

/// A mean and its standard error. `stderr_` is never 0 or negative for a Monte Carlo estimate:
/// where the samples showed no variation at all (fewer than two samples, or every sample
/// equal -- an event never seen), the sample standard error says nothing, and `stderr_` is the
/// exact one-sided 95 % bound on the probability of an outcome not seen in the m trials that
/// could have shown it, 1 - 0.05^(1/m) (about 3/m, the "rule of three"), in units of the
/// energy one trial carries; `bounded` says so.
struct Estimate {
    double mean = 0, stderr_ = 0;
    bool bounded = false;  ///< stderr_ is the rule-of-three bound, not a sample standard error
};

/// 1 - 0.05^(1/m): with probability 0.95 an outcome of probability above this shows up in m trials.
inline double unseen_outcome_bound(int64_t trials) {
    if (trials <= 0) return 1.0;
    return -std::expm1(std::log(0.05) / static_cast<double>(trials));
}

/// The estimate of the mean over `total` samples of which `stats` holds the non-zero ones;
/// `trials` is the number of samples that could have shown any outcome (all of them, or the
/// rays that carried this wavelength).
inline Estimate estimate(const RunningStats& stats, int64_t total, int64_t trials) {
    Estimate e;
    if (total <= 0) {
        e.stderr_ = 1.0;
        e.bounded = true;
        return e;
    }
    const RunningStats all = stats.with_zeros(total);
    e.mean = all.mean;
    const double var = all.variance();
    if (all.n > 1 && var > 0) {
        e.stderr_ = std::sqrt(var / static_cast<double>(all.n));
    } else {
        e.stderr_ = unseen_outcome_bound(trials);
        e.bounded = true;
    }
    return e;
}

}  // namespace folio
