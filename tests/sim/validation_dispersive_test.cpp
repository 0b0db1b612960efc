// Dispersive models (a refractive index that varies with wavelength, so each ray carries one
// wavelength) against the stack of plates at each wavelength's own index and absorption, for
// wavelength counts that share or do not share a factor with the s/p alternation; and the
// energy balance R + T + A + lost = 1 per wavelength, with and without a backing.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/theory/stack_of_plates.h"
#include "support/models.h"

namespace folio {
namespace {

constexpr double kN400 = 1.50, kN700 = 1.60;   // index at 400 and 700 nm, linear between
constexpr double kA400 = 0.02, kA700 = 0.002;  // absorption per um at 400 and 700 nm

double lerp_400_700(double nm, double a, double b) {
    return a + (b - a) * (nm - 400) / 300;
}

std::vector<double> spread_wavelengths(int count) {
    std::vector<double> nm;
    for (int i = 0; i < count; ++i)
        nm.push_back(count == 1 ? 550 : 400 + 300.0 * i / (count - 1));
    return nm;
}

Json dispersive_stack(int wavelengths, const std::vector<double>& theta_deg, const std::string& backing,
                      const std::string& polarization = "unpolarized") {
    test::LayersModel m;
    m.wavelengths_nm = spread_wavelengths(wavelengths);
    m.theta_deg = theta_deg;
    m.backing = backing;
    m.polarization = polarization;
    Json j = test::layers_json(m);
    j["materials"]["cellulose"] = {{"ior", {{"nm", {400, 700}}, {"n", {kN400, kN700}}}},
                                   {"absorption_per_um", {{"nm", {400, 700}}, {"a", {kA400, kA700}}}}};
    return j;
}

theory::SheetSpec sheet_at(double nm, double theta_deg) {
    theory::SheetSpec s;
    s.layers = 10;
    s.ior = lerp_400_700(nm, kN400, kN700);
    s.thickness_um = 5;
    s.absorption_per_um = lerp_400_700(nm, kA400, kA700);
    s.theta_deg = theta_deg;
    return s;
}

// Before the fix, the wavelength (ray mod W) and the s/p choice (ray mod 2) were locked
// together for even W: even wavelengths saw s light only, odd ones p only.
TEST(ValidationDispersive, EveryWavelengthIsTheStackOfPlatesAtItsOwnIndex) {
    for (int W : {2, 3, 4, 8}) {
        const Report r = test::run(dispersive_stack(W, {50, 60, 70}, "none"), 16000 * W, 21 + W);
        ASSERT_TRUE(r.dispersive);
        for (const IncidenceResult& inc : r.incidences) {
            for (int l = 0; l < W; ++l) {
                const double nm = r.wavelengths_nm[static_cast<size_t>(l)];
                const theory::LayerRT e =
                    theory::stack_of_plates(sheet_at(nm, inc.incidence.theta_deg), Polarization::Unpolarized);
                const Estimate& R = inc.reflectance[static_cast<size_t>(l)];
                const Estimate& T = inc.transmittance[static_cast<size_t>(l)];
                const Estimate& A = inc.absorptance[static_cast<size_t>(l)];
                ASSERT_LT(R.stderr_, 0.01) << "each wavelength must carry its share of the rays";
                EXPECT_TRUE(test::within(R.mean, e.reflectance, R.stderr_))
                    << W << " wavelengths, " << nm << " nm, " << inc.incidence.theta_deg << " deg: R "
                    << R.mean << " +- " << R.stderr_ << " vs " << e.reflectance;
                EXPECT_TRUE(test::within(T.mean, e.transmittance, T.stderr_))
                    << W << " wavelengths, " << nm << " nm: T " << T.mean << " +- " << T.stderr_ << " vs "
                    << e.transmittance;
                EXPECT_TRUE(test::within(A.mean, e.absorptance, A.stderr_))
                    << W << " wavelengths, " << nm << " nm: A " << A.mean << " +- " << A.stderr_ << " vs "
                    << e.absorptance;
            }
        }
    }
}

// s and p light alone, dispersive: each wavelength against its own polarisation's stack.
TEST(ValidationDispersive, PolarisedLightPerWavelength) {
    for (const char* pol : {"s", "p"}) {
        const Report r = test::run(dispersive_stack(4, {60}, "none", pol), 40000, 5);
        for (int l = 0; l < 4; ++l) {
            const double nm = r.wavelengths_nm[static_cast<size_t>(l)];
            const theory::LayerRT e =
                theory::stack_of_plates(sheet_at(nm, 60), parse_polarization(pol, "test"));
            const Estimate& R = r.incidences[0].reflectance[static_cast<size_t>(l)];
            EXPECT_TRUE(test::within(R.mean, e.reflectance, R.stderr_))
                << pol << " " << nm << " nm: R " << R.mean << " +- " << R.stderr_ << " vs " << e.reflectance;
        }
    }
}

// The s/p pairing does not depend on how the rays are split over threads.
TEST(ValidationDispersive, SameAnswerForAnyThreadCount) {
    const Json j = dispersive_stack(4, {70}, "none");
    const Report one = test::run(j, 20000, 3, 1), two = test::run(j, 20000, 3, 2);
    for (int l = 0; l < 4; ++l)
        EXPECT_EQ(one.incidences[0].reflectance[static_cast<size_t>(l)].mean,
                  two.incidences[0].reflectance[static_cast<size_t>(l)].mean);
}

// Rays ended by the roulette or by the black backing carry their wavelength too: before the fix
// they were spread over every wavelength and R + T + A + lost reached 1.21 at one, 0.79 at another.
TEST(ValidationDispersive, EnergyBalancesAtEveryWavelength) {
    for (const char* backing : {"none", "black", "white"}) {
        const Report r = test::run(dispersive_stack(5, {0, 45}, backing), 15000, 9);
        for (const IncidenceResult& inc : r.incidences)
            for (size_t l = 0; l < 5; ++l) {
                const double sum = inc.reflectance[l].mean + inc.transmittance[l].mean +
                                   inc.absorptance[l].mean + inc.lost[l].mean;
                EXPECT_NEAR(sum, 1.0, 1e-9) << backing << " backing, " << r.wavelengths_nm[l] << " nm, "
                                            << inc.incidence.theta_deg << " deg";
            }
        if (std::string(backing) != "none") continue;
        // Absorptance per wavelength against the stack of plates (absorption falls 10x over the band).
        for (const IncidenceResult& inc : r.incidences)
            for (size_t l = 0; l < 5; ++l) {
                const theory::LayerRT e = theory::stack_of_plates(
                    sheet_at(r.wavelengths_nm[l], inc.incidence.theta_deg), Polarization::Unpolarized);
                EXPECT_TRUE(test::within(inc.absorptance[l].mean, e.absorptance, inc.absorptance[l].stderr_))
                    << r.wavelengths_nm[l] << " nm: A " << inc.absorptance[l].mean << " +- "
                    << inc.absorptance[l].stderr_ << " vs " << e.absorptance;
            }
    }
}

}  // namespace
}  // namespace folio
