// The turbid component against radiative-transfer solutions that do not come from Folio's
// transport: van de Hulst's tabulated slab, single scattering, Chandrasekhar's semi-infinite
// medium and the similarity relation (sim/theory/radiative_transfer.h). Each within 4 sigma of
// the report's standard error plus a small floor.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/rng.h"
#include "folio/run/run_support.h"
#include "folio/running_stats.h"
#include "folio/theory/adding_doubling.h"
#include "folio/theory/radiative_transfer.h"
#include "folio/theory/stack_of_plates.h"
#include "folio/transport/path_tracer.h"
#include "support/models.h"

namespace folio {
namespace {

struct Slab {
    double thickness_um = 1000;
    double mu_s_per_mm = 1.8, mu_a_per_mm = 0.2, g = 0.75, ior = 1.0;
    double theta_deg = 0;
};

Json slab_json(const Slab& s) {
    Json j;
    j["name"] = "test-turbid";
    j["light"] = {{"wavelengths_nm", {550}}, {"polarization", "unpolarized"}};
    j["incidence"] = {{"theta_deg", {s.theta_deg}}, {"phi_deg", {0}}};
    j["rays_per_incidence"] = 10000;
    j["seed"] = 3;
    j["materials"] = Json::object();
    j["sample"] = {{"tile_um", {100, 100}},
                   {"backing", "none"},
                   {"components", Json::array({{{"type", "turbid"},
                                                {"thickness_um", s.thickness_um},
                                                {"mu_s_per_mm", s.mu_s_per_mm},
                                                {"mu_a_per_mm", s.mu_a_per_mm},
                                                {"g", s.g},
                                                {"ior", s.ior}}})}};
    return j;
}

struct RT {
    Estimate R, T;
    double seconds;
};
RT run_slab(const Slab& s, int64_t rays, int64_t seed = 5) {
    const Report r = test::run(slab_json(s), rays, seed);
    return {r.incidences[0].reflectance[0], r.incidences[0].transmittance[0], r.seconds};
}

// van de Hulst (1980, Multiple Light Scattering, tables for g = 0.75), the slab MCML's manual
// checks itself against: tau = 2, albedo 0.9, g = 0.75, index-matched, normal incidence: total
// diffuse reflectance 0.09739, total transmittance 0.66096 (the unscattered exp(-2) = 0.13534
// included).
TEST(ValidationTurbid, VanDeHulstSlab) {
    const RT r = run_slab(Slab{}, 1'000'000);
    std::printf("van de Hulst slab: R %.5f +- %.5f (0.09739), T %.5f +- %.5f (0.66096), %.2f s\n", r.R.mean,
                r.R.stderr_, r.T.mean, r.T.stderr_, r.seconds);
    EXPECT_TRUE(test::within(r.R.mean, 0.09739, r.R.stderr_, 2e-4));
    EXPECT_TRUE(test::within(r.T.mean, 0.66096, r.T.stderr_, 2e-4));
}

// The same slab's angular distributions, which van de Hulst tabulates from his doubling: the
// diffuse light leaving the top and the floor in nine 10-degree bands of polar angle, against
// adding-doubling's radiance (128 streams, each stream's flux spread over its quadrature cell;
// sim/theory/adding_doubling.h), each band within 4 sigma + 2e-4. The bands move by at most
// 1.1e-4 from 64 to 128 streams, so the oracle's own error is below that floor; its bands add
// up to its totals and the unscattered beam is exp(-2).
TEST(ValidationTurbid, VanDeHulstSlabAngularDistributions) {
    const Slab slab;
    theory::SlabSpec spec;
    spec.tau = 2;
    spec.albedo = 0.9;
    spec.g = 0.75;
    spec.streams = 128;
    const theory::SlabAngular oracle = theory::adding_doubling_angular(spec);
    const theory::SlabRT& totals = oracle.totals;
    EXPECT_NEAR(oracle.unscattered, std::exp(-2.0), 1e-9);

    Json realised;
    const ModelSpec model = test::model_from(slab_json(slab));
    const std::unique_ptr<SampleScene> scene = build_sample_scene(model, 5, realised);
    PathSetup setup;
    setup.wi = {0, 0, 1};
    setup.s_axis = {0, 1, 0};
    constexpr int kBands = 9;
    std::vector<RunningStats> up(kBands), down(kBands);
    const int64_t rays = 1'000'000;
    Rng rng(7, 11);
    PathOutcome o;
    const auto band = [](double mu) {
        const double theta = std::acos(std::clamp(mu, 0.0, 1.0));
        return std::min(kBands - 1, static_cast<int>(theta / radians(90.0 / kBands)));
    };
    for (int64_t r = 0; r < rays; ++r) {
        trace_path(*scene, setup, r, rng, o);
        if (o.kind == ExitKind::Top) up[static_cast<size_t>(band(o.direction.z))].add(o.weight[0]);
        const bool unscattered = o.direction.x == 0 && o.direction.y == 0 && o.direction.z == -1;
        if (o.kind == ExitKind::Bottom && !unscattered)
            down[static_cast<size_t>(band(-o.direction.z))].add(o.weight[0]);
    }
    double oracle_up = 0, oracle_down = 0;
    for (int b = 0; b < kBands; ++b) {
        const double mu_hi = std::cos(radians(10.0 * b)),
                     mu_lo = b + 1 == kBands ? 0.0 : std::cos(radians(10.0 * (b + 1)));
        const double r_expected = oracle.band_flux(oracle.reflected, mu_lo, mu_hi);
        const double t_expected = oracle.band_flux(oracle.transmitted, mu_lo, mu_hi);
        oracle_up += r_expected;
        oracle_down += t_expected;
        const Estimate r = estimate(up[static_cast<size_t>(b)], rays, rays);
        const Estimate t = estimate(down[static_cast<size_t>(b)], rays, rays);
        std::printf("%2d-%2d deg: R %.5f +- %.5f (%.5f)  diffuse T %.5f +- %.5f (%.5f)\n", 10 * b,
                    10 * b + 10, r.mean, r.stderr_, r_expected, t.mean, t.stderr_, t_expected);
        EXPECT_TRUE(test::within(r.mean, r_expected, r.stderr_, 2e-4)) << "reflected, band " << b;
        EXPECT_TRUE(test::within(t.mean, t_expected, t.stderr_, 2e-4)) << "transmitted, band " << b;
    }
    EXPECT_NEAR(oracle_up, totals.reflectance, 1e-10);
    EXPECT_NEAR(oracle_down + oracle.unscattered, totals.transmittance, 1e-10);
}

// Isotropic, conservative (albedo 1), tau = 1: R 0.34133, T 0.65867 (van de Hulst's tables).
TEST(ValidationTurbid, IsotropicConservativeSlab) {
    Slab s;
    s.mu_s_per_mm = 1.0;
    s.mu_a_per_mm = 0;
    s.g = 0;
    const RT r = run_slab(s, 1'000'000);
    std::printf("isotropic tau 1: R %.5f +- %.5f (0.34133), T %.5f +- %.5f (0.65867)\n", r.R.mean,
                r.R.stderr_, r.T.mean, r.T.stderr_);
    EXPECT_TRUE(test::within(r.R.mean, 0.34133, r.R.stderr_, 2e-4));
    EXPECT_TRUE(test::within(r.T.mean, 0.65867, r.T.stderr_, 2e-4));
}

// At small optical depth the light is scattered at most once: tau = 0.001, where multiple
// scattering adds ~0.5 % to the single-scattered light (at tau = 0.01 it adds 4 %: light
// scattered near the horizontal flies far in a thin slab), below the test's 4 sigma of ~3 %,
// for a forward and an isotropic phase function, at normal incidence.
TEST(ValidationTurbid, SingleScatteringLimit) {
    for (double g : {0.0, 0.75}) {
        Slab s;
        s.thickness_um = 100;
        s.mu_s_per_mm = 0.009;  // tau = 0.01 /mm x 0.1 mm = 0.001
        s.mu_a_per_mm = 0.001;
        s.g = g;
        const double tau = 0.001, albedo = 0.9;
        const theory::SingleScattering ss = theory::single_scattering_slab(tau, albedo, g);
        const RT r = run_slab(s, 8'000'000);
        const double scattered_t = r.T.mean - std::exp(-tau);
        std::printf(
            "tau 0.001, g %.2f: R %.3e +- %.1e (single scattering %.3e), diffuse T %.3e +- %.1e (%.3e)\n", g,
            r.R.mean, r.R.stderr_, ss.reflectance, scattered_t, r.T.stderr_, ss.transmittance);
        EXPECT_TRUE(test::within(r.R.mean, ss.reflectance, r.R.stderr_, 2e-6)) << g;
        EXPECT_TRUE(test::within(scattered_t, ss.transmittance, r.T.stderr_, 2e-6)) << g;
    }
}

// A slab 100 optical depths thick is semi-infinite: its reflectance is Chandrasekhar's exact
// plane albedo 1 - H(mu0) sqrt(1 - w) for isotropic scattering, at normal and 60 deg incidence.
TEST(ValidationTurbid, SemiInfiniteIsotropicMedium) {
    for (double albedo : {0.5, 0.9, 0.99}) {
        for (double theta : {0.0, 60.0}) {
            Slab s;
            s.thickness_um = 1000;
            s.mu_s_per_mm = 100 * albedo;
            s.mu_a_per_mm = 100 * (1 - albedo);
            s.g = 0;
            s.theta_deg = theta;
            const double expected =
                theory::semi_infinite_isotropic_albedo(albedo, std::cos(theta * kPi / 180));
            const RT r = run_slab(s, 400'000);
            std::printf("semi-infinite w %.2f at %2.0f deg: R %.5f +- %.5f, exact %.5f, T %.1e\n", albedo,
                        theta, r.R.mean, r.R.stderr_, expected, r.T.mean);
            EXPECT_TRUE(test::within(r.R.mean, expected, r.R.stderr_, 2e-4)) << albedo << " " << theta;
            EXPECT_LT(r.T.mean, 1e-6);
        }
    }
}

// Index-mismatched slabs (n = 1.5 and 1.33 in air): Fresnel faces that trap the diffuse light
// beyond their critical angle, against adding-doubling (sim/theory/adding_doubling.h), which
// follows each stream's s and p between the faces as the transport's Stokes vectors do. R
// includes the specular 0.04 of the top face; T the unscattered beam.
TEST(ValidationTurbid, IndexMismatchedSlabAgainstAddingDoubling) {
    struct Case {
        double tau, albedo, g, n;
    };
    for (const Case& k : {Case{2, 0.9, 0.75, 1.5}, Case{1, 0.99, 0.0, 1.33}, Case{5, 0.95, 0.9, 1.5}}) {
        Slab s;
        s.thickness_um = 1000;
        s.mu_s_per_mm = k.tau * k.albedo;
        s.mu_a_per_mm = k.tau * (1 - k.albedo);
        s.g = k.g;
        s.ior = k.n;
        theory::SlabSpec spec;
        spec.tau = k.tau;
        spec.albedo = k.albedo;
        spec.g = k.g;
        spec.n_slab = k.n;
        const theory::SlabRT e = theory::adding_doubling_slab(spec);
        const RT r = run_slab(s, 400'000);
        std::printf("n %.2f tau %.0f albedo %.2f g %.2f: R %.5f +- %.5f (adding-doubling %.5f), T %.5f +- "
                    "%.5f (%.5f)\n",
                    k.n, k.tau, k.albedo, k.g, r.R.mean, r.R.stderr_, e.reflectance, r.T.mean, r.T.stderr_,
                    e.transmittance);
        EXPECT_TRUE(test::within(r.R.mean, e.reflectance, r.R.stderr_, 5e-4)) << k.n << " " << k.tau;
        EXPECT_TRUE(test::within(r.T.mean, e.transmittance, r.T.stderr_, 5e-4)) << k.n << " " << k.tau;
    }
}

// The similarity relation: a forward-scattering medium (g = 0.9) reflects like the isotropic one
// of albedo w* = w (1 - g) / (1 - w g) -- here w* = 0.9 and 0.99, semi-infinite, normal
// incidence. The relation is exact only in the diffusion limit; measured: the forward medium
// reflects 8.0 % less at w* = 0.9 and 0.8 % less at 0.99 (its light goes deeper before it turns)
// -- the test's bounds: 10 % and 2 %.
TEST(ValidationTurbid, SimilarityRelationForAForwardScatterer) {
    for (const auto& [w_star, bound] : {std::pair{0.9, 0.10}, std::pair{0.99, 0.02}}) {
        const double g = 0.9, albedo = w_star / (1 - g + w_star * g);
        Slab s;
        s.thickness_um = 1000;  // 1000 optical depths of the forward medium: 100 reduced ones
        s.mu_s_per_mm = 1000 * albedo;
        s.mu_a_per_mm = 1000 * (1 - albedo);
        s.g = g;
        const RT r = run_slab(s, 100'000);
        const double iso =
            theory::semi_infinite_isotropic_albedo(theory::similar_isotropic_albedo(albedo, g), 1.0);
        std::printf("g 0.9, w* %.2f: R %.4f +- %.4f, isotropic similar %.4f (%+.1f %%), %.1f s\n", w_star,
                    r.R.mean, r.R.stderr_, iso, 100 * (r.R.mean / iso - 1), r.seconds);
        EXPECT_LE(std::abs(r.R.mean - iso), bound * iso + 4 * r.R.stderr_) << w_star;
    }
}

// A turbid slab that does not scatter is a clear absorbing plate of its index: the stack of
// plates (one plate, n = 1.5, Fresnel at both faces, s and p), at 0 and 70 deg.
TEST(ValidationTurbid, WithoutScatteringItIsAPlate) {
    for (double theta : {0.0, 70.0}) {
        Slab s;
        s.thickness_um = 200;
        s.mu_s_per_mm = 0;
        s.mu_a_per_mm = 2;  // 0.002 /um
        s.ior = 1.5;
        s.theta_deg = theta;
        const RT r = run_slab(s, 200'000);
        theory::SheetSpec plate;
        plate.layers = 1;
        plate.ior = 1.5;
        plate.thickness_um = 200;
        plate.absorption_per_um = 0.002;
        plate.theta_deg = theta;
        const theory::LayerRT e = theory::stack_of_plates(plate, Polarization::Unpolarized);
        EXPECT_TRUE(test::within(r.R.mean, e.reflectance, r.R.stderr_, 1e-4))
            << theta << ": " << r.R.mean << " vs " << e.reflectance;
        EXPECT_TRUE(test::within(r.T.mean, e.transmittance, r.T.stderr_, 1e-4))
            << theta << ": " << r.T.mean << " vs " << e.transmittance;
    }
}

// The stiff cases: nearly forward and nearly backward scattering, a huge mu_s in a thin slab
// (10^4 optical depths), huge absorption, grazing incidence and a mismatched index -- finite
// answers that conserve energy (R + T + absorbed + lost = 1) with nothing lost; and a
// conservative slab of 10^5 optical depths, whose light would need ~10^10 scatterings to get
// through: the path cap ends the few that try, and reports their energy as lost.
TEST(ValidationTurbid, StiffCasesStayFiniteAndConserveEnergy) {
    struct Case {
        double thickness_um, mu_s, mu_a, g, ior, theta;
        bool may_lose;
    };
    for (const Case& k : {Case{100, 10, 0, 0.999, 1.0, 0, false}, Case{100, 10, 0, -0.999, 1.0, 0, false},
                          Case{10, 1e6, 1e4, 0.5, 1.5, 0, false}, Case{100, 10, 1e6, 0.0, 1.5, 60, false},
                          Case{500, 5, 0, 0.8, 1.4, 89.9, false}, Case{1e5, 1e-3, 0, 0.0, 1.0, 0, false},
                          Case{10, 1e7, 0, 0.0, 1.0, 0, true}}) {
        Slab s;
        s.thickness_um = k.thickness_um;
        s.mu_s_per_mm = k.mu_s;
        s.mu_a_per_mm = k.mu_a;
        s.g = k.g;
        s.ior = k.ior;
        s.theta_deg = k.theta;
        const Report rep = test::run(slab_json(s), k.may_lose ? 500 : 4000);
        const IncidenceResult& i = rep.incidences[0];
        const double R = i.reflectance[0].mean, T = i.transmittance[0].mean, A = i.absorptance[0].mean,
                     L = i.lost[0].mean;
        SCOPED_TRACE(testing::Message()
                     << "mu_s " << k.mu_s << " g " << k.g << " mu_a " << k.mu_a << " theta " << k.theta);
        EXPECT_TRUE(std::isfinite(R) && std::isfinite(T) && std::isfinite(A) && std::isfinite(L));
        EXPECT_NEAR(R + T + A + L, 1.0, 1e-9);
        if (k.may_lose) {
            EXPECT_GT(R, 0.99 - L);  // what is not lost is reflected
            EXPECT_LT(L, 0.02);
        } else {
            EXPECT_EQ(L, 0.0);
        }
        if (k.mu_a == 0 && k.ior == 1.0) {
            EXPECT_EQ(A, 0.0);
        }
    }
}

// A coating over a turbid bulk over flat walls: the components stack, the turbid slab's
// Fresnel faces merge with its neighbours' surfaces, and the sheet's weight counts its solid.
TEST(ValidationTurbid, StacksWithOtherComponents) {
    Json j = slab_json(Slab{});
    j["materials"] = {{"cellulose", {{"ior", 1.55}, {"density_g_cm3", 1.5}}},
                      {"calcite", {{"ior", 1.6}}},
                      {"binder", {{"ior", 1.5}}}};
    j["sample"]["components"] = Json::array(
        {{{"type", "layers"}, {"count", 2}, {"material", "cellulose"}, {"thickness_um", 5}, {"gap_um", 5}},
         {{"type", "turbid"},
          {"thickness_um", 80},
          {"material", "cellulose"},
          {"solid_fraction", 0.5},
          {"mu_s_per_mm", 50},
          {"g", 0.8}},
         {{"type", "coating"},
          {"radius_um", 0.5},
          {"volume_fraction", 0.3},
          {"thickness_um", 5},
          {"pigment", "calcite"},
          {"binder", "binder"},
          {"binder_fill", 0.6}}});
    const Report r = test::run(j, 20000);
    const IncidenceResult& i = r.incidences[0];
    EXPECT_GT(i.reflectance[0].mean, 0.2);
    EXPECT_GT(i.transmittance[0].mean, 0.1);
    EXPECT_NEAR(i.reflectance[0].mean + i.transmittance[0].mean + i.absorptance[0].mean + i.lost[0].mean, 1.0,
                1e-9);
    EXPECT_LT(i.lost[0].mean, 1e-3);  // grazing rays in the walls' air gap hit the wrap cap
    // 2 walls of 5 um and half of 80 um of cellulose at 1.5 g/cm3: 75 g/m2 of it.
    EXPECT_NEAR(r.sheet["by_material"]["cellulose"]["g_m2"].get<double>(), 75.0, 1e-6);
}

}  // namespace
}  // namespace folio
