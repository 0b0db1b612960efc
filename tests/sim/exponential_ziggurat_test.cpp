// The ziggurat's Exp(1) deviates (core/exponential_ziggurat.h) against the exponential law itself.
#include "folio/exponential_ziggurat.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace folio {
namespace {

// The layers close at the top: from x_1 = r the recurrence x_{k+1} = -ln(f(x_k) + v / x_k)
// reaches f = 1 at the 256th edge (x_255's layer ends where the density is 1), and the edges
// fall strictly.
TEST(ExponentialZiggurat, LayersCloseAtTheTop) {
    const ExponentialZiggurat& z = exponential_ziggurat();
    const double x255 = z.edge(255);
    EXPECT_NEAR(std::exp(-x255) + ExponentialZiggurat::kV / x255, 1.0, 1e-12);
    for (int k = 0; k < ExponentialZiggurat::kLayers; ++k)
        EXPECT_GT(z.edge(k), z.edge(k + 1)) << k;
    EXPECT_EQ(z.edge(256), 0.0);
}

// 2 10^6 deviates: the Kolmogorov-Smirnov distance to 1 - exp(-x) (the 99.9 % point is
// 1.95 / sqrt(n)), the mean and the variance within 4 sigma, and the tail beyond r (where the
// ziggurat switches to r + Exp(1)) and beyond r / 2 as often as exp(-x) says, within 4 sigma.
TEST(ExponentialZiggurat, DeviatesFollowTheExponentialLaw) {
    const ExponentialZiggurat& z = exponential_ziggurat();
    Rng rng(5, 9);
    const int n = 2000000;
    std::vector<double> x(n);
    double sum = 0, sum2 = 0;
    int beyond_r = 0, beyond_half_r = 0;
    for (int i = 0; i < n; ++i) {
        x[i] = z(rng);
        ASSERT_TRUE(std::isfinite(x[i]) && x[i] >= 0) << x[i];
        sum += x[i];
        sum2 += x[i] * x[i];
        beyond_r += x[i] > ExponentialZiggurat::kR;
        beyond_half_r += x[i] > 0.5 * ExponentialZiggurat::kR;
    }
    std::sort(x.begin(), x.end());
    double ks = 0;
    for (int i = 0; i < n; ++i) {
        const double F = 1 - std::exp(-x[i]);
        ks = std::max({ks, std::fabs(F - static_cast<double>(i) / n), std::fabs(F - (i + 1.0) / n)});
    }
    EXPECT_LT(ks, 1.95 / std::sqrt(static_cast<double>(n)));
    const double mean = sum / n, var = sum2 / n - mean * mean;
    EXPECT_NEAR(mean, 1.0, 4 * std::sqrt(1.0 / n));  // Var X = 1
    // The central fourth moment of Exp(1) is 9: Var s^2 = (9 - 1) / n.
    EXPECT_NEAR(var, 1.0, 4 * std::sqrt(8.0 / n));
    for (const auto& [count, at] : {std::pair{beyond_r, ExponentialZiggurat::kR},
                                    std::pair{beyond_half_r, 0.5 * ExponentialZiggurat::kR}}) {
        const double p = std::exp(-at);
        EXPECT_NEAR(count, n * p, 4 * std::sqrt(n * p * (1 - p)) + 1) << at;
    }
}

}  // namespace
}  // namespace folio
