// The analytic lobes of the fit: sampling against their pdf (chi-square), pdf consistency,
// energy, and finite values at the stiff directions.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/lobes/fit_model.h"
#include "folio/rng.h"
#include "support/bsdf_checks.h"

namespace folio {
namespace {

LobeParams one_lobe(Lobe l, bool oren_nayar = false) {
    LobeParams p = LobeParams::of_model("lambert+ggx+retro+lafortune", {550});
    p.oren_nayar = oren_nayar;
    p.sigma = 0.4;
    p.alpha_x = 0.15;
    p.alpha_y = 0.4;
    p.alpha_r = 0.25;
    p.cx = -0.9;
    p.cy = -0.7;
    p.cz = 1.0;
    p.n = 12;
    for (int k = 0; k < kLobeCount; ++k)
        p.amplitude(static_cast<Lobe>(k)) = {static_cast<Lobe>(k) == l ? 1.0 : 0.0};
    return p;
}

struct Named {
    const char* name;
    LobeParams p;
};

std::vector<Named> cases() {
    LobeParams mix = LobeParams::of_model("lambert+ggx+retro+lafortune", {550});
    mix.kd = {0.4};
    mix.ks = {0.3};
    mix.kr = {0.1};
    mix.kl = {0.2};
    mix.alpha_x = 0.1;
    mix.alpha_y = 0.3;
    mix.alpha_r = 0.3;
    mix.n = 8;
    return {{"lambert", one_lobe(Lobe::Diffuse)},     {"oren-nayar", one_lobe(Lobe::Diffuse, true)},
            {"ggx", one_lobe(Lobe::Specular)},        {"retro", one_lobe(Lobe::Retro)},
            {"lafortune", one_lobe(Lobe::Lafortune)}, {"mixture", mix}};
}

// Each lobe's and the mixture's sampling against its pdf (support/bsdf_checks.h).
TEST(Lobes, SamplingMatchesThePdf) {
    const std::vector<Named> cs = cases();
    const int tests = static_cast<int>(cs.size()) * 4;
    for (const Named& c : cs) {
        const FitModel m(c.p);
        for (double theta : {0.0, 30.0, 60.0, 85.0}) {
            const test::Chi2Result r =
                test::bsdf_sampling_chi2(m, direction_deg(theta, 20), 100000, static_cast<uint64_t>(theta));
            EXPECT_GT(r.p_value, test::sidak(0.01, tests))
                << c.name << " at " << theta << " deg: chi2 " << r.statistic << ", " << r.dof << " dof";
        }
    }
}

// Albedo int f cos dwi <= 1 for unit amplitudes (importance-sampled estimate, 4 sigma), and the
// retro lobe has exactly GGX's albedo at its roughness.
TEST(Lobes, EnergyIsBounded) {
    for (const Named& c : cases()) {
        const FitModel m(c.p);
        for (double theta : {0.0, 45.0, 80.0, 89.0}) {
            const test::SampledAlbedo a =
                test::sampled_albedo(m, direction_deg(theta, 0), 200000, 3, static_cast<uint64_t>(theta));
            EXPECT_LE(a.mean, 1.0 + 4 * a.stderr_) << c.name << " at " << theta;
        }
    }
    LobeParams g = one_lobe(Lobe::Specular), r = one_lobe(Lobe::Retro);
    g.alpha_x = g.alpha_y = r.alpha_r = 0.3;
    const FitModel mg(g), mr(r);
    const Vec3 wi = direction_deg(50, 30);
    double sg = 0, sr = 0;
    for (int i = 0; i < 200; ++i)
        for (int j = 0; j < 400; ++j) {
            const double cz = (i + 0.5) / 200, ph = (j + 0.5) / 400 * 2 * kPi, st = std::sqrt(1 - cz * cz);
            const Vec3 wo{st * std::cos(ph), st * std::sin(ph), cz};
            sg += mg.f(wi, wo)[0] * cz;
            sr += mr.f(wi, wo)[0] * cz;
        }
    EXPECT_NEAR(sg, sr, 1e-9 * sg);
}

TEST(Lobes, FiniteAtNormalGrazingMirrorAndRetroDirections) {
    const std::vector<Vec3> dirs = {{0, 0, 1},
                                    direction_deg(89.999, 0),
                                    direction_deg(89.999, 90),
                                    direction_deg(30, 45),
                                    direction_deg(30, 225),
                                    {1e-9, 0, 1},
                                    {0, 1, 1e-12}};
    for (const Named& c : cases()) {
        const FitModel m(c.p);
        for (const Vec3& a : dirs)
            for (const Vec3& b0 : dirs)
                for (const Vec3& b : {b0, mirror_direction(a), a}) {  // any, mirror, exact retro
                    const Vec3 wi = normalize(a), wo = normalize(b);
                    const double f = m.f(wi, wo)[0];
                    EXPECT_TRUE(std::isfinite(f) && f >= 0) << c.name;
                    const double p = m.pdf(wi, wo);
                    EXPECT_TRUE(std::isfinite(p) && p >= 0) << c.name;
                    if (const std::optional<BsdfSample> s = m.sample(wo, 0.5, 0.3, 0.7)) {
                        EXPECT_TRUE(std::isfinite(s->pdf) && s->pdf > 0 && is_finite(s->wi)) << c.name;
                        EXPECT_TRUE(s->f.is_valid()) << c.name;
                    }
                }
    }
}

}  // namespace
}  // namespace folio
