// Validation against Scallan-Borch theory (Schramm & Meyer, Figures 3 and 4): Monte Carlo
// estimates must lie within 4 sigma (their own standard error) + 1e-3 of the oracle.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/theory/scallan_borch.h"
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

// Figure 3: reflectance against the number of layers, normal incidence, with absorption.
TEST(ValidationFigure3, NormalIncidenceOneToFiftyLayers) {
    for (int n : {1, 2, 3, 5, 7, 10, 15, 20, 30, 40, 50}) {
        LayersModel m;
        m.layers = n;
        const Report r = test::run(test::layers_json(m), 30000, 100 + n);
        const theory::LayerRT expected = theory::stack_of_plates(sheet_of(m, 0), Polarization::Unpolarized);
        const IncidenceResult& inc = r.incidences[0];
        EXPECT_TRUE(test::within(inc.reflectance[0].mean, expected.reflectance, inc.reflectance[0].stderr_))
            << n << " layers: R " << inc.reflectance[0].mean << " +- " << inc.reflectance[0].stderr_ << " vs "
            << expected.reflectance;
        EXPECT_TRUE(
            test::within(inc.transmittance[0].mean, expected.transmittance, inc.transmittance[0].stderr_))
            << n << " layers: T " << inc.transmittance[0].mean << " vs " << expected.transmittance;
        EXPECT_TRUE(test::within(inc.absorptance[0].mean, expected.absorptance, inc.absorptance[0].stderr_))
            << n << " layers: A " << inc.absorptance[0].mean << " vs " << expected.absorptance;
    }
}

// Oblique incidence: the stack of plates per polarisation, traced with and without the
// Stokes vector.
TEST(ValidationFigure3, ObliqueIncidencePerPolarization) {
    for (const char* pol : {"s", "p", "unpolarized"}) {
        for (double theta : {30.0, 60.0, 80.0}) {
            for (bool stokes : {false, true}) {
                LayersModel m;
                m.theta_deg = {theta};
                m.polarization = pol;
                const Report r = test::run(test::layers_json(m), 30000, 11, 2, stokes);
                const theory::LayerRT expected =
                    theory::stack_of_plates(sheet_of(m, theta), parse_polarization(pol, "test"));
                const IncidenceResult& inc = r.incidences[0];
                EXPECT_TRUE(
                    test::within(inc.reflectance[0].mean, expected.reflectance, inc.reflectance[0].stderr_))
                    << pol << " " << theta << " deg " << to_string(inc.mode) << ": R "
                    << inc.reflectance[0].mean << " +- " << inc.reflectance[0].stderr_ << " vs "
                    << expected.reflectance;
                EXPECT_TRUE(test::within(inc.transmittance[0].mean, expected.transmittance,
                                         inc.transmittance[0].stderr_))
                    << pol << " " << theta << " deg: T " << inc.transmittance[0].mean << " vs "
                    << expected.transmittance;
            }
        }
    }
}

// Without absorption the stack is exact in closed form, R = 2 N r / (1 + (2N - 1) r); fifty
// layers make long diffusive paths, and nothing may be lost to the safety caps.
TEST(ValidationFigure3, FiftyLosslessLayers) {
    LayersModel m;
    m.layers = 50;
    m.absorption_per_um = 0;
    const Report r = test::run(test::layers_json(m), 10000, 13);
    const double rr = std::pow(0.56 / 2.56, 2), N = 50;
    const double expected = 2 * N * rr / (1 + (2 * N - 1) * rr);
    const IncidenceResult& inc = r.incidences[0];
    EXPECT_TRUE(test::within(inc.reflectance[0].mean, expected, inc.reflectance[0].stderr_))
        << inc.reflectance[0].mean << " +- " << inc.reflectance[0].stderr_ << " vs " << expected;
    EXPECT_NEAR(inc.reflectance[0].mean + inc.transmittance[0].mean, 1.0, 1e-9);
    EXPECT_EQ(inc.lost[0].mean, 0.0);
    std::printf("50 lossless layers: %.1f segments per ray\n",
                static_cast<double>(r.segments) / static_cast<double>(r.rays));
}

// One Fresnel coefficient averaged over s and p is not unpolarised light: at 60 deg it is off
// by many standard errors.
TEST(ValidationFigure3, AveragedFresnelCoefficientIsWrong) {
    LayersModel m;
    m.theta_deg = {60};
    const Report r = test::run(test::layers_json(m), 60000, 5, 2, /*force_stokes=*/true);
    const Estimate& R = r.incidences[0].reflectance[0];
    const double right = theory::stack_of_plates(sheet_of(m, 60), Polarization::Unpolarized).reflectance;
    const double wrong = theory::stack_of_plates_averaged_fresnel(sheet_of(m, 60)).reflectance;
    EXPECT_TRUE(test::within(R.mean, right, R.stderr_));
    EXPECT_GT(std::abs(R.mean - wrong), 20 * R.stderr_)
        << "averaged " << wrong << " vs " << R.mean << " +- " << R.stderr_;
}

// A black backing in optical contact with the lowest wall: that wall has one interface, above.
TEST(ValidationFigure3, BlackBackingInOpticalContact) {
    LayersModel m;
    m.layers = 5;
    m.backing = "black";
    const Report r = test::run(test::layers_json(m), 40000, 21);
    const theory::LayerRT wall = theory::sheet_layer(sheet_of(m, 0), Polarization::S);
    const theory::LayerRT above = theory::stack_closed_form(wall, m.layers - 1);
    const double r_contact = std::pow(0.56 / 2.56, 2);  // the lowest wall reflects at its top only
    const double expected = above.reflectance + above.transmittance * above.transmittance * r_contact /
                                                    (1 - above.reflectance * r_contact);
    const Estimate& R = r.incidences[0].reflectance[0];
    EXPECT_TRUE(test::within(R.mean, expected, R.stderr_))
        << R.mean << " +- " << R.stderr_ << " vs " << expected;
}

Json formation_json(double mean, const std::string& distribution, double sigma) {
    LayersModel m;
    m.tile_um = 1000;
    Json j = test::layers_json(m);
    Json c = {{"type", "formation"}, {"mean_layers", mean},     {"distribution", distribution},
              {"cell_um", 50},       {"material", "cellulose"}, {"thickness_um", 5},
              {"gap_um", 5}};
    if (distribution == "gaussian") c["sigma"] = sigma;
    j["sample"]["components"] = Json::array({c});
    return j;
}

// Jensen: R_n is concave in n, so any spread of layer counts lies below the uniform sheet of the
// same mean, R(mean) read off the piecewise-linear interpolant of the integer counts.
double uniform_reflectance_at(const theory::LayerRT& wall, double mean) {
    const double lo = std::floor(mean), u = mean - lo;
    const double r_lo = theory::stack_closed_form(wall, static_cast<int64_t>(lo)).reflectance;
    const double r_hi = theory::stack_closed_form(wall, static_cast<int64_t>(lo) + 1).reflectance;
    return (1 - u) * r_lo + u * r_hi;
}

// Figure 4: formation lowers reflectance. Against Eq. 5 with the realised histogram (exact for
// this geometry at normal incidence) and Eq. 6 (the Poisson expectation: the realised histogram
// of 400 cells scatters about it, which widens the band).
TEST(ValidationFigure4, PoissonFormationAgainstEq5AndEq6) {
    LayersModel m;
    const theory::LayerRT wall = theory::sheet_layer(sheet_of(m, 0), Polarization::S);
    for (double mean : {2.0, 5.0, 10.0}) {
        const Report r = test::run(formation_json(mean, "poisson", 0), 40000, 31);
        const Json& realised = r.components[0];
        const std::vector<double> fractions = realised["fractions"].get<std::vector<double>>();
        const Estimate& R = r.incidences[0].reflectance[0];
        const double eq5 = theory::formation_reflectance(wall, fractions);
        EXPECT_TRUE(test::within(R.mean, eq5, R.stderr_))
            << "mean " << mean << ": " << R.mean << " vs Eq. 5 " << eq5;
        // Spread of Eq. 5 over histograms of 400 cells: sd of R_k over the Poisson law / sqrt(400).
        const std::vector<double> p = theory::poisson_pmf(mean, 80);
        double m1 = 0, m2 = 0;
        for (size_t k = 0; k < p.size(); ++k) {
            const double rk = theory::stack_closed_form(wall, static_cast<int64_t>(k)).reflectance;
            m1 += p[k] * rk;
            m2 += p[k] * rk * rk;
        }
        const double histogram_sigma = std::sqrt(std::max(0.0, m2 - m1 * m1) / 400.0);
        const double eq6 = theory::poisson_formation_reflectance(wall, mean);
        EXPECT_NEAR(m1, eq6, 1e-12);
        EXPECT_LE(std::abs(R.mean - eq6), 4 * std::hypot(R.stderr_, histogram_sigma) + 1e-3)
            << "mean " << mean << ": " << R.mean << " vs Eq. 6 " << eq6;
        // And below the uniform sheet with the same (realised) mean.
        const double uniform = uniform_reflectance_at(wall, realised["mean_layers"].get<double>());
        EXPECT_LT(R.mean + 4 * R.stderr_, uniform) << "mean " << mean;
    }
}

TEST(ValidationFigure4, GaussianFormationBelowTheUniformSheet) {
    LayersModel m;
    const theory::LayerRT wall = theory::sheet_layer(sheet_of(m, 0), Polarization::S);
    for (double mean : {4.0, 10.0}) {
        const Report r = test::run(formation_json(mean, "gaussian", 3.0), 40000, 41);
        const std::vector<double> fractions = r.components[0]["fractions"].get<std::vector<double>>();
        const Estimate& R = r.incidences[0].reflectance[0];
        const double eq5 = theory::formation_reflectance(wall, fractions);
        EXPECT_TRUE(test::within(R.mean, eq5, R.stderr_)) << R.mean << " vs Eq. 5 " << eq5;
        const double uniform = uniform_reflectance_at(wall, r.components[0]["mean_layers"].get<double>());
        EXPECT_LT(R.mean + 4 * R.stderr_, uniform) << "mean " << mean;
    }
}

// Layers of a weakly absorbing material given by its imaginary index k are the stack of plates
// with the Bouguer-Beer coefficient 4 pi k / lambda: the light leaving an absorbing layer into
// air or into the next layer sees (almost) the real-index Fresnel coefficients.
TEST(ValidationFigure3, LayersWithAnImaginaryIndexAreTheStackOfPlates) {
    const double k = 2e-4, lambda_um = 0.67;
    for (double theta : {0.0, 50.0}) {
        LayersModel m;
        m.layers = 5;
        m.theta_deg = {theta};
        Json j = test::layers_json(m);
        j["materials"]["cellulose"] = {{"ior", m.ior}, {"k", k}};
        const Report r = test::run(j, 30000, 21);
        m.absorption_per_um = 4 * 3.141592653589793 * k / lambda_um;
        const theory::LayerRT expected =
            theory::stack_of_plates(sheet_of(m, theta), Polarization::Unpolarized);
        const IncidenceResult& inc = r.incidences[0];
        EXPECT_TRUE(
            test::within(inc.reflectance[0].mean, expected.reflectance, inc.reflectance[0].stderr_, 3e-3))
            << theta << " deg: R " << inc.reflectance[0].mean << " +- " << inc.reflectance[0].stderr_
            << " vs " << expected.reflectance;
        EXPECT_TRUE(
            test::within(inc.absorptance[0].mean, expected.absorptance, inc.absorptance[0].stderr_, 3e-3))
            << theta << " deg: A " << inc.absorptance[0].mean << " vs " << expected.absorptance;
    }
}

}  // namespace
}  // namespace folio
