// Thin films: the simulator's film interfaces (Rouard's recursion and branch tracing of partial
// waves, optics/film_stack.h) against the oracles written independently in sim/theory (the
// characteristic-matrix method and the Airy formula), and the Monte Carlo with films against them.
#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/optics/film_stack.h"
#include "folio/theory/thin_film.h"
#include "support/models.h"

namespace folio {
namespace {

using optics::Complex;
using optics::FilmLayerIndex;
using optics::FilmMode;

optics::FilmResponse respond(const std::vector<FilmLayerIndex>& l, Complex n_in, Complex n_out,
                             double theta_deg, double lambda, FilmMode mode = FilmMode::Analytic,
                             double tol = 1e-10) {
    return optics::film_response(l, n_in, n_out, std::cos(theta_deg * 3.141592653589793 / 180), lambda, mode,
                                 tol);
}

std::vector<theory::FilmLayerSpec> spec(const std::vector<FilmLayerIndex>& l) {
    std::vector<theory::FilmLayerSpec> s;
    for (const FilmLayerIndex& x : l)
        s.push_back({x.n, x.thickness_nm});
    return s;
}

TEST(Film, SingleFilmOnGlassMatchesAiryAndTheCharacteristicMatrix) {
    for (const auto& [n1, d] :
         {std::pair{Complex(1.38), 100.0}, std::pair{Complex(2.0), 250.0}, std::pair{Complex(1.6), 700.0}})
        for (double theta : {0.0, 30.0, 60.0, 85.0})
            for (double lambda : {450.0, 550.0, 650.0})
                for (bool s : {true, false}) {
                    const double c = std::cos(theta * 3.141592653589793 / 180);
                    const theory::FilmRT airy = theory::airy_single_film(1.0, n1, d, 1.52, c, lambda, s);
                    const theory::FilmRT tmm =
                        theory::characteristic_matrix(1.0, {{n1, d}}, 1.52, c, lambda, s);
                    const std::vector<FilmLayerIndex> l = {{n1, d, true}};
                    const optics::FilmResponse a = respond(l, 1.0, 1.52, theta, lambda);
                    const optics::FilmResponse b =
                        respond(l, 1.0, 1.52, theta, lambda, FilmMode::Branch, 1e-9);
                    const double R = s ? a.f.Rs : a.f.Rp, T = s ? a.f.Ts : a.f.Tp;
                    EXPECT_NEAR(airy.R, tmm.R, 1e-12);
                    EXPECT_NEAR(airy.T, tmm.T, 1e-12);
                    EXPECT_NEAR(R, tmm.R, 1e-12) << theta << " " << lambda << (s ? " s" : " p");
                    EXPECT_NEAR(T, tmm.T, 1e-12) << theta << " " << lambda << (s ? " s" : " p");
                    EXPECT_NEAR(s ? b.f.Rs : b.f.Rp, tmm.R, 1e-6);
                    EXPECT_NEAR(R + T, 1.0, 1e-12);  // lossless
                }
}

std::vector<FilmLayerIndex> quarter_wave_hl(int pairs, double lambda) {
    std::vector<FilmLayerIndex> l;
    for (int k = 0; k < pairs; ++k) {
        l.push_back({2.35, lambda / (4 * 2.35), true});
        l.push_back({1.46, lambda / (4 * 1.46), true});
    }
    return l;
}

TEST(Film, QuarterWaveStackReflects978Percent) {
    const std::vector<FilmLayerIndex> l = quarter_wave_hl(5, 550);
    const theory::FilmRT tmm = theory::characteristic_matrix(1.0, spec(l), 1.52, 1.0, 550, true);
    const optics::FilmResponse a = respond(l, 1.0, 1.52, 0, 550);
    std::printf("(HL)^5 at 550 nm: characteristic matrix R %.5f, Rouard R %.5f\n", tmm.R, a.f.Rs);
    EXPECT_NEAR(tmm.R, 0.978, 0.002);
    EXPECT_NEAR(a.f.Rs, tmm.R, 1e-12);
    EXPECT_NEAR(a.f.Rp, tmm.R, 1e-12);  // normal incidence: s = p
}

TEST(Film, AbsorbingFilmAndTotalInternalReflectionInsideAFilm) {
    // a metal-like film: R + T < 1, every method the same
    const std::vector<FilmLayerIndex> metal = {{Complex(2.0, 0.5), 30, true}};
    for (double theta : {0.0, 50.0})
        for (bool s : {true, false}) {
            const double c = std::cos(theta * 3.141592653589793 / 180);
            const theory::FilmRT tmm = theory::characteristic_matrix(1.0, spec(metal), 1.52, c, 600, s);
            const theory::FilmRT airy = theory::airy_single_film(1.0, Complex(2.0, 0.5), 30, 1.52, c, 600, s);
            const optics::FilmResponse a = respond(metal, 1.0, 1.52, theta, 600);
            EXPECT_NEAR(s ? a.f.Rs : a.f.Rp, tmm.R, 1e-12);
            EXPECT_NEAR(s ? a.f.Ts : a.f.Tp, tmm.T, 1e-12);
            EXPECT_NEAR(airy.R, tmm.R, 1e-12);
            EXPECT_LT(tmm.R + tmm.T, 0.99);
        }
    // glass | 200 nm of air | glass at 60 deg, beyond the critical angle: the wave in the gap is
    // evanescent, yet some light tunnels through (frustrated TIR)
    const std::vector<FilmLayerIndex> gap = {{1.0, 200, true}};
    for (bool s : {true, false}) {
        const double c = std::cos(60 * 3.141592653589793 / 180);
        const theory::FilmRT tmm = theory::characteristic_matrix(1.52, spec(gap), 1.52, c, 550, s);
        const optics::FilmResponse a = respond(gap, 1.52, 1.52, 60, 550);
        const optics::FilmResponse b = respond(gap, 1.52, 1.52, 60, 550, FilmMode::Branch, 1e-9);
        std::printf("frustrated TIR, %s: R %.5f T %.5f\n", s ? "s" : "p", tmm.R, tmm.T);
        EXPECT_GT(tmm.T, 0.01);
        EXPECT_NEAR(tmm.R + tmm.T, 1.0, 1e-12);
        EXPECT_NEAR(s ? a.f.Rs : a.f.Rp, tmm.R, 1e-12);
        EXPECT_NEAR(s ? b.f.Rs : b.f.Rp, tmm.R, 1e-6);
    }
}

// Branch tracing converges to Rouard's result as its tolerance falls (slowly for strongly
// reflecting stacks, where many small waves add up: the exponential cost the analytic mode saves).
TEST(Film, TheTwoModesAgreeOnAStack) {
    const std::vector<FilmLayerIndex> l = {
        {1.7, 80, true}, {1.45, 120, true}, {Complex(1.6, 0.02), 60, true}};
    for (double theta : {0.0, 40.0, 75.0}) {
        const optics::FilmResponse a = respond(l, 1.0, 1.52, theta, 500);
        const optics::FilmResponse b = respond(l, 1.0, 1.52, theta, 500, FilmMode::Branch, 1e-9);
        EXPECT_NEAR(a.f.Rs, b.f.Rs, 1e-6) << theta;
        EXPECT_NEAR(a.f.Rp, b.f.Rp, 1e-6) << theta;
        EXPECT_NEAR(a.f.Ts, b.f.Ts, 1e-6) << theta;
        EXPECT_NEAR(std::abs(a.amp.rs * std::conj(a.amp.rp) - b.amp.rs * std::conj(b.amp.rp)), 0.0, 1e-5)
            << theta;
        EXPECT_GT(b.partial_waves, 100u);
        for (double v : {a.f.Rs, a.f.Rp, a.f.Ts, a.f.Tp})
            EXPECT_TRUE(std::isfinite(v));
    }
}

TEST(Film, ThickAndIncoherentFilmsGiveTheIncoherentResult) {
    for (const auto& [d, coherent] : {std::pair{50000.0, true}, std::pair{300.0, false}}) {
        const std::vector<FilmLayerIndex> l = {{1.7, d, coherent}};
        EXPECT_EQ(optics::film_is_coherent(l[0], 550), false);
        for (bool s : {true, false}) {
            const double c = std::cos(35 * 3.141592653589793 / 180);
            const theory::FilmRT inc = theory::incoherent_single_film(1.0, 1.7, d, 1.52, c, 550, s);
            const optics::FilmResponse a = respond(l, 1.0, 1.52, 35, 550);
            EXPECT_NEAR(s ? a.f.Rs : a.f.Rp, inc.R, 1e-12) << d;
            EXPECT_NEAR(s ? a.f.Ts : a.f.Tp, inc.T, 1e-12) << d;
        }
    }
}

TEST(Film, StiffCases) {
    for (double theta : {0.0, 45.0, 89.9}) {
        const double c = std::cos(theta * 3.141592653589793 / 180);
        const optics::FresnelAmplitudes bare = optics::fresnel_amplitudes(c, 1.0, 1.52);
        // zero thickness, and a film of the substrate's own index, are no film
        for (const std::vector<FilmLayerIndex>& l : {std::vector<FilmLayerIndex>{{2.2, 0.0, true}},
                                                     std::vector<FilmLayerIndex>{{1.52, 137.0, true}}}) {
            const optics::FilmResponse a = respond(l, 1.0, 1.52, theta, 550);
            EXPECT_NEAR(std::abs(a.amp.rs - bare.rs), 0.0, 1e-12) << theta;
            EXPECT_NEAR(std::abs(a.amp.rp - bare.rp), 0.0, 1e-12) << theta;
            // transmission may gain a common phase (the film's optical path), never a relative one
            EXPECT_NEAR(
                std::abs(std::arg(a.amp.ts * std::conj(a.amp.tp) * std::conj(bare.ts * std::conj(bare.tp)))),
                0.0, 1e-9)
                << theta;
        }
        // a film matched to the incidence medium is no film either
        const optics::FilmResponse m = respond({{1.0, 400.0, true}}, 1.0, 1.52, theta, 550);
        EXPECT_NEAR(m.f.Rs, std::norm(bare.rs), 1e-12);
    }
    // a very thick film still coherent (infrared, where the coherence length is long): the
    // phase is reduced modulo 2 pi, nothing overflows, and the methods agree
    const std::vector<FilmLayerIndex> thick = {{1.5, 1.0e7, true}};
    ASSERT_TRUE(optics::film_is_coherent(thick[0], 20000));
    const optics::FilmResponse a = respond(thick, 1.0, 1.52, 30, 20000);
    const theory::FilmRT t = theory::characteristic_matrix(
        1.0, spec(thick), 1.52, std::cos(30 * 3.141592653589793 / 180), 20000, true);
    EXPECT_TRUE(std::isfinite(a.f.Rs));
    EXPECT_NEAR(a.f.Rs, t.R, 1e-6);
}

// The Monte Carlo with a film: (HL)^5 on a glass substrate, and a single coherent film on glass
// at 45 deg unpolarised, within 4 sigma of the oracle; branch tracing gives the same.
TEST(Film, SimulatedFilmsMatchTheOracle) {
    const auto model = [](const std::vector<std::pair<double, double>>& films, double theta,
                          const char* mode) {
        Json j;
        j["name"] = "film";
        j["light"] = {{"wavelengths_nm", {550}}, {"polarization", "unpolarized"}};
        j["incidence"] = {{"theta_deg", {theta}}, {"phi_deg", {0}}};
        j["rays_per_incidence"] = 20000;
        j["seed"] = 3;
        j["materials"] = {{"glass", {{"ior", 1.52}}},
                          {"h", {{"ior", 2.35}}},
                          {"l", {{"ior", 1.46}}},
                          {"mgf2", {{"ior", 1.38}}}};
        Json comps = Json::array({{{"type", "halfspace"}, {"material", "glass"}}});
        for (const auto& [n, d] : films)
            comps.push_back({{"type", "film"},
                             {"material", n == 2.35   ? "h"
                                          : n == 1.46 ? "l"
                                                      : "mgf2"},
                             {"thickness_nm", d}});
        j["sample"] = {{"tile_um", {50, 50}}, {"backing", "none"}, {"components", comps}};
        j["capture"] = {{"film_mode", mode}};
        return j;
    };
    std::vector<std::pair<double, double>> hl;  // bottom up: L first on the glass, H last, facing the air
    for (int k = 0; k < 5; ++k) {
        hl.push_back({1.46, 550 / (4 * 1.46)});
        hl.push_back({2.35, 550 / (4 * 2.35)});
    }
    // the film components are listed bottom up: the stack's first film lies on the glass
    std::vector<theory::FilmLayerSpec> hl_top_down;
    for (auto it = hl.rbegin(); it != hl.rend(); ++it)
        hl_top_down.push_back({it->first, it->second});
    const double R_hl = theory::characteristic_matrix(1.0, hl_top_down, 1.52, 1.0, 550, true).R;
    const Report r = test::run(model(hl, 0, "analytic"), 20000, 3);
    const auto& Rh = r.incidences[0].reflectance[0];
    std::printf("(HL)^5 simulated: R %.5f +- %.5f vs %.5f\n", Rh.mean, Rh.stderr_, R_hl);
    EXPECT_TRUE(test::within(Rh.mean, R_hl, Rh.stderr_));
    EXPECT_NEAR(R_hl, 0.978, 0.002);
    const double c45 = std::cos(3.141592653589793 / 4);
    const double R1 = 0.5 * (theory::characteristic_matrix(1.0, {{1.38, 180}}, 1.52, c45, 550, true).R +
                             theory::characteristic_matrix(1.0, {{1.38, 180}}, 1.52, c45, 550, false).R);
    for (const char* mode : {"analytic", "branch"}) {
        Json j = model({{1.38, 180}}, 45, mode);
        j["capture"]["film_tolerance"] = 1e-8;
        const Report r1 = test::run(j, 40000, 5);
        const auto& R = r1.incidences[0].reflectance[0];
        std::printf("MgF2 180 nm on glass at 45 deg, %s mode: R %.5f +- %.5f vs %.5f (%.2f s)\n", mode,
                    R.mean, R.stderr_, R1, r1.seconds);
        EXPECT_TRUE(test::within(R.mean, R1, R.stderr_)) << mode;
    }
}

TEST(Film, NeedsAFlatSurfaceBelowIt) {
    Json j = Json::parse(R"({"name": "f", "light": {"wavelengths_nm": [550]}, "incidence": {"theta_deg": [0]},
      "rays_per_incidence": 100, "materials": {"calcite": {"ior": 1.6}, "binder": {"ior": 1.5}, "tio2": {"ior": 2.3}},
      "sample": {"tile_um": [20, 20], "components": [
        {"type": "coating", "radius_um": 0.5, "volume_fraction": 0.2, "thickness_um": 2, "pigment": "calcite",
         "binder": "binder", "binder_fill": 0.6},
        {"type": "film", "material": "tio2", "thickness_nm": 100}]}})");
    try {
        test::run(j, 100);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("a film needs a flat surface below it"), std::string::npos)
            << e.what();
    }
    // on a flat ink (full coverage, no relief) it lies fine
    j["materials"]["ink"] = {{"ior", 1.5}, {"k", 0.05}};
    j["sample"]["components"][1] = {
        {"type", "ink"}, {"material", "ink"}, {"thickness_um", 1}, {"coverage", 1.0}, {"roughness_um", 0}};
    j["sample"]["components"].push_back({{"type", "film"}, {"material", "tio2"}, {"thickness_nm", 100}});
    const Report r = test::run(j, 2000);
    EXPECT_GT(r.incidences[0].reflectance[0].mean, 0.0);
}

// Out of a weakly absorbing medium (light coming up through ink) the stack must tend to the
// lossless result: the exit medium's wave root is chosen by the direction of energy flow.
TEST(Film, OutOfAWeaklyAbsorbingMediumTendsToTheLosslessResult) {
    const std::vector<FilmLayerIndex> l = {{2.3, 350, true}};
    for (double theta : {0.0, 20.0, 35.0, 41.0}) {
        const optics::FilmResponse lossy = respond(l, Complex(1.5, 1e-4), 1.0, theta, 450);
        const optics::FilmResponse clear = respond(l, Complex(1.5), 1.0, theta, 450);
        EXPECT_NEAR(lossy.f.Rs, clear.f.Rs, 1e-3) << theta;
        EXPECT_NEAR(lossy.f.Tp, clear.f.Tp, 1e-3) << theta;
        EXPECT_GT(clear.f.Ts, 0.0) << theta;
    }
}

}  // namespace
}  // namespace folio
