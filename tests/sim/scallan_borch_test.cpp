// Scallan-Borch theory: Eq. 1-6, the closed form of Eq. 4 and the stack of plates.
#include "folio/theory/scallan_borch.h"

#include <cmath>

#include <gtest/gtest.h>

#include "folio/theory/stack_of_plates.h"

namespace folio::theory {
namespace {

TEST(ScallanBorch, SingleLayerIsTheSummedGeometricSeries) {
    const double r = 0.048, f = 0.98;
    // Sum the bounces explicitly: R = r + (1-r)^2 f^2 r sum (r f)^(2k), T = (1-r)^2 f sum (r f)^(2k).
    double R = r, T = 0, term_r = (1 - r) * (1 - r) * f * f * r, term_t = (1 - r) * (1 - r) * f;
    for (int k = 0; k < 200; ++k) {
        R += term_r;
        T += term_t;
        term_r *= r * r * f * f;
        term_t *= r * r * f * f;
    }
    const LayerRT l = single_layer(r, f);
    EXPECT_NEAR(l.reflectance, R, 1e-15);
    EXPECT_NEAR(l.transmittance, T, 1e-15);
    EXPECT_NEAR(l.absorptance, 1 - R - T, 1e-15);
}

TEST(ScallanBorch, ClosedFormMatchesRecursion) {
    for (double r : {0.01, 0.048, 0.2, 0.6}) {
        for (double f : {1.0, 0.999999, 0.99, 0.8, 0.1}) {
            const LayerRT l = single_layer(r, f);
            for (int64_t n : {0, 1, 2, 3, 10, 50, 200}) {
                const LayerRT a = stack_recursive(l, n), b = stack_closed_form(l, n);
                EXPECT_NEAR(a.reflectance, b.reflectance, 1e-12) << "r " << r << " f " << f << " n " << n;
                EXPECT_NEAR(a.transmittance, b.transmittance, 1e-12) << "r " << r << " f " << f << " n " << n;
                EXPECT_NEAR(b.reflectance + b.transmittance + b.absorptance, 1.0, 1e-12);
            }
        }
    }
}

TEST(ScallanBorch, LosslessStackIsExactAtAMillionLayers) {
    const double r = 0.048;
    const LayerRT l = single_layer(r, 1.0);
    for (int64_t n : {1, 10, 1000, 1000000}) {
        const double N = static_cast<double>(n);
        const LayerRT s = stack_closed_form(l, n);
        EXPECT_NEAR(s.reflectance, 2 * N * r / (1 + (2 * N - 1) * r), 1e-15);
        EXPECT_NEAR(s.transmittance / ((1 - r) / (1 + (2 * N - 1) * r)), 1.0, 1e-12);
        EXPECT_EQ(s.absorptance, 0.0);
    }
}

TEST(ScallanBorch, WeakAbsorptionAtAMillionLayersHasNoCancellation) {
    // f = 1 - 1e-9: the recursion in long double, fed the layer computed in long double, is the
    // reference (a double R1, T1 pair would carry the layer's absorptance to 7 digits only).
    const double r = 0.048, one_minus_f = 1e-9;
    const LayerRT l = single_layer(r, 1 - one_minus_f, one_minus_f);
    const int64_t n = 1000000;
    long double R = 0, T = 1;
    const long double rl = r, fl = 1.0L - 1e-9L, d1 = 1 - rl * rl * fl * fl;
    const long double R1 = rl + rl * (1 - rl) * (1 - rl) * fl * fl / d1, T1 = (1 - rl) * (1 - rl) * fl / d1;
    for (int64_t i = 0; i < n; ++i) {
        const long double d = 1 - R1 * R;
        const long double nr = R1 + R * T1 * T1 / d;
        T = T * T1 / d;
        R = nr;
    }
    const LayerRT s = stack_closed_form(l, n);
    EXPECT_NEAR(s.reflectance, static_cast<double>(R), 1e-9);
    EXPECT_NEAR(s.transmittance / static_cast<double>(T), 1.0, 1e-7);
    EXPECT_NEAR(s.reflectance + s.transmittance + s.absorptance, 1.0, 1e-13);
    EXPECT_TRUE(std::isfinite(s.absorptance) && s.absorptance > 0);
    // And far beyond: R_n tends to R_inf, T_n underflows gracefully.
    const LayerRT far = stack_closed_form(l, int64_t(1) << 60);
    EXPECT_NEAR(far.reflectance, stack_r_infinity(l), 1e-12);
    EXPECT_GE(far.transmittance, 0.0);
}

TEST(ScallanBorch, IndexMatchedLayersDoNotReflect) {
    const LayerRT l = single_layer(0.0, 0.9);
    const LayerRT s = stack_closed_form(l, 20);
    EXPECT_EQ(s.reflectance, 0.0);
    EXPECT_NEAR(s.transmittance, std::pow(0.9, 20), 1e-15);
}

TEST(ScallanBorch, LayerCountFromBasisWeight) {
    // Eq. 3: 60 g/m^2 of cell wall of specific volume 0.65 cm^3/g in 5 um layers: 7.8 layers.
    EXPECT_NEAR(layer_count_from_basis_weight(60, 0.65, 5), 7.8, 1e-12);
}

TEST(ScallanBorch, PoissonFormationIsEq6) {
    const LayerRT l = single_layer(0.048, 0.98);
    const double n = 4.5;
    double expected = 0, term = std::exp(-n);
    for (int k = 1; k < 80; ++k) {
        term *= n / k;
        expected += term * stack_recursive(l, k).reflectance;
    }
    EXPECT_NEAR(poisson_formation_reflectance(l, n), expected, 1e-14);
    EXPECT_EQ(poisson_formation_reflectance(l, 0.0), 0.0);
    // Formation lowers reflectance below the uniform sheet (R_n is concave in n).
    EXPECT_LT(poisson_formation_reflectance(l, 10.0), stack_closed_form(l, 10).reflectance);
    // Large means do not overflow.
    EXPECT_TRUE(std::isfinite(poisson_formation_reflectance(l, 5000.0)));
}

TEST(StackOfPlates, PolarizationsAndTheAveragedShortcut) {
    SheetSpec sheet;
    sheet.layers = 10;
    sheet.absorption_per_um = 0.002;
    sheet.theta_deg = 60;
    const LayerRT s = stack_of_plates(sheet, Polarization::S), p = stack_of_plates(sheet, Polarization::P);
    const LayerRT u = stack_of_plates(sheet, Polarization::Unpolarized);
    EXPECT_NEAR(u.reflectance, 0.5 * (s.reflectance + p.reflectance), 1e-15);
    EXPECT_GT(s.reflectance, p.reflectance);
    // The example sheet of docs/model-file.md: 10 layers at 60 deg, unpolarised.
    EXPECT_NEAR(u.reflectance, 0.3926, 5e-5);
    EXPECT_NEAR(u.transmittance, 0.4989, 5e-5);
    // One averaged Fresnel coefficient gives a different answer.
    EXPECT_GT(std::abs(stack_of_plates_averaged_fresnel(sheet).reflectance - u.reflectance), 0.02);
    // At Brewster's angle p light passes every interface.
    sheet.theta_deg = 57.33908;  // atan(1.56)
    EXPECT_LT(stack_of_plates(sheet, Polarization::P).reflectance, 1e-10);
}

}  // namespace
}  // namespace folio::theory
