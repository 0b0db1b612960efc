// The analytic lobes of the fit: sampling against their pdf (chi-square), pdf consistency,
// energy, and finite values at the stiff directions.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/lobes/fit_model.h"
#include "folio/rng.h"
#include "support/chi2.h"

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

// pbrt-v3 bsdfs_test.cpp style: a (cos theta, phi) histogram of 100k samples against the pdf
// integrated over each cell (8 x 8 midpoints per cell).
TEST(Lobes, SamplingMatchesThePdf) {
    const int n_theta = 12, n_phi = 24, samples = 100000;
    const std::vector<Named> cs = cases();
    const int tests = static_cast<int>(cs.size()) * 4;
    for (const Named& c : cs) {
        const FitModel m(c.p);
        for (double theta : {0.0, 30.0, 60.0, 85.0}) {
            const Vec3 wi = direction_deg(theta, 20);
            std::vector<double> observed(static_cast<size_t>(n_theta * n_phi), 0),
                expected(observed.size(), 0);
            Rng rng(7, static_cast<uint64_t>(theta));
            for (int s = 0; s < samples; ++s) {
                BxdfSample out;
                if (!m.sample_f(wi, rng.uniform(), rng.uniform(), rng.uniform(), out)) continue;
                ASSERT_NEAR(m.pdf(wi, out.wo), out.pdf, 1e-9 * out.pdf) << c.name;
                const int it = std::min(n_theta - 1, static_cast<int>((1 - out.wo.z) * n_theta));
                const int ip = std::min(n_phi - 1, static_cast<int>(phi_of(out.wo) / (2 * kPi) * n_phi));
                observed[static_cast<size_t>(it * n_phi + ip)] += 1;
            }
            for (int it = 0; it < n_theta; ++it)
                for (int ip = 0; ip < n_phi; ++ip) {
                    double sum = 0;
                    for (int a = 0; a < 8; ++a)
                        for (int b = 0; b < 8; ++b) {
                            const double cz = 1 - (it + (a + 0.5) / 8) / n_theta;
                            const double ph = (ip + (b + 0.5) / 8) / n_phi * 2 * kPi;
                            const double st = std::sqrt(std::max(0.0, 1 - cz * cz));
                            sum += m.pdf(wi, {st * std::cos(ph), st * std::sin(ph), cz});
                        }
                    expected[static_cast<size_t>(it * n_phi + ip)] =
                        sum / 64 * (1.0 / n_theta) * (2 * kPi / n_phi) * samples;
                }
            const test::Chi2Result r = test::chi2_test(observed, expected);
            EXPECT_GT(r.p_value, test::sidak(0.01, tests))
                << c.name << " at " << theta << " deg: chi2 " << r.statistic << ", " << r.dof << " dof";
        }
    }
}

// Albedo int f cos dwo <= 1 for unit amplitudes (importance-sampled estimate, 4 sigma), and the
// retro lobe has exactly GGX's albedo at its roughness.
TEST(Lobes, EnergyIsBounded) {
    for (const Named& c : cases()) {
        const FitModel m(c.p);
        for (double theta : {0.0, 45.0, 80.0, 89.0}) {
            const Vec3 wi = direction_deg(theta, 0);
            Rng rng(3, static_cast<uint64_t>(theta));
            double s = 0, s2 = 0;
            const int n = 200000;
            for (int i = 0; i < n; ++i) {
                BxdfSample out;
                double w = 0;
                if (m.sample_f(wi, rng.uniform(), rng.uniform(), rng.uniform(), out))
                    w = out.f[0] * out.wo.z / out.pdf;
                s += w;
                s2 += w * w;
            }
            const double mean = s / n, err = std::sqrt(std::max(0.0, s2 / n - mean * mean) / n);
            EXPECT_LE(mean, 1.0 + 4 * err) << c.name << " at " << theta;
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
            double f[1];
            mg.f(wi, wo, f);
            sg += f[0] * cz;
            mr.f(wi, wo, f);
            sr += f[0] * cz;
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
                    double f[1];
                    m.f(wi, wo, f);
                    EXPECT_TRUE(std::isfinite(f[0]) && f[0] >= 0) << c.name;
                    const double p = m.pdf(wi, wo);
                    EXPECT_TRUE(std::isfinite(p) && p >= 0) << c.name;
                    BxdfSample s;
                    if (m.sample_f(wi, 0.5, 0.3, 0.7, s)) {
                        EXPECT_TRUE(std::isfinite(s.pdf) && is_finite(s.wo)) << c.name;
                    }
                }
    }
}

}  // namespace
}  // namespace folio
