// Honest standard errors and unbiased estimates under each way of drawing rays
// (capture.sampling): the same sheet traced with many ray seeds (SimOptions::ray_seed), the
// spread of its estimates against the standard errors it reported, and their mean against the
// stack of plates (Stokes & Scallan-Borch).
//
// The spread of n runs is known to a relative 1 / sqrt(2 (n - 1)), the root mean square of the
// reported errors to its own (small) relative error; the ratio must lie within 4 of their
// combined standard deviations of 1.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "folio/theory/stack_of_plates.h"
#include "support/models.h"

namespace folio {
namespace {

struct Spread {
    double mean = 0, spread = 0, rms_reported = 0;
    double rel_error_of_rms = 0;  ///< of rms_reported, from its runs' scatter
};

// n runs of the 10-layer stack at 45 degrees, unpolarised (traced as s and p), R.
Spread repeat(const std::string& sampling, int n, int64_t rays) {
    test::LayersModel m;
    m.theta_deg = {45};
    Json j = test::layers_json(m);
    j["capture"] = {{"sampling", sampling}};
    const ModelSpec model = test::model_from(j);
    std::vector<double> r, v;
    for (int i = 0; i < n; ++i) {
        SimOptions o;
        o.rays = rays;
        o.seed = 7;
        o.ray_seed = 1000 + i;
        o.threads = 2;
        const Report rep = simulate(model, o);
        EXPECT_EQ(rep.incidences[0].mode, PolarizationMode::ScalarSP);
        r.push_back(rep.incidences[0].reflectance[0].mean);
        v.push_back(std::pow(rep.incidences[0].reflectance[0].stderr_, 2));
    }
    Spread s;
    double mv = 0;
    for (int i = 0; i < n; ++i) {
        s.mean += r[static_cast<size_t>(i)] / n;
        mv += v[static_cast<size_t>(i)] / n;
    }
    double ss = 0, sv = 0;
    for (int i = 0; i < n; ++i) {
        ss += std::pow(r[static_cast<size_t>(i)] - s.mean, 2);
        sv += std::pow(v[static_cast<size_t>(i)] - mv, 2);
    }
    s.spread = std::sqrt(ss / (n - 1));
    s.rms_reported = std::sqrt(mv);
    // sd(mean of v) / mean of v, halved for the square root.
    s.rel_error_of_rms = 0.5 * std::sqrt(sv / (n - 1) / n) / mv;
    return s;
}

void expect_honest_and_unbiased(const Spread& s, int n, const char* what) {
    test::LayersModel m;
    theory::SheetSpec sheet;
    sheet.layers = m.layers;
    sheet.ior = m.ior;
    sheet.thickness_um = m.thickness_um;
    sheet.absorption_per_um = m.absorption_per_um;
    sheet.theta_deg = 45;
    const double expected = theory::stack_of_plates(sheet, Polarization::Unpolarized).reflectance;
    const double tolerance = 4 * std::hypot(1 / std::sqrt(2.0 * (n - 1)), s.rel_error_of_rms);
    EXPECT_NEAR(s.spread / s.rms_reported, 1.0, tolerance)
        << what << ": spread " << s.spread << " over " << n << " ray seeds, reported " << s.rms_reported;
    EXPECT_TRUE(test::within(s.mean, expected, s.spread / std::sqrt(n), 1e-4))
        << what << ": mean R " << s.mean << " +- " << s.spread / std::sqrt(n) << " vs " << expected;
}

// Plain Monte Carlo alternates s and p, so every result is the mean of two equal halves: the
// spread of single rays would overstate its error by the difference of R_s (0.649) and R_p
// (0.167) -- 0.717e-2 reported against a spread of 0.607e-2 at 4096 rays (ratio 0.85) before
// s and p were paired into batches.
TEST(ValidationSampling, RandomRaysTracedAsSAndPReportTheirSpread) {
    const int n = 400;
    expect_honest_and_unbiased(repeat("random", n, 1024), n, "random");
}

// Quasi-random first draws: rays of a batch of 512 are not independent; the batches are.
TEST(ValidationSampling, SobolRaysReportTheSpreadBetweenTheirBatches) {
    const int n = 300;
    expect_honest_and_unbiased(repeat("sobol", n, 4096), n, "sobol");
}

}  // namespace
}  // namespace folio
