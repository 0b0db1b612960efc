// The radiative-transfer oracles (sim/theory/radiative_transfer.h) and the Henyey-Greenstein
// sampler, against what is known of them independently of Folio's transport.
#include "folio/theory/radiative_transfer.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/rng.h"
#include "folio/sampling.h"

namespace folio {
namespace {

// The phase function integrates to 1 over the sphere and its mean cosine is g.
TEST(HenyeyGreenstein, PhaseFunctionIsNormalisedWithMeanCosineG) {
    for (double g : {-0.95, -0.5, 0.0, 1e-9, 0.3, 0.75, 0.9, 0.99}) {
        double norm = 0, mean = 0;
        const int n = 4000000;  // midpoint rule: error ~ (2/n)^2 p'' at the g = 0.99 peak
        for (int i = 0; i < n; ++i) {
            const double mu = -1 + 2 * (i + 0.5) / n;
            const double p = henyey_greenstein_pdf(g, mu) * 2 * kPi * 2.0 / n;
            norm += p;
            mean += p * mu;
        }
        EXPECT_NEAR(norm, 1.0, 2e-4) << g;
        EXPECT_NEAR(mean, g, 2e-4) << g;
    }
}

// Sampled cosines follow the phase function: the histogram over 40 bins of mu against the
// integral of the pdf over each bin (chi-square, 39 degrees of freedom: 99.9 % below 72), the
// mean cosine g within 4 sigma, for g near 0, 1 and -1 where the formulas are delicate.
TEST(HenyeyGreenstein, SamplesFollowThePhaseFunction) {
    for (double g : {-0.999, -0.6, -1e-7, 0.0, 1e-7, 0.2, 0.49, 0.5, 0.85, 0.999}) {
        Rng rng(11, 3);
        const int bins = 40, n = 400000;
        std::vector<double> count(bins, 0);
        double sum = 0, sum2 = 0;
        for (int i = 0; i < n; ++i) {
            const double mu = sample_henyey_greenstein_cos(g, rng.uniform());
            ASSERT_TRUE(mu >= -1 && mu <= 1) << g;
            sum += mu;
            sum2 += mu * mu;
            ++count[std::min(bins - 1, static_cast<int>((mu + 1) / 2 * bins))];
        }
        // Bin probabilities from the closed-form CDF of HG in mu (integrated pdf, midpoint-free):
        //   F(mu) = (1 - g^2) / (2 g) ((1 + g^2 - 2 g mu)^(-1/2) - (1 + g)^(-1)), g != 0.
        const auto cdf = [&](double mu) {
            if (std::abs(g) < 1e-6) return (mu + 1) / 2;
            return (1 - g * g) / (2 * g) * (1 / std::sqrt(1 + g * g - 2 * g * mu) - 1 / (1 + g));
        };
        double chi2 = 0;
        int used = 0;
        for (int b = 0; b < bins; ++b) {
            const double expected = n * (cdf(-1 + 2.0 * (b + 1) / bins) - cdf(-1 + 2.0 * b / bins));
            if (expected < 5) continue;  // the far tail of g = +-0.999
            chi2 += (count[b] - expected) * (count[b] - expected) / expected;
            ++used;
        }
        EXPECT_LT(chi2, used + 4.0 * std::sqrt(2.0 * used)) << g << " over " << used << " bins";
        const double mean = sum / n, sigma = std::sqrt((sum2 / n - mean * mean) / n);
        EXPECT_LE(std::abs(mean - g), 4 * sigma + 1e-9) << g;
    }
}

// Chandrasekhar's H function: its zeroth moment is exactly (2 / w)(1 - sqrt(1 - w)); for
// conservative scattering its first moment is 2 / sqrt(3) and H(1) = 2.9078 (Chandrasekhar
// 1960, ch. V, and his table of H for w = 1).
TEST(RadiativeTransferTheory, ChandrasekharH) {
    for (double w : {0.2, 0.5, 0.9, 0.99}) {
        const theory::ChandrasekharH h(w);
        double moment = 0;
        const int n = 20000;
        for (int i = 0; i < n; ++i)
            moment += h((i + 0.5) / n) / n;
        EXPECT_NEAR(moment, 2 / w * (1 - std::sqrt(1 - w)), 1e-5) << w;
    }
    const theory::ChandrasekharH conservative(1.0);
    EXPECT_NEAR(conservative(1.0), 2.9078, 2e-3);
    double first = 0;
    for (int i = 0; i < 20000; ++i)
        first += conservative((i + 0.5) / 20000) * (i + 0.5) / 20000 / 20000;
    EXPECT_NEAR(first, 2 / std::sqrt(3.0), 2e-3);
    EXPECT_NEAR(theory::ChandrasekharH(0.5)(0.0), 1.0, 1e-12);  // H(0) = 1
    // The plane albedo of a conservative medium is 1, of a black one 0.
    EXPECT_NEAR(theory::semi_infinite_isotropic_albedo(1.0, 0.7), 1.0, 1e-12);
    EXPECT_NEAR(theory::semi_infinite_isotropic_albedo(1e-9, 0.7), 0.0, 1e-6);
}

// Single scattering: small optical depth is tau w times the backward (forward) share of the
// phase function to first order; isotropic w = 1 at small tau reflects and transmits alike.
TEST(RadiativeTransferTheory, SingleScatteringLimits) {
    const double tau = 1e-6;
    for (double g : {0.0, 0.5, 0.9}) {
        const theory::SingleScattering s = theory::single_scattering_slab(tau, 1.0, g);
        // Backward share of HG: int_{-1}^0 2 pi p d mu = (1 - g) / (2 g) ((1 + g) / sqrt(1 + g^2) - 1)
        const double back = g == 0 ? 0.5 : (1 - g) / (2 * g) * ((1 + g) / std::sqrt(1 + g * g) - 1);
        EXPECT_NEAR(s.reflectance / tau, back, 1e-4) << g;
        EXPECT_NEAR(s.transmittance / tau, 1 - back, 1e-4) << g;
        EXPECT_TRUE(std::isfinite(s.reflectance) && std::isfinite(s.transmittance));
    }
    EXPECT_EQ(theory::single_scattering_slab(0.0, 0.9, 0.5).reflectance, 0.0);
    EXPECT_EQ(theory::similar_isotropic_albedo(0.9, 0.0), 0.9);
    EXPECT_NEAR(theory::similar_isotropic_albedo(0.989010989, 0.9), 0.9, 1e-8);
}

}  // namespace
}  // namespace folio
