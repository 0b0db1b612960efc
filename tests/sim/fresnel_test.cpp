// Fresnel coefficients against closed-form values computed independently.
#include "folio/optics/fresnel.h"

#include <cmath>

#include <gtest/gtest.h>

#include "folio/conventions.h"

namespace folio::optics {
namespace {

TEST(Fresnel, NormalIncidenceFormula) {
    for (double n : {1.0001, 1.33, 1.56, 2.35, 4.0}) {
        const double expected = std::pow((n - 1) / (n + 1), 2);
        const FresnelIntensities f = fresnel_intensities(1.0, 1.0, n);
        EXPECT_NEAR(f.Rs, expected, 1e-15);
        EXPECT_NEAR(f.Rp, expected, 1e-15);
        EXPECT_NEAR(normal_incidence_reflectance(1.0, n), expected, 1e-15);
    }
    // From inside the denser medium the same value (reciprocity).
    EXPECT_NEAR(fresnel_intensities(1.0, 1.56, 1.0).Rs, std::pow(0.56 / 2.56, 2), 1e-15);
}

TEST(Fresnel, BrewsterAngleHasNoPReflection) {
    const double theta_b = brewster_angle(1.0, 1.56);
    EXPECT_NEAR(theta_b, std::atan(1.56), 1e-15);
    const FresnelIntensities f = fresnel_intensities(std::cos(theta_b), 1.0, 1.56);
    EXPECT_LT(f.Rp, 1e-28);
    EXPECT_GT(f.Rs, 0.1);
    // Internal Brewster angle, tan = 1 / 1.56.
    EXPECT_LT(fresnel_intensities(std::cos(std::atan(1 / 1.56)), 1.56, 1.0).Rp, 1e-28);
}

TEST(Fresnel, CriticalAngleAndTotalInternalReflection) {
    const double theta_c = critical_angle(1.56, 1.0);
    EXPECT_NEAR(std::sin(theta_c), 1 / 1.56, 1e-15);
    const FresnelAmplitudes above = fresnel_amplitudes(std::cos(theta_c + 1e-6), 1.56, 1.0);
    EXPECT_TRUE(above.total_internal_reflection);
    EXPECT_NEAR(std::abs(above.rs), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(above.rp), 1.0, 1e-12);
    const FresnelIntensities f_above = fresnel_intensities(std::cos(theta_c + 1e-6), 1.56, 1.0);
    EXPECT_EQ(f_above.Rs, 1.0);
    EXPECT_EQ(f_above.Ts, 0.0);
    EXPECT_LT(fresnel_intensities(std::cos(theta_c - 1e-3), 1.56, 1.0).Rs, 1.0);
    EXPECT_LT(snell_cos_t(std::cos(theta_c + 1e-6), 1.56, 1.0), 0.0);
}

TEST(Fresnel, EnergyConservedAtLosslessInterfaces) {
    // |r|^2 + (n2 cos_t / n1 cos_i) |t|^2 = 1, from the amplitudes alone.
    for (double n2 : {1.2, 1.56, 2.35}) {
        for (double deg = 0; deg < 90; deg += 7.5) {
            for (const auto& [a, b] :
                 {std::pair<double, double>{1.0, n2}, std::pair<double, double>{n2, 1.0}}) {
                const double cos_i = std::cos(radians(deg));
                const FresnelAmplitudes amp = fresnel_amplitudes(cos_i, a, b);
                if (amp.total_internal_reflection) continue;
                const double eta = b * amp.cos_t.real() / (a * cos_i);
                EXPECT_NEAR(std::norm(amp.rs) + eta * std::norm(amp.ts), 1.0, 1e-12) << deg;
                EXPECT_NEAR(std::norm(amp.rp) + eta * std::norm(amp.tp), 1.0, 1e-12) << deg;
            }
        }
    }
}

TEST(Fresnel, StokesRelations) {
    // Stokes (1849): r' = -r and t t' = 1 - r^2 for the reverse path through the interface.
    for (double deg = 0; deg < 39; deg += 3) {  // below the critical angle seen from the dense side
        const double n = 1.56;
        const double cos_t = std::cos(std::asin(std::sin(radians(deg)) / n));
        const FresnelAmplitudes fwd = fresnel_amplitudes(std::cos(radians(deg)), 1.0, n);
        const FresnelAmplitudes rev = fresnel_amplitudes(cos_t, n, 1.0);
        EXPECT_NEAR(std::abs(fwd.rs + rev.rs), 0.0, 1e-12);
        EXPECT_NEAR(std::abs(fwd.rp + rev.rp), 0.0, 1e-12);
        EXPECT_NEAR(std::abs(fwd.ts * rev.ts - (1.0 - fwd.rs * fwd.rs)), 0.0, 1e-12);
        EXPECT_NEAR(std::abs(fwd.tp * rev.tp - (1.0 - fwd.rp * fwd.rp)), 0.0, 1e-12);
    }
}

TEST(Fresnel, GrazingIndexMatchedAndComplexIndex) {
    const FresnelIntensities grazing = fresnel_intensities(0.0, 1.0, 1.56);
    EXPECT_EQ(grazing.Rs, 1.0);
    EXPECT_EQ(grazing.Rp, 1.0);
    for (double cos_i : {0.0, 1e-300, 0.5, 1.0}) {
        const FresnelAmplitudes m = fresnel_amplitudes(cos_i, 1.5, 1.5);
        EXPECT_EQ(std::abs(m.rs), 0.0);
        EXPECT_EQ(std::abs(m.ts), 1.0);
        const FresnelIntensities f = fresnel_intensities(cos_i, Complex(1.0, 0.0), Complex(1.56, 0.08));
        EXPECT_TRUE(std::isfinite(f.Rs) && std::isfinite(f.Rp));
        EXPECT_GE(f.Rs, 0.0);
        EXPECT_LE(f.Rs, 1.0);
    }
    // Absorbing medium at normal incidence: |(1 - (n + ik)) / (1 + n + ik)|^2.
    const Complex n2(1.5, 0.08);
    const double expected = ((0.5 * 0.5) + 0.08 * 0.08) / ((2.5 * 2.5) + 0.08 * 0.08);
    EXPECT_NEAR(fresnel_intensities(1.0, 1.0, n2).Rs, expected, 1e-15);
    // A metal-like index gives a high reflectance and no NaN at grazing.
    const FresnelIntensities metal = fresnel_intensities(1e-9, 1.0, Complex(0.2, 3.0));
    EXPECT_NEAR(metal.Rs, 1.0, 1e-6);
}

// Out of a weakly absorbing medium (ink, n = 1.5 + 1e-4 i) into a transparent one the
// coefficients must tend to the real-index ones at every angle below the critical angle (the
// transmitted wave's root is chosen by the direction of energy flow, not by the sign of a tiny
// imaginary part), and TIR must still hold beyond it.
TEST(Fresnel, OutOfAWeaklyAbsorbingMediumTendsToTheRealIndex) {
    for (const Complex n2 : {Complex(1.0), Complex(1.5), Complex(1.6), Complex(1.33)}) {
        for (double cos_i = 1.0; cos_i > 0.01; cos_i -= 0.05) {
            const FresnelIntensities lossy = fresnel_intensities(cos_i, Complex(1.5, 1e-4), n2);
            const FresnelIntensities clear = fresnel_intensities(cos_i, Complex(1.5), n2);
            EXPECT_NEAR(lossy.Rs, clear.Rs, 2e-3) << n2 << " cos " << cos_i;
            EXPECT_NEAR(lossy.Rp, clear.Rp, 2e-3) << n2 << " cos " << cos_i;
            const FresnelIntensities into = fresnel_intensities(cos_i, n2, Complex(1.5, 1e-4));
            const FresnelIntensities into_clear = fresnel_intensities(cos_i, n2, Complex(1.5));
            if (n2.real() <= 1.5 || cos_i > 0.4) {  // into the ink below the real critical angle
                EXPECT_NEAR(into.Rs, into_clear.Rs, 2e-3) << n2 << " cos " << cos_i;
            }
        }
    }
}

}  // namespace
}  // namespace folio::optics
