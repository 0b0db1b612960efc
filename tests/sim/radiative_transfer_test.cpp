// The radiative-transfer oracles (sim/theory/radiative_transfer.h) and the Henyey-Greenstein
// sampler, against what is known of them independently of Folio's transport.
#include "folio/theory/radiative_transfer.h"

#include "folio/theory/adding_doubling.h"
#include "folio/theory/stack_of_plates.h"

#include <cmath>
#include <cstdio>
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

// Adding-doubling against what is known without it: van de Hulst's tabulated slabs
// (index-matched), Chandrasekhar's semi-infinite medium, energy conservation, and a
// non-scattering absorbing plate with Fresnel faces (the stack of plates, s and p).
TEST(AddingDoubling, AgreesWithTheTablesAndTheClosedForms) {
    theory::SlabSpec vdh;
    vdh.tau = 2;
    vdh.albedo = 0.9;
    vdh.g = 0.75;
    const theory::SlabRT a = theory::adding_doubling_slab(vdh);
    EXPECT_NEAR(a.reflectance, 0.09739, 1e-4);
    EXPECT_NEAR(a.transmittance, 0.66096, 1e-4);

    theory::SlabSpec iso;
    iso.tau = 1;
    iso.albedo = 1;
    const theory::SlabRT b = theory::adding_doubling_slab(iso);
    EXPECT_NEAR(b.reflectance, 0.34133, 1e-4);
    EXPECT_NEAR(b.reflectance + b.transmittance, 1.0, 1e-9);

    theory::SlabSpec deep;
    deep.tau = 40;
    deep.albedo = 0.9;
    EXPECT_NEAR(theory::adding_doubling_slab(deep).reflectance,
                theory::semi_infinite_isotropic_albedo(0.9, 1.0), 2e-4);

    theory::SlabSpec plate;
    plate.tau = 0.4;  // 200 um at 0.002 /um
    plate.albedo = 0;
    plate.n_slab = 1.5;
    theory::SheetSpec sheet;
    sheet.layers = 1;
    sheet.ior = 1.5;
    sheet.thickness_um = 200;
    sheet.absorption_per_um = 0.002;
    const theory::LayerRT e = theory::stack_of_plates(sheet, Polarization::Unpolarized);
    const theory::SlabRT c = theory::adding_doubling_slab(plate);
    EXPECT_NEAR(c.reflectance, e.reflectance, 1e-9);
    EXPECT_NEAR(c.transmittance, e.transmittance, 1e-9);

    // Converged in the streams: 32 and 96 agree on a mismatched slab.
    for (double n : {1.33, 1.5}) {
        theory::SlabSpec coarse = vdh, fine = vdh;
        coarse.n_slab = fine.n_slab = n;
        fine.streams = 96;
        const theory::SlabRT x = theory::adding_doubling_slab(coarse), y = theory::adding_doubling_slab(fine);
        std::printf("n %.2f: R %.6f / %.6f, T %.6f / %.6f (32 / 96 streams)\n", n, x.reflectance,
                    y.reflectance, x.transmittance, y.transmittance);
        EXPECT_NEAR(x.reflectance, y.reflectance, 1e-4) << n;
        EXPECT_NEAR(x.transmittance, y.transmittance, 1e-4) << n;
    }

    // A conservative mismatched slab conserves energy, whatever traps its light.
    theory::SlabSpec trap = vdh;
    trap.albedo = 1;
    trap.n_slab = 1.5;
    const theory::SlabRT d = theory::adding_doubling_slab(trap);
    EXPECT_NEAR(d.reflectance + d.transmittance, 1.0, 1e-6);
    EXPECT_TRUE(std::isfinite(d.reflectance) && d.reflectance > 0.04);
}

// Inverse adding-doubling recovers the slab that made a pair (R, T), matched and mismatched,
// and says when no slab of that shape can give the pair.
TEST(AddingDoubling, InversionRecoversTheSlab) {
    for (double n : {1.0, 1.5}) {
        theory::SlabSpec truth;
        truth.tau = 2;
        truth.albedo = 0.9;
        truth.g = 0.75;
        truth.n_slab = n;
        truth.streams = 16;
        const theory::SlabRT rt = theory::adding_doubling_slab(truth);
        const theory::SlabFit fit = theory::inverse_adding_doubling(rt.reflectance, rt.transmittance, truth);
        EXPECT_TRUE(fit.converged) << n;
        EXPECT_NEAR(fit.tau, 2.0, 1e-4) << n;
        EXPECT_NEAR(fit.albedo, 0.9, 1e-5) << n;
    }
    theory::SlabSpec shape;
    shape.n_slab = 1.5;
    shape.streams = 16;
    EXPECT_FALSE(theory::inverse_adding_doubling(0.01, 0.5, shape).converged);  // below the 0.04 of the faces
    EXPECT_FALSE(theory::inverse_adding_doubling(0.6, 0.6, shape).converged);   // R + T > 1
}

}  // namespace
}  // namespace folio
