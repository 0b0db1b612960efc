#include "folio/optics/mueller.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "folio/conventions.h"

namespace folio::optics {
namespace {

TEST(Mueller, ReflectionOfSPAndUnpolarizedLight) {
    const double cos_i = std::cos(radians(60));
    const FresnelAmplitudes a = fresnel_amplitudes(cos_i, 1.0, 1.56);
    const FresnelIntensities f = fresnel_intensities(cos_i, 1.0, 1.56);
    const FresnelMueller m = reflection_mueller(a);
    EXPECT_NEAR(m.intensity(kSPolarized), f.Rs, 1e-15);
    EXPECT_NEAR(m.intensity(kPPolarized), f.Rp, 1e-15);
    EXPECT_NEAR(m.intensity(kUnpolarized), 0.5 * (f.Rs + f.Rp), 1e-15);
    const FresnelMueller t = transmission_mueller(a, f);
    EXPECT_NEAR(t.intensity(kUnpolarized) + m.intensity(kUnpolarized), 1.0, 1e-15);
    // Reflected unpolarised light is partly s-polarised: Q / I = (Rs - Rp) / (Rs + Rp).
    const Stokes r = m.apply(kUnpolarized);
    EXPECT_NEAR(r[1] / r[0], (f.Rs - f.Rp) / (f.Rs + f.Rp), 1e-14);
}

TEST(Mueller, DegreeOfPolarizationNeverExceedsOne) {
    std::mt19937_64 gen(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 2000; ++k) {
        Stokes s{1, u(gen), u(gen), u(gen)};
        const double p = std::sqrt(s[1] * s[1] + s[2] * s[2] + s[3] * s[3]);
        if (p > 1)
            for (int i = 1; i < 4; ++i)
                s[i] /= p;
        const double cos_i = std::abs(u(gen));
        const Complex n2(1.0 + 2 * std::abs(u(gen)), 0.1 * std::abs(u(gen)));
        for (const auto& [a, b] :
             {std::pair<Complex, Complex>{1.0, n2}, std::pair<Complex, Complex>{n2.real(), 1.0}}) {
            const FresnelAmplitudes amp = fresnel_amplitudes(cos_i, a, b);
            const FresnelIntensities f = fresnel_intensities(cos_i, a, b);
            for (const FresnelMueller& m : {reflection_mueller(amp), transmission_mueller(amp, f)}) {
                const Stokes o = m.apply(s);
                const double pol = std::sqrt(o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
                EXPECT_LE(pol, o[0] * (1 + 1e-12) + 1e-15);
                EXPECT_GE(o[0], -1e-15);
            }
        }
    }
}

TEST(Mueller, RotationOfTheReferenceAxis) {
    // Light linearly polarised along x, expressed about the axis y (90 deg away): Q flips.
    double c2, s2;
    rotation_double_angle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, c2, s2);
    EXPECT_NEAR(c2, -1, 1e-15);
    EXPECT_NEAR(s2, 0, 1e-15);
    const Stokes q = rotate_stokes({1, 1, 0, 0}, c2, s2);
    EXPECT_NEAR(q[1], -1, 1e-15);
    // 45 deg: linear along x becomes -U about the axis at +45 deg... and back again.
    rotation_double_angle({1, 0, 0}, normalize(Vec3{1, 1, 0}), {0, 0, 1}, c2, s2);
    const Stokes r = rotate_stokes({1, 1, 0, 0}, c2, s2);
    EXPECT_NEAR(r[1], 0, 1e-15);
    EXPECT_NEAR(std::abs(r[2]), 1, 1e-15);
    double c2b, s2b;
    rotation_double_angle(normalize(Vec3{1, 1, 0}), {1, 0, 0}, {0, 0, 1}, c2b, s2b);
    const Stokes back = rotate_stokes(r, c2b, s2b);
    EXPECT_NEAR(back[1], 1, 1e-15);
    EXPECT_NEAR(back[2], 0, 1e-15);
}

}  // namespace
}  // namespace folio::optics
