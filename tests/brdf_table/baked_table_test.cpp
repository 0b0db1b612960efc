// The baked lookup a renderer uses (baked_table.h): exact at its nodes, as close to the truth as
// the table it bakes, sampling its own density, spikes answered by the table, and finite
// everywhere.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "folio/baked_table.h"
#include "folio/error.h"
#include "folio/table_bsdf.h"
#include "support/analytic_table.h"
#include "support/bsdf_checks.h"
#include "support/chi2.h"

namespace folio {
namespace {

std::shared_ptr<const BrdfTable> anisotropic_table() {
    static const auto t = std::make_shared<const BrdfTable>(
        test::capture_analytic({0.3, 0.4, 0.3, 0.12}, {0, 15, 30, 45, 60, 75}, {0, 90, 180, 270}, 100000, 5));
    return t;
}

/// Its bake at the default resolution (baked once: the tests share it).
const BakedTable& anisotropic_baked() {
    static const BakedTable b(anisotropic_table(), {}, 2);
    return b;
}

/// A unit direction from (theta, phi) in degrees, below the sheet for theta > 90.
Vec3 dir(double theta, double phi) {
    return direction_deg(theta, phi);
}

// At a sampled incidence and the exit of a grid node the bake returns what the table returns
// (float precision): the nodes are the table's own values, the sampled thetas among the nodes.
TEST(BakedTable, IsTheTableAtItsNodes) {
    const auto t = anisotropic_table();
    const BakeResolution res;
    const BakedTable& b = anisotropic_baked();
    for (double theta_i : {0.0, 30.0, 60.0})
        for (double phi_i : {90.0, 180.0}) {
            const double ti = radians(theta_i), pi = radians(phi_i);
            for (int ring : {3, 10, 20, 30, 60, 90})
                for (int k = 0; k < res.azimuths; k += 13) {
                    // The node's v' (baked_table.h): rho of the ring, the azimuth of the
                    // pseudo-angle 4 k / azimuths.
                    const double rho = BakedTable::ring_angle(ring, res.rings);
                    const double z = std::cos(rho), sr = std::sin(rho);
                    const double p = 4.0 * k / res.azimuths, f = p - std::floor(p);
                    const int q = static_cast<int>(p);
                    double ax = q == 0 ? 1 - f : q == 1 ? -f : q == 2 ? f - 1 : f;
                    double ay = q == 0 ? f : q == 1 ? 1 - f : q == 2 ? -f : f - 1;
                    const double n = std::hypot(ax, ay);
                    ax /= n;
                    ay /= n;
                    const Vec3 v{sr * ax, sr * ay, z};
                    // wo = R_z(phi) R_y(-theta) v
                    const double a = std::cos(ti) * v.x - std::sin(ti) * v.z;
                    const Vec3 wo{std::cos(pi) * a - std::sin(pi) * v.y,
                                  std::sin(pi) * a + std::cos(pi) * v.y,
                                  std::sin(ti) * v.x + std::cos(ti) * v.z};
                    if (!(wo.z > 0.02)) continue;
                    const Vec3 wi = dir(theta_i, phi_i);
                    const double exact = t->f(wi, wo)[0], baked = b.f(wi, wo)[0];
                    EXPECT_NEAR(baked, exact, 2e-5 * exact + 1e-7)
                        << "theta_i " << theta_i << " phi_i " << phi_i << " ring " << ring << " azimuth "
                        << k;
                }
        }
}

/// The RMS relative difference of f from ref (two functions of (wi, wo)) at 10^4 random pairs, wi
/// below 75 deg and wo below 80 deg.
template <class R, class F> double rms_relative(const R& ref, const F& f) {
    Rng rng(9, 2);
    double sum = 0;
    const int n = 10000;
    for (int i = 0; i < n; ++i) {
        const double ci = std::cos(radians(75.0)) + (1 - std::cos(radians(75.0))) * rng.uniform();
        const double co = std::cos(radians(80.0)) + (1 - std::cos(radians(80.0))) * rng.uniform();
        const Vec3 wi = spherical_direction(std::acos(ci), 2 * kPi * rng.uniform());
        const Vec3 wo = spherical_direction(std::acos(co), 2 * kPi * rng.uniform());
        const double truth = ref(wi, wo), rel = (f(wi, wo) - truth) / truth;
        sum += rel * rel;
    }
    return std::sqrt(sum / n);
}

// A renderer bakes the reciprocal lookup (kBakedLookup): of an isotropic table its bake is the
// closer to the truth (5 incidences, 30 000 rays: measured 5.9 % against the smooth one's 8.2 %
// RMS); of an anisotropic one it keeps less of the blend's gain, the swapped lookup not following
// the bake's weights across the sampled azimuths, and is as close as the smooth one's bake
// (31.0 % against 31.1 %; the test allows 1 % more; the reciprocal table itself 28.2 %).
TEST(BakedTable, BakesTheReciprocalLookup) {
    EXPECT_EQ(kBakedLookup, TableLookup::Reciprocal);
    const test::AnalyticBrdf aniso{0.3, 0.4, 0.3, 0.12}, iso{};
    const TableData iso_data = test::capture_analytic(iso, {0, 20, 40, 60, 80}, {0}, 30000, 11);
    const TableData& aniso_data = anisotropic_table()->data();
    for (const TableData* d : {&iso_data, &aniso_data}) {
        const test::AnalyticBrdf& brdf = d == &iso_data ? iso : aniso;
        double baked_rms[2];
        for (int i = 0; i < 2; ++i) {
            const auto t = std::make_shared<const BrdfTable>(
                *d, "table", i == 0 ? TableLookup::Smooth : TableLookup::Reciprocal);
            const BakedTable b(t, {}, 2);
            baked_rms[i] = rms_relative([&](const Vec3& wi, const Vec3& wo) { return brdf.f(wi, wo); },
                                        [&](const Vec3& wi, const Vec3& wo) { return b.f(wi, wo)[0]; });
        }
        std::printf("%s: baked smooth %.4f, baked reciprocal %.4f\n",
                    d == &iso_data ? "isotropic" : "anisotropic", baked_rms[0], baked_rms[1]);
        EXPECT_LT(baked_rms[1], d == &iso_data ? 0.8 * baked_rms[0] : 1.01 * baked_rms[0]);
    }
}

// Against the analytic BRDF the bake is as good as the table it bakes, at random pairs (the
// grid's bilinear cells even smooth some of the facets' noise): within 5 % (relative) of the
// table's own RMS error, isotropic and anisotropic.
TEST(BakedTable, IsAsCloseToTheTruthAsTheTable) {
    const test::AnalyticBrdf aniso{0.3, 0.4, 0.3, 0.12}, iso{};
    const auto iso_table = std::make_shared<const BrdfTable>(
        test::capture_analytic(iso, {0, 10, 20, 30, 40, 50, 60, 70, 80}, {0}, 100000, 11));
    struct Case {
        std::shared_ptr<const BrdfTable> table;
        test::AnalyticBrdf brdf;
        const char* name;
    };
    const BakedTable iso_baked(iso_table, {}, 2);
    for (const Case& c :
         {Case{anisotropic_table(), aniso, "anisotropic"}, Case{iso_table, iso, "isotropic"}}) {
        const BakedTable& b = c.table == iso_table ? iso_baked : anisotropic_baked();
        const auto truth = [&](const Vec3& wi, const Vec3& wo) { return c.brdf.f(wi, wo); };
        const auto table = [&](const Vec3& wi, const Vec3& wo) { return c.table->f(wi, wo)[0]; };
        const auto baked = [&](const Vec3& wi, const Vec3& wo) { return b.f(wi, wo)[0]; };
        const double table_rms = rms_relative(truth, table), baked_rms = rms_relative(truth, baked);
        EXPECT_LT(baked_rms, 1.05 * table_rms)
            << c.name << ": table " << table_rms << ", baked " << baked_rms;
        // The two differ by what the grid cannot follow inside a facet, well below either's error.
        EXPECT_LT(rms_relative(table, baked), 0.6 * table_rms) << c.name;
    }
}

// A mirror spike (GGX of roughness 0.002): the leaf at the mirror holds a bump 10^4 times the
// diffuse level, which bilinear cells across its edge would smear over their neighbours (300-870
// times the table's value just outside the leaf, measured without the marks). Those cells are
// answered by the table: outside the mirror's leaf the bake stays within 2x the table's value
// of it (the marks' rule is 1x at 16 points of each cell), and at the mirror it is the table's.
TEST(BakedTable, AnswersSpikesFromTheTable) {
    const test::AnalyticBrdf spike{0.3, 0.5, 0.002, 0.002};
    const auto t =
        std::make_shared<const BrdfTable>(test::capture_analytic(spike, {0, 20, 40, 60, 80}, {0}, 100000, 3));
    const BakedTable b(t, {}, 2);
    EXPECT_GT(b.table_share(), 0.0);
    EXPECT_LT(b.table_share(), 0.05);
    const GeodesicDome& dome = t->data().reflection.dome;
    const int32_t mirror_leaf = dome.locate({0, 0, 1});
    for (double theta_i : {0.0, 20.0, 33.0, 60.0}) {
        const Vec3 wi = dir(theta_i, 0);
        double worst = 0;
        for (double off = -15; off <= 15; off += 0.1)
            for (double across : {0.0, 1.0, 4.0}) {
                const Vec3 wo = normalize(in_plane_exit_direction(0, theta_i + off) +
                                          Vec3{0, std::sin(radians(across)), 0});
                if (wo.z < 0.05 || dome.locate(t->dome_direction(wi, wo)) == mirror_leaf) continue;
                const double exact = t->f(wi, wo)[0];
                worst = std::max(worst, std::fabs(b.f(wi, wo)[0] - exact) / exact);
            }
        EXPECT_LT(worst, 2.0) << "theta_i " << theta_i;
        const double peak = t->f(wi, mirror_direction(wi))[0];
        EXPECT_NEAR(b.f(wi, mirror_direction(wi))[0], peak, 1e-3 * peak) << "theta_i " << theta_i;
    }
}

// Sampling: the chi-square of the drawn directions against the bake's own pdf over the sphere,
// each sample's pdf and f those of eval, and the sampled albedo that of the table (reflection
// and transmission, both sides of a two-sided sheet).
TEST(BakedTable, SamplesItsOwnDensity) {
    const TableData d = test::capture_translucent(0.5, 0.3, 0.2, {0, 20, 40, 60, 80}, 100000, 7);
    const auto table = std::make_shared<const BrdfTable>(d);
    const auto baked = std::make_shared<const BakedTable>(table, BakeResolution{}, 2);
    ASSERT_NE(baked->back(), nullptr);
    const TableBsdf front(baked, baked.get()), back(baked, baked->back());
    const double alpha = test::sidak(0.01, 6);
    for (const TableBsdf* b : {&front, &back})
        for (double theta : {0.0, 40.0, 80.0}) {
            const Vec3 v = dir(theta, 30);
            const test::Chi2Result r =
                test::bsdf_sampling_chi2(*b, v, 100000, static_cast<uint64_t>(theta) + 1);
            EXPECT_GT(r.p_value, alpha) << "theta " << theta;
            const test::SampledAlbedo a =
                test::sampled_albedo(*b, v, 100000, 13, static_cast<uint64_t>(theta));
            const TableData& side = b == &front ? d : *d.back;
            const TableIncidence& inc = side.incidences[static_cast<size_t>(theta / 20)];
            EXPECT_NEAR(a.mean, inc.albedo[0] + inc.transmittance[0], 4 * a.stderr_ + 0.01)
                << "theta " << theta;
        }
    // The glossy anisotropic table: every sample's pdf and f are eval's.
    const BakedTable& g = anisotropic_baked();
    Rng rng(4, 5);
    int drawn = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 wi = dir(85 * rng.uniform(), 360 * rng.uniform());
        const std::optional<ExitSample> s = g.sample_scatter(wi, rng.uniform(), rng.uniform(), rng.uniform());
        if (!s) continue;
        ++drawn;
        const BsdfEval e = g.scatter_eval(wi, s->wo);
        ASSERT_NEAR(e.pdf, s->pdf, 1e-9 * s->pdf);
        ASSERT_EQ(e.f[0], s->f[0]);
    }
    EXPECT_GT(drawn, 18000);
}

// Normal and grazing incidences and exits, the exact mirror, the horizon, the far side, and
// directions off the unit sphere by rounding: finite and non-negative, 0 where nothing is.
TEST(BakedTable, IsFiniteEverywhere) {
    const TableData d = test::capture_translucent(0.5, 0.3, 0.2, {0, 30, 60, 80}, 20000, 2);
    const BakedTable b(std::make_shared<const BrdfTable>(d), {}, 2);
    const BakedTable& g = anisotropic_baked();
    const Vec3 dirs[] = {{0, 0, 1},
                         {0, 0, -1},
                         {1, 0, 0},
                         {0, -1, 0},
                         dir(89.999, 10),
                         dir(90.001, 10),
                         dir(45, 0),
                         dir(45, 180),
                         dir(0.001, 33),
                         dir(179.999, 3),
                         Vec3{0.6, 0.8, 1e-300},
                         Vec3{1e-300, 0, 1},
                         Vec3{0.57735027, 0.57735027, 0.57735028}};
    for (const BakedTable* t : {&b, &g})
        for (const Vec3& wi : dirs)
            for (const Vec3& wo : dirs) {
                for (const Spectrum& f : {t->f(wi, wo), t->f_transmission(wi, wo)})
                    for (int l = 0; l < f.n; ++l)
                        ASSERT_TRUE(std::isfinite(f[l]) && f[l] >= 0);
                const BsdfEval e = t->scatter_eval(wi, wo);
                ASSERT_TRUE(std::isfinite(e.pdf) && e.pdf >= 0);
                ASSERT_TRUE(std::isfinite(t->transmitted_share(wi)));
                for (double u : {0.0, 0.5, 0.999999}) {
                    const std::optional<ExitSample> s = t->sample_scatter(wi, u, u, 1 - u);
                    if (!s) continue;
                    ASSERT_TRUE(std::isfinite(s->pdf) && s->pdf > 0);
                    ASSERT_TRUE(std::isfinite(s->wo.x) && std::isfinite(s->wo.y) && std::isfinite(s->wo.z));
                }
            }
    EXPECT_EQ(b.f(dir(30, 0), dir(120, 0))[0], 0.0);               // reflection below the sheet
    EXPECT_EQ(g.f_transmission(dir(30, 0), dir(120, 0))[0], 0.0);  // no transmission dome
    EXPECT_GT(b.f_transmission(dir(30, 0), dir(120, 0))[0], 0.0);
}

TEST(BakedTable, RefusesAResolutionItCannotInterpolateOn) {
    EXPECT_THROW(BakedTable(anisotropic_table(), BakeResolution{1, 64, 128}), Error);
    EXPECT_THROW(BakedTable(anisotropic_table(), BakeResolution{32, 2, 128}), Error);
    EXPECT_THROW(BakedTable(anisotropic_table(), BakeResolution{32, 64, 4}), Error);
    EXPECT_THROW(BakedTable(nullptr), Error);
}

}  // namespace
}  // namespace folio
