#pragma once
// Chi-square goodness of fit (pbrt-v3's bsdfs_test.cpp and Mitsuba's chi2.py are the models):
// cells whose expected count is below 5 are pooled, and the p-value of the statistic is the
// regularised upper incomplete gamma function Q(dof / 2, chi2 / 2).
#include <cmath>
#include <vector>

namespace folio::test {

/// Q(a, x) = Gamma(a, x) / Gamma(a): series for x < a + 1, Lentz's continued fraction otherwise.
inline double gamma_q(double a, double x) {
    if (x <= 0) return 1.0;
    const double gln = std::lgamma(a);
    if (x < a + 1) {
        double sum = 1.0 / a, term = sum;
        for (int n = 1; n < 100000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::fabs(term) < std::fabs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::fabs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::fabs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        const double del = d * c;
        h *= del;
        if (std::fabs(del - 1) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

struct Chi2Result {
    double statistic = 0, p_value = 1;
    int dof = 0;
};

/// observed and expected counts per cell; pools sparse cells (expected < 5) into one.
inline Chi2Result chi2_test(const std::vector<double>& observed, const std::vector<double>& expected) {
    Chi2Result r;
    double pooled_obs = 0, pooled_exp = 0;
    int cells = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5) {
            pooled_obs += observed[i];
            pooled_exp += expected[i];
            continue;
        }
        r.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++cells;
    }
    if (pooled_exp > 0) {
        r.statistic += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
        ++cells;
    } else if (pooled_obs > 0) {
        r.statistic = 1e30;  // samples where the pdf says none can be
    }
    r.dof = cells - 1;
    r.p_value = r.dof > 0 ? gamma_q(0.5 * r.dof, 0.5 * r.statistic) : 1.0;
    return r;
}

/// Sidak-corrected significance for `tests` tests at overall level alpha.
inline double sidak(double alpha, int tests) {
    return 1.0 - std::pow(1.0 - alpha, 1.0 / tests);
}

}  // namespace folio::test
