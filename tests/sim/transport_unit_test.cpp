// Transport on small problems: determinism, energy bookkeeping, stiff and extreme cases, and
// what the transport leaves out never changing an answer beyond its error bar.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/optics/fresnel.h"
#include "folio/theory/stack_of_plates.h"
#include "support/models.h"

namespace folio {
namespace {

using test::LayersModel;

theory::SheetSpec sheet_of(const LayersModel& m, double theta) {
    theory::SheetSpec s;
    s.layers = m.layers;
    s.ior = m.ior;
    s.thickness_um = m.thickness_um;
    s.absorption_per_um = m.absorption_per_um;
    s.theta_deg = theta;
    return s;
}

void expect_all_finite(const Report& r) {
    for (const IncidenceResult& inc : r.incidences) {
        for (size_t l = 0; l < inc.reflectance.size(); ++l) {
            for (const Estimate& e :
                 {inc.reflectance[l], inc.transmittance[l], inc.absorptance[l], inc.lost[l]}) {
                EXPECT_TRUE(std::isfinite(e.mean) && std::isfinite(e.stderr_));
            }
        }
    }
}

TEST(Transport, SameSeedSameEstimatesWhateverTheThreadCount) {
    LayersModel m;
    m.theta_deg = {0, 45};
    const Json j = test::layers_json(m);
    const Report one = test::run(j, 9000, 3, 1), two = test::run(j, 9000, 3, 2),
                 three = test::run(j, 9000, 3, 3);
    for (size_t i = 0; i < one.incidences.size(); ++i) {
        EXPECT_EQ(one.incidences[i].reflectance[0].mean, two.incidences[i].reflectance[0].mean);
        EXPECT_EQ(one.incidences[i].reflectance[0].mean, three.incidences[i].reflectance[0].mean);
        EXPECT_EQ(one.incidences[i].transmittance[0].mean, two.incidences[i].transmittance[0].mean);
        EXPECT_EQ(one.incidences[i].reflectance[0].stderr_, two.incidences[i].reflectance[0].stderr_);
    }
    const Report other = test::run(j, 9000, 4, 2);
    EXPECT_NE(other.incidences[0].reflectance[0].mean, one.incidences[0].reflectance[0].mean);
}

TEST(Transport, EnergyIsAccountedFor) {
    LayersModel m;
    m.theta_deg = {0, 60};
    const Report r = test::run(test::layers_json(m), 5000);
    for (const IncidenceResult& inc : r.incidences) {
        EXPECT_NEAR(inc.reflectance[0].mean + inc.transmittance[0].mean + inc.absorptance[0].mean +
                        inc.lost[0].mean,
                    1.0, 1e-12);
        EXPECT_EQ(inc.lost[0].mean, 0.0);
        EXPECT_GT(inc.reflectance[0].stderr_, 0.0);
    }
    EXPECT_GT(r.segments, r.rays);
}

TEST(Transport, IndexMatchedLayersReflectNothing) {
    LayersModel m;
    m.ior = 1.0;
    m.absorption_per_um = 0;
    m.theta_deg = {0, 70};
    const Report r = test::run(test::layers_json(m), 2000);
    for (const IncidenceResult& inc : r.incidences) {
        EXPECT_EQ(inc.reflectance[0].mean, 0.0);
        EXPECT_EQ(inc.transmittance[0].mean, 1.0);
        // Never reflected in 2000 rays: not "0 +- 0" but the 95 % bound on what went unseen.
        EXPECT_TRUE(inc.reflectance[0].bounded);
        EXPECT_NEAR(inc.reflectance[0].stderr_, 3.0 / 2000, 1e-5);
        EXPECT_TRUE(inc.transmittance[0].bounded);
    }
}

// One ray cannot estimate its own spread, and a strongly absorbing halfspace that reflects every
// ray it sees (k = 1e3 at 60 deg) is not "R 1 +- 0".
TEST(Transport, ErrorBarsAreNeverZero) {
    LayersModel m;
    m.theta_deg = {0, 60};
    for (int64_t rays : {1, 2, 3}) {
        const Report r = test::run(test::layers_json(m), rays);
        for (const IncidenceResult& inc : r.incidences)
            for (const Estimate* e : {&inc.reflectance[0], &inc.transmittance[0], &inc.absorptance[0]})
                EXPECT_GT(e->stderr_, 0.0) << rays << " rays";
    }
    Json j = test::layers_json(m);
    j["materials"]["metal"] = {{"ior", 1.5}, {"k", 1e3}};
    j["sample"]["components"] = Json::array({{{"type", "halfspace"}, {"material", "metal"}}});
    const Report r = test::run(j, 1000);
    for (const IncidenceResult& inc : r.incidences) {
        EXPECT_GT(inc.reflectance[0].mean, 0.99);
        EXPECT_GT(inc.reflectance[0].stderr_, 0.0);
    }
}

TEST(Transport, ZeroLayersTransmitEverything) {
    LayersModel m;
    m.layers = 0;
    const Report r = test::run(test::layers_json(m), 1000);
    EXPECT_EQ(r.incidences[0].reflectance[0].mean, 0.0);
    EXPECT_EQ(r.incidences[0].transmittance[0].mean, 1.0);
}

TEST(Transport, EnormousAbsorptionLeavesOnlyTheFirstSurface) {
    LayersModel m;
    m.absorption_per_um = 1e3;
    m.theta_deg = {0, 50};
    m.polarization = "s";
    const Report r = test::run(test::layers_json(m), 8000);
    const double r0 = optics::normal_incidence_reflectance(1.0, 1.56);
    const double rs50 = optics::fresnel_intensities(std::cos(50 * 3.14159265358979 / 180), 1.0, 1.56).Rs;
    EXPECT_TRUE(
        test::within(r.incidences[0].reflectance[0].mean, r0, r.incidences[0].reflectance[0].stderr_));
    EXPECT_TRUE(
        test::within(r.incidences[1].reflectance[0].mean, rs50, r.incidences[1].reflectance[0].stderr_));
    EXPECT_EQ(r.incidences[0].transmittance[0].mean, 0.0);
    expect_all_finite(r);
}

TEST(Transport, GrazingIncidenceAt89_9Degrees) {
    LayersModel m;
    m.theta_deg = {89.9};
    m.polarization = "p";
    const Report r = test::run(test::layers_json(m), 4000);
    const theory::LayerRT expected = theory::stack_of_plates(sheet_of(m, 89.9), Polarization::P);
    const Estimate& R = r.incidences[0].reflectance[0];
    EXPECT_TRUE(test::within(R.mean, expected.reflectance, R.stderr_))
        << R.mean << " vs " << expected.reflectance;
    EXPECT_EQ(r.incidences[0].lost[0].mean, 0.0);
    expect_all_finite(r);
}

TEST(Transport, StokesLeftOutOnlyWhereItCannotMatter) {
    // Flat stack: s and p never mix, so the scalar s/p path must agree with the full Stokes path.
    LayersModel m;
    m.theta_deg = {0, 60};
    const Json j = test::layers_json(m);
    const Report fast = test::run(j, 6000), full = test::run(j, 6000, 8, 2, /*force_stokes=*/true);
    EXPECT_EQ(fast.incidences[0].mode, PolarizationMode::ScalarNormal);
    EXPECT_EQ(fast.incidences[1].mode, PolarizationMode::ScalarSP);
    EXPECT_EQ(full.incidences[1].mode, PolarizationMode::Stokes);
    for (size_t i = 0; i < 2; ++i) {
        const Estimate& a = fast.incidences[i].reflectance[0];
        const Estimate& b = full.incidences[i].reflectance[0];
        EXPECT_LE(std::abs(a.mean - b.mean), 4 * std::hypot(a.stderr_, b.stderr_) + 1e-3);
    }
}

TEST(Transport, WavelengthsTracedTogetherMatchOneAtATime) {
    // Absorption varies with wavelength but the index does not: all wavelengths share a path.
    Json j = test::layers_json({});
    j["light"]["wavelengths_nm"] = {450, 670};
    j["materials"]["cellulose"]["absorption_per_um"] = {{"nm", {400, 700}}, {"a", {0.02, 0.002}}};
    const Report both = test::run(j, 6000);
    EXPECT_FALSE(both.dispersive);
    Json single = j;
    single["light"]["wavelengths_nm"] = {450};
    const Report blue = test::run(single, 6000, 9);
    const Estimate& a = both.incidences[0].reflectance[0];
    const Estimate& b = blue.incidences[0].reflectance[0];
    EXPECT_LE(std::abs(a.mean - b.mean), 4 * std::hypot(a.stderr_, b.stderr_) + 1e-3);
    EXPECT_GT(both.incidences[0].reflectance[1].mean, both.incidences[0].reflectance[0].mean);
}

TEST(Transport, DispersiveIndexTracesOneWavelengthPerRay) {
    Json j = test::layers_json({});
    j["light"]["wavelengths_nm"] = {450, 670};
    j["materials"]["cellulose"]["ior"] = {{"nm", {400, 700}}, {"n", {1.58, 1.55}}};
    const Report r = test::run(j, 8000);
    EXPECT_TRUE(r.dispersive);
    for (int l = 0; l < 2; ++l) {
        theory::SheetSpec s;
        s.layers = 10;
        s.ior = l == 0 ? 1.58 - 0.03 * 50.0 / 300.0 : 1.55 + 0.03 * 30.0 / 300.0;
        s.absorption_per_um = 0.002;
        const double expected = theory::stack_of_plates(s, Polarization::Unpolarized).reflectance;
        const Estimate& e = r.incidences[0].reflectance[l];
        EXPECT_TRUE(test::within(e.mean, expected, e.stderr_)) << l << ": " << e.mean << " vs " << expected;
    }
}

TEST(Transport, BlackAndWhiteBackings) {
    LayersModel m;
    m.layers = 3;
    m.backing = "black";
    const Report black = test::run(test::layers_json(m), 6000);
    m.backing = "white";
    const Report white = test::run(test::layers_json(m), 6000);
    m.backing = "none";
    const Report none = test::run(test::layers_json(m), 6000);
    EXPECT_EQ(black.incidences[0].transmittance[0].mean, 0.0);
    EXPECT_EQ(white.incidences[0].transmittance[0].mean, 0.0);
    EXPECT_EQ(white.incidences[0].mode, PolarizationMode::Stokes);
    EXPECT_GT(white.incidences[0].reflectance[0].mean, none.incidences[0].reflectance[0].mean + 0.2);
    // On a black backing the wall's bottom is in optical contact with an absorber: less than
    // the free sheet, whose last wall still reflects at its lower face.
    EXPECT_LT(black.incidences[0].reflectance[0].mean, none.incidences[0].reflectance[0].mean);
}

}  // namespace
}  // namespace folio
