// Kubelka-Munk from simulated sheets, and the white (Lambertian) backing against its exact theory.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/theory/kubelka_munk.h"
#include "folio/theory/lambertian_backing.h"
#include "folio/theory/stack_of_plates.h"
#include "support/models.h"

namespace folio {
namespace {

using test::LayersModel;

theory::SheetSpec sheet_of(const LayersModel& m) {
    theory::SheetSpec s;
    s.layers = m.layers;
    s.ior = m.ior;
    s.thickness_um = m.thickness_um;
    s.absorption_per_um = m.absorption_per_um;
    s.theta_deg = m.theta_deg[0];
    return s;
}

Estimate simulated_r(LayersModel m, int64_t seed) {
    return test::run(test::layers_json(m), 60000, seed).incidences[0].reflectance[0];
}

// Flat layers over the ideal white reflector in optical contact, at normal and oblique incidence,
// for each polarisation: the exact derivation of lambertian_backing.h.
TEST(ValidationWhiteBacking, LayersOverLambertianReflector) {
    for (int layers : {1, 5}) {
        for (double theta : {0.0, 60.0}) {
            for (const char* pol : {"s", "p", "unpolarized"}) {
                LayersModel m;
                m.layers = layers;
                m.absorption_per_um = 0.02;
                m.backing = "white";
                m.theta_deg = {theta};
                m.polarization = pol;
                const Estimate R = simulated_r(m, 50 + layers);
                const double expected =
                    theory::reflectance_over_lambertian(sheet_of(m), parse_polarization(pol, "t"));
                EXPECT_TRUE(test::within(R.mean, expected, R.stderr_))
                    << layers << " layers, " << theta << " deg, " << pol << ": " << R.mean << " +- "
                    << R.stderr_ << " vs " << expected;
            }
        }
    }
}

// s and k inverted (ISO 9416) from simulated R0 and R_inf predict other sheets of the same
// layers. A flat stack is exactly a discrete two-flux system (R_n = sinh(n kappa) / (a sinh +
// b cosh) has KM's form with b s X = n kappa), so the prediction for a thicker sheet is exact
// up to the propagated Monte Carlo error. Over the Lambertian white backing KM assumes diffuse
// fluxes while the light in the stack is collimated: the test states that model error, computed
// from the exact theory, and checks the simulation sees the same.
TEST(ValidationKubelkaMunk, InvertedFromSimulatedR0AndRinf) {
    LayersModel m;
    m.absorption_per_um = 0.02;
    m.layers = 5;
    const Estimate r0 = simulated_r(m, 61);
    m.layers = 80;  // opaque: R_80 equals R_inf to 1e-6 here
    ASSERT_NEAR(theory::stack_of_plates(sheet_of(m), Polarization::Unpolarized).reflectance,
                theory::stack_r_infinity(theory::sheet_layer(sheet_of(m), Polarization::S)), 1e-6);
    const Estimate rinf = simulated_r(m, 62);
    const theory::KubelkaMunk km = theory::km_invert(r0.mean, rinf.mean, 1.0);  // X = one 5-layer sheet

    // Prediction for a 10-layer sheet (X = 2), with its error propagated from R0 and R_inf.
    const auto predict10 = [](double a, double b) {
        return theory::km_r0(theory::km_invert(a, b, 1.0), 2.0);
    };
    const double p10 = predict10(r0.mean, rinf.mean);
    const double d0 = (predict10(r0.mean + 1e-4, rinf.mean) - p10) / 1e-4;
    const double di = (predict10(r0.mean, rinf.mean + 1e-4) - p10) / 1e-4;
    const double sigma_pred = std::hypot(d0 * r0.stderr_, di * rinf.stderr_);
    m.layers = 10;
    const Estimate r10 = simulated_r(m, 63);
    EXPECT_LE(std::abs(r10.mean - p10), 4 * std::hypot(r10.stderr_, sigma_pred) + 1e-3)
        << "KM predicts " << p10 << " +- " << sigma_pred << ", simulated " << r10.mean << " +- "
        << r10.stderr_;
    // The identity behind it, exactly: KM from the theory's R0 and R_inf gives the theory's R_10.
    m.layers = 5;
    const double t0 = theory::stack_of_plates(sheet_of(m), Polarization::Unpolarized).reflectance;
    m.layers = 80;
    const double tinf = theory::stack_of_plates(sheet_of(m), Polarization::Unpolarized).reflectance;
    m.layers = 10;
    EXPECT_NEAR(predict10(t0, tinf),
                theory::stack_of_plates(sheet_of(m), Polarization::Unpolarized).reflectance, 2e-4);

    // Over the white backing (rg = 1).
    m.layers = 5;
    m.backing = "white";
    const Estimate white = simulated_r(m, 64);
    const double km_white = theory::km_reflectance(km, 1.0, 1.0);
    const double exact_white = theory::reflectance_over_lambertian(sheet_of(m), Polarization::Unpolarized);
    const double km_model_error =
        km_white - theory::km_reflectance(theory::km_invert(t0, tinf, 1.0), 1.0, 1.0);
    EXPECT_TRUE(test::within(white.mean, exact_white, white.stderr_));
    // KM's shortfall seen by the simulation equals the shortfall of KM against the exact theory.
    EXPECT_LE(std::abs((km_white - white.mean) - (km_white - exact_white)), 4 * white.stderr_ + 1e-3);
    RecordProperty("km_white", std::to_string(km_white));
    RecordProperty("simulated_white", std::to_string(white.mean));
    RecordProperty("exact_white", std::to_string(exact_white));
    std::printf(
        "Kubelka-Munk over the white backing: KM %.4f, simulated %.4f +- %.4f, exact %.4f (KM - exact %.4f; "
        "KM input noise %.1e)\n",
        km_white, white.mean, white.stderr_, exact_white, km_white - exact_white, km_model_error);
}

}  // namespace
}  // namespace folio
