// The one BSDF interface (bsdf.h): the coverage blend, the cosine-sampled reference and a table
// presented as a Bsdf, each against the BSDFs they are made of and against quadrature.
#include <cmath>
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "folio/blend_bsdf.h"
#include "folio/conventions.h"
#include "folio/lobes/ggx.h"
#include "folio/rng.h"
#include "folio/table_bsdf.h"
#include "support/analytic_table.h"
#include "support/bsdf_checks.h"

namespace folio {
namespace {

// Integral of f(wi, wo) cos(wi) over the upper hemisphere by the midpoint rule in (cos, phi).
double quadrature_albedo(const Bsdf& b, const Vec3& wo) {
    const int nc = 400, np = 800;
    double sum = 0;
    for (int i = 0; i < nc; ++i)
        for (int j = 0; j < np; ++j) {
            const double cz = (i + 0.5) / nc, ph = (j + 0.5) / np * 2 * kPi, st = std::sqrt(1 - cz * cz);
            sum += b.f({st * std::cos(ph), st * std::sin(ph), cz}, wo)[0] * cz;
        }
    return sum * (1.0 / nc) * (2 * kPi / np);
}

TEST(BlendBsdf, IsTheWeightedSumOfItsParts) {
    const LambertLobe paper({0.8});
    const GgxLobe ink(0.15, 0.3, {0.6});
    const Vec3 wi = direction_deg(35, 20), wo = direction_deg(50, 230);
    for (double c : {0.0, 0.3, 1.0}) {
        const BlendBsdf b(paper, ink, c);
        const double expected = (1 - c) * paper.f(wi, wo)[0] + c * ink.f(wi, wo)[0];
        EXPECT_NEAR(b.f(wi, wo)[0], expected, 1e-15 * expected) << c;
        const double expected_pdf = (1 - c) * paper.pdf(wi, wo) + c * ink.pdf(wi, wo);
        EXPECT_NEAR(b.pdf(wi, wo), expected_pdf, 1e-15 * expected_pdf) << c;
        const BsdfEval e = b.eval(wi, wo);
        EXPECT_EQ(e.f[0], b.f(wi, wo)[0]);
        EXPECT_EQ(e.pdf, b.pdf(wi, wo));
    }
    // Weights outside [0, 1] clamp; a NaN weight is no ink.
    EXPECT_EQ(BlendBsdf(paper, ink, 7.0).f(wi, wo)[0], ink.f(wi, wo)[0]);
    EXPECT_EQ(BlendBsdf(paper, ink, std::nan("")).f(wi, wo)[0], paper.f(wi, wo)[0]);
}

TEST(BlendBsdf, SamplingMatchesItsPdfAndIsUnbiased) {
    const LambertLobe paper({0.8});
    const GgxLobe ink(0.15, 0.3, {0.6});
    const int tests = 3 * 3;
    for (double c : {0.1, 0.5, 0.9}) {
        const BlendBsdf b(paper, ink, c);
        for (double theta : {0.0, 40.0, 75.0}) {
            const Vec3 wo = direction_deg(theta, 30);
            const test::Chi2Result r =
                test::bsdf_sampling_chi2(b, wo, 100000, static_cast<uint64_t>(100 * c + theta));
            EXPECT_GT(r.p_value, test::sidak(0.01, tests)) << "c " << c << ", theta " << theta;
            // E[f cos / pdf] over the blend's samples = the albedo by quadrature.
            const test::SampledAlbedo a =
                test::sampled_albedo(b, wo, 100000, 11, static_cast<uint64_t>(theta));
            const double albedo = quadrature_albedo(b, wo);
            EXPECT_NEAR(a.mean, albedo, 4 * a.stderr_ + 1e-3 * albedo) << "c " << c << ", theta " << theta;
        }
    }
}

TEST(CosineSampledBsdf, DrawsTheCosineAndKeepsF) {
    const GgxLobe ggx(0.2, 0.2, {0.5});
    const CosineSampledBsdf b(ggx);
    const Vec3 wo = direction_deg(30, 0);
    const test::Chi2Result r = test::bsdf_sampling_chi2(b, wo, 50000, 3);
    EXPECT_GT(r.p_value, 0.01);
    const Vec3 wi = direction_deg(30, 180);
    EXPECT_EQ(b.f(wi, wo)[0], ggx.f(wi, wo)[0]);
    EXPECT_NEAR(b.pdf(wi, wo), std::cos(radians(30)) / kPi, 1e-15);
    EXPECT_EQ(b.pdf(Vec3{0, 0, -1}, wo), 0.0);
    EXPECT_FALSE(b.sample(Vec3{0, 0, -1}, 0.5, 0.5, 0.5));
}

// A table seen through TableBsdf: the viewer is the table's incidence (reciprocity), and the
// sample record is the table's own f and density at the drawn direction.
TEST(TableBsdf, LooksTheViewerUpAsTheIncidence) {
    const auto table = std::make_shared<const BrdfTable>(
        test::capture_analytic(test::AnalyticBrdf{}, {0, 30, 60, 80}, {0}, 40000, 5));
    const TableBsdf b(table);
    const Vec3 wi = direction_deg(20, 10), wo = direction_deg(45, 200);
    EXPECT_EQ(b.f(wi, wo)[0], table->f(wo, wi)[0]);
    EXPECT_EQ(b.pdf(wi, wo), table->exit_pdf(wo, wi));
    const BsdfEval e = b.eval(wi, wo);
    EXPECT_EQ(e.f[0], table->f(wo, wi)[0]);
    EXPECT_EQ(e.pdf, table->exit_pdf(wo, wi));
    Rng rng(2, 3);
    int drawn = 0;
    for (int i = 0; i < 2000; ++i) {
        const double uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const std::optional<BsdfSample> s = b.sample(wo, uc, u1, u2);
        if (!s) continue;
        ++drawn;
        ASSERT_EQ(b.pdf(s->wi, wo), s->pdf);
        ASSERT_EQ(b.f(s->wi, wo)[0], s->f[0]);
        ASSERT_FALSE(s->delta || s->transmission);
    }
    EXPECT_GT(drawn, 1900);
}

// A table with a transmission dome transmits: light from below reads the transmission at
// (wo, wi), sampling draws transmission with the table's transmitted share, and the whole
// sphere's chi-square, the pdf of each sample and the sampled R + T all hold.
TEST(TableBsdf, TransmitsAndSamplesBothSides) {
    const TableData d = test::capture_translucent(0.5, 0.3, -1, {0, 20, 40, 60, 80}, 100000, 7);
    const auto table = std::make_shared<const BrdfTable>(d);
    const TableBsdf b(table);
    ASSERT_TRUE(b.transmits());
    const Vec3 below = -direction_deg(35, 10), wo = direction_deg(40, 200);
    EXPECT_EQ(b.f(below, wo)[0], table->f_transmission(wo, below)[0]);
    EXPECT_NEAR(b.f(below, wo)[0], 0.3 * kInvPi, 0.06 * 0.3 * kInvPi);
    EXPECT_NEAR(table->transmitted_share(wo), 0.3 / 0.8, 0.01);
    const double alpha = test::sidak(0.01, 3);
    for (double theta : {0.0, 40.0, 80.0}) {
        const Vec3 v = direction_deg(theta, 30);
        const test::Chi2Result r = test::bsdf_sampling_chi2(b, v, 100000, static_cast<uint64_t>(theta) + 1);
        EXPECT_GT(r.p_value, alpha) << "theta " << theta;
        const test::SampledAlbedo a = test::sampled_albedo(b, v, 100000, 13, static_cast<uint64_t>(theta));
        const TableIncidence& inc = d.incidences[static_cast<size_t>(theta / 20)];
        EXPECT_NEAR(a.mean, inc.albedo[0] + inc.transmittance[0], 4 * a.stderr_ + 2e-3) << "theta " << theta;
    }
    Rng rng(4, 5);
    int transmitted = 0, drawn = 0;
    for (int i = 0; i < 4000; ++i) {
        const double uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const std::optional<BsdfSample> s = b.sample(wo, uc, u1, u2);
        if (!s) continue;
        ++drawn;
        ASSERT_EQ(b.pdf(s->wi, wo), s->pdf);
        ASSERT_EQ(s->transmission, s->wi.z < 0);
        transmitted += s->transmission;
    }
    EXPECT_NEAR(static_cast<double>(transmitted) / drawn, table->transmitted_share(wo), 0.03);
    // A table without transmission stays opaque.
    const TableBsdf opaque(std::make_shared<const BrdfTable>(
        test::capture_analytic(test::AnalyticBrdf{}, {0, 30, 60, 80}, {0}, 20000, 5)));
    EXPECT_FALSE(opaque.transmits());
    EXPECT_EQ(opaque.f(below, wo)[0], 0.0);
    EXPECT_EQ(opaque.pdf(below, wo), 0.0);
}

}  // namespace
}  // namespace folio
