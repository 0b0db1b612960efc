// Lookup and sampling of tables captured from an analytic BRDF (Lambert + GGX).
#include "folio/brdf_table.h"

#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "folio/log_quantizer.h"
#include "folio/spherical_polygon.h"
#include "support/analytic_table.h"
#include "support/chi2.h"

namespace folio {
namespace {

const test::AnalyticBrdf kBrdf{0.3, 0.4, 0.3, 0.15};  // anisotropic: rougher along MD

// Isotropic and anisotropic tables, read back through the file format (quantised).
const BrdfTable& isotropic_table() {
    static const BrdfTable t = [] {
        const TableData d =
            test::capture_analytic({0.3, 0.4, 0.25, 0.25}, {0, 20, 40, 60, 80}, {0}, 300000, 11);
        const std::vector<uint8_t> bytes = encode_gbrdf(d);
        return BrdfTable(decode_gbrdf(bytes.data(), bytes.size(), "iso"));
    }();
    return t;
}
const BrdfTable& anisotropic_table() {
    static const BrdfTable t = [] {
        const TableData d = test::capture_analytic(kBrdf, {0, 30, 60}, {0, 90, 180, 270}, 150000, 12);
        const std::vector<uint8_t> bytes = encode_gbrdf(d);
        return BrdfTable(decode_gbrdf(bytes.data(), bytes.size(), "aniso"));
    }();
    return t;
}

// The analytic BRDF averaged over a leaf as the capture sees it: cosine-weighted over the part
// of the leaf above the horizon of incidence k, in k's frame (stratified 24 x 24 points).
double facet_average(const BrdfTable& table, const test::AnalyticBrdf& brdf, uint16_t k, int32_t leaf) {
    const TableIncidence& inc = table.data().incidences[k];
    const Vec3 wi = direction_deg(inc.theta_deg, inc.phi_deg);
    const SpecularFrame m = SpecularFrame::reflection(radians(inc.theta_deg), radians(inc.phi_deg));
    const auto& v = table.data().reflection.dome.leaf(leaf).v;
    const double area = spherical_triangle_solid_angle(v[0], v[1], v[2]);
    double num = 0, den = 0;
    constexpr int kN = 24;
    for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) {
            const Vec3 wo =
                m.to_sheet(sample_spherical_triangle(v[0], v[1], v[2], area, (i + 0.5) / kN, (j + 0.5) / kN));
            if (!(wo.z > 0)) continue;
            num += brdf.f(wi, wo) * wo.z;
            den += wo.z;
        }
    return den > 0 ? num / den : 0.0;
}

TEST(BrdfTable, ReproducesTheAnalyticBrdfAtSampledIncidences) {
    for (const BrdfTable* table : {&isotropic_table(), &anisotropic_table()}) {
        const test::AnalyticBrdf brdf =
            table == &isotropic_table() ? test::AnalyticBrdf{0.3, 0.4, 0.25, 0.25} : kBrdf;
        const TaggedDome& d = table->data().reflection;
        int checked = 0, outside = 0;
        double worst = 0;
        for (int32_t l = 0; l < d.dome.leaf_count(); ++l) {
            for (uint32_t e = d.leaf_begin[l]; e < d.leaf_begin[l + 1]; ++e) {
                if (table->projected_solid_angle(d.tag[e], l) < 1e-4) continue;  // slivers at the horizon
                const double expected = facet_average(*table, brdf, d.tag[e], l);
                const double sigma = d.stderr_[e];
                const double tol =
                    4 * sigma + 2 * LogQuantizer::max_relative_error() * expected + 0.01 * expected;
                ++checked;
                if (std::fabs(d.value[e] - expected) > tol) ++outside;
                worst = std::max(worst, std::fabs(d.value[e] - expected) / std::max(sigma, 1e-12));
            }
        }
        std::printf("%s table: %d leaves, %d facet values checked, %d beyond tolerance, worst %.2f sigma\n",
                    table->data().isotropic ? "isotropic" : "anisotropic", d.dome.leaf_count(), checked,
                    outside, worst);
        EXPECT_GT(checked, 200);
        // 4 sigma: at most a handful of facets among hundreds may stray (Gaussian tails, 6e-5 each).
        EXPECT_LE(outside, checked / 500 + 1)
            << outside << " of " << checked << " facets; worst " << worst << " sigma";
    }
}

// The reciprocal lookup keeps each sampled incidence's stored albedo too: its blend alone moved
// up to 5 % of it (the swapped lookup's interpolation across incidences), and the symmetric gains
// (brdf_table.h) take it back to the gains' own noise (the test allows 4 sigma of the check's
// importance sampling + 0.3 %).
TEST(BrdfTable, ReciprocalLookupKeepsTheStoredAlbedo) {
    for (const BrdfTable* direct : {&isotropic_table(), &anisotropic_table()}) {
        const BrdfTable table(direct->data(), "table", TableLookup::Reciprocal);
        double worst = 0;
        for (size_t k = 0; k < table.data().incidences.size(); ++k) {
            const TableIncidence& inc = table.data().incidences[k];
            const Vec3 wi = direction_deg(inc.theta_deg, inc.phi_deg);
            std::mt19937_64 gen(100 + k);  // other exits than the gains'
            std::uniform_real_distribution<double> u(0, 1);
            double sum = 0, sum2 = 0;
            const int n = 40000;
            for (int i = 0; i < n; ++i) {
                const double uc = u(gen), u1 = u(gen), u2 = u(gen);
                const std::optional<ExitSample> s = table.sample_exit(wi, uc, u1, u2);
                if (!s) continue;
                const double x = s->f[0] * s->wo.z / s->pdf;
                sum += x;
                sum2 += x * x;
            }
            const double mean = sum / n, err = std::sqrt((sum2 / n - mean * mean) / (n - 1));
            EXPECT_NEAR(mean, inc.albedo[0], 4 * err + 0.003 * inc.albedo[0]) << "incidence " << k;
            worst = std::max(worst, std::fabs(mean - inc.albedo[0]) / inc.albedo[0]);
        }
        std::printf("reciprocal lookup: albedo within %.2f %% of the stored one\n", 100 * worst);
    }
}

TEST(BrdfTable, IntegralOfFCosIsTheStoredAlbedo) {
    for (const BrdfTable* table : {&isotropic_table(), &anisotropic_table()}) {
        for (size_t k = 0; k < table->data().incidences.size(); ++k) {
            const TableIncidence& inc = table->data().incidences[k];
            const double integral = table->table_albedo(static_cast<uint16_t>(k), 0);
            EXPECT_NEAR(integral, inc.albedo[0],
                        2 * LogQuantizer::max_relative_error() * inc.albedo[0] + 1e-6)
                << "incidence " << k;
            // And by importance sampling with the table's own sample_exit: E[f cos / pdf] = albedo.
            const Vec3 wi = direction_deg(inc.theta_deg, inc.phi_deg);
            std::mt19937_64 gen(k);
            std::uniform_real_distribution<double> u(0, 1);
            double sum = 0, sum2 = 0;
            const int n = 20000;
            for (int i = 0; i < n; ++i) {
                const double uc = u(gen), u1 = u(gen), u2 = u(gen);
                const std::optional<ExitSample> s = table->sample_exit(wi, uc, u1, u2);
                if (!s) continue;
                const double x = s->f[0] * s->wo.z / s->pdf;
                sum += x;
                sum2 += x * x;
            }
            const double mean = sum / n, err = std::sqrt((sum2 / n - mean * mean) / (n - 1));
            EXPECT_NEAR(mean, integral, 4 * err + 1e-9) << "incidence " << k;
        }
    }
}

// Unpolarised Fresnel reflectance from air into n (the Fresnel equations, written out here so
// that this test depends on nothing else).
double fresnel_unpolarized(double cos_i, double n) {
    const double sin_t2 = (1 - cos_i * cos_i) / (n * n), cos_t = std::sqrt(1 - sin_t2);
    const double rs = (cos_i - n * cos_t) / (cos_i + n * cos_t),
                 rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

// A one-wavelength isotropic table sampled at `thetas` whose reflection dome (uniform, `depth`)
// holds reflection(theta_k) in every leaf for incidence k, with standard error 1e-4.
TableData synthetic_table(const std::string& name, const std::vector<double>& thetas, int depth,
                          const std::function<double(double)>& reflection, double albedo,
                          double transmittance) {
    TableData d;
    d.name = name;
    d.isotropic = true;
    d.wavelengths_nm = {550};
    d.max_depth = depth;
    for (double t : thetas) {
        TableIncidence inc;
        inc.theta_deg = t;
        inc.rays = 1000000;
        inc.albedo = {albedo};
        inc.albedo_stderr = {0.001};
        inc.transmittance = {transmittance};
        inc.transmittance_stderr = {transmittance > 0 ? 0.001 : 0.0};
        d.incidences.push_back(inc);
    }
    d.reflection.dome = GeodesicDome(depth);
    const int32_t leaves = d.reflection.dome.leaf_count();
    for (int32_t l = 0; l <= leaves; ++l)
        d.reflection.leaf_begin.push_back(static_cast<uint32_t>(static_cast<size_t>(l) * thetas.size()));
    for (int32_t l = 0; l < leaves; ++l)
        for (size_t k = 0; k < thetas.size(); ++k) {
            d.reflection.tag.push_back(static_cast<uint16_t>(k));
            d.reflection.value.push_back(reflection(thetas[k]));
            d.reflection.stderr_.push_back(1e-4);
        }
    return d;
}

// A table whose every facet holds g(theta_i) = 1 - R(theta_i), the diffuse share of a clear
// n = 1.5 slab: across theta the table must follow Fresnel's convex fall towards grazing
// (the linear blend is 8 % low at 70 deg between 60 and 80), never overshoot, and stay exact
// at the sampled incidences. The cubic in 1 - sqrt(cos theta) misses g by at most 0.9 % (at
// 0.25 deg steps; the test allows 1 %), the same cubic in theta by 4.5 %.
TEST(BrdfTable, InterpolationAcrossThetaFollowsAConvexFresnelFall) {
    const std::vector<double> thetas = {0, 30, 60, 80};
    const auto g = [](double theta_deg) {
        return 1 - fresnel_unpolarized(std::cos(radians(theta_deg)), 1.5);
    };
    const BrdfTable t(synthetic_table("fresnel", thetas, 2, g, 0.5, 0));
    const Vec3 wo = direction_deg(20, 90);
    for (double theta : thetas)
        EXPECT_NEAR(t.f(direction_deg(theta, 0), wo)[0], g(theta), 1e-12) << theta;
    double previous = t.f(direction_deg(0, 0), wo)[0];
    for (double theta = 0.25; theta <= 80; theta += 0.25) {
        const double f = t.f(direction_deg(theta, 0), wo)[0];
        EXPECT_LE(f, previous + 1e-12) << "not monotone at " << theta;  // g falls: so must f
        previous = f;
    }
    for (double theta = 0.25; theta < 80; theta += 0.25) {
        const double f = t.f(direction_deg(theta, 0), wo)[0];
        EXPECT_NEAR(f, g(theta), 0.01 * g(theta)) << theta;
    }
    // The linear blend at 70 deg, for the record: beyond 3 %.
    EXPECT_GT(std::fabs(0.5 * (g(60) + g(80)) - g(70)), 0.03 * g(70));
    // Nearer the truth than the linear blend everywhere between 60 and 80.
    for (double theta = 61; theta < 80; theta += 1) {
        const double f = t.f(direction_deg(theta, 0), wo)[0];
        const double linear = g(60) + (theta - 60) / 20 * (g(80) - g(60));
        EXPECT_LT(std::fabs(f - g(theta)), std::fabs(linear - g(theta))) << theta;
    }
}

// Transmission between sampled incidences keeps its horizon fall-off: a synthetic sheet whose
// BTDF depends on the exit alone, g(wo) = sqrt(-wo.z) (every incidence the same, falling to 0 at
// the horizon), stored as each incidence's exact leaf averages on a depth-4 dome. At the
// interpolated 15/45/70 deg the table, looked up through the warp about the straight-through
// direction, follows g out to 85 deg exits (RMS 0.6-1.5 %, worst 3.3 %); the rigid turn it
// replaced tilts each neighbour's horizon by the incidence spacing (RMS 9-10 %, worst 35-46 %).
TEST(BrdfTable, TransmissionBetweenIncidencesKeepsTheHorizonFallOff) {
    const std::vector<double> thetas = {0, 30, 60, 80};
    const auto g = [](const Vec3& w) { return std::sqrt(std::max(0.0, -w.z)); };
    TableData d = synthetic_table(
        "translucent", thetas, 1, [](double) { return 0.06; }, 0.2, 0.5);
    d.has_transmission = true;
    d.max_depth = 4;
    const size_t K = thetas.size();
    TaggedDome& tr = d.transmission;
    tr.dome = GeodesicDome(4);
    tr.leaf_begin.push_back(0);
    for (int32_t l = 0; l < tr.dome.leaf_count(); ++l) {
        const auto& v = tr.dome.leaf(l).v;
        const double omega = tr.dome.solid_angle(l);
        for (size_t k = 0; k < K; ++k) {
            const SpecularFrame frame = SpecularFrame::transmission(radians(thetas[k]), 0);
            double num = 0, den = 0;
            for (int i = 0; i < 24; ++i)
                for (int j = 0; j < 24; ++j) {
                    const Vec3 w = frame.to_sheet(
                        sample_spherical_triangle(v[0], v[1], v[2], omega, (i + 0.5) / 24, (j + 0.5) / 24));
                    if (!(w.z < 0)) continue;
                    num += g(w) * -w.z;
                    den += -w.z;
                }
            if (!(den > 0)) continue;
            tr.tag.push_back(static_cast<uint16_t>(k));
            tr.value.push_back(num / den);
            tr.stderr_.push_back(1e-5);
        }
        tr.leaf_begin.push_back(static_cast<uint32_t>(tr.tag.size()));
    }
    const BrdfTable t(d, "translucent");
    for (double theta_i : {15.0, 45.0, 70.0}) {
        double sum2 = 0, worst = 0;
        int n = 0;
        for (double theta_o = 5; theta_o <= 85; theta_o += 10)
            for (double phi_o : {0.0, 60.0, 120.0, 180.0, 240.0, 300.0}) {
                const Vec3 wo = -direction_deg(theta_o, phi_o);
                const double f = t.f_transmission(direction_deg(theta_i, 0), wo)[0], truth = g(wo);
                ASSERT_TRUE(std::isfinite(f));
                const double rel = std::fabs(f - truth) / truth;
                sum2 += rel * rel;
                worst = std::max(worst, rel);
                ++n;
            }
        std::printf("transmission at %g deg: RMS %.2f %%, worst %.2f %%\n", theta_i,
                    100 * std::sqrt(sum2 / n), 100 * worst);
        EXPECT_LT(std::sqrt(sum2 / n), 0.03) << theta_i;
        EXPECT_LT(worst, 0.15) << theta_i;
    }
    // Grazing and exactly normal directions, beyond the last sampled theta, through the pole and
    // the horizon: finite, non-negative values, densities and samples.
    for (double theta_i : {0.0, 1e-7, 45.0, 80.0, 85.0, 89.9999, 90.0})
        for (double theta_o : {0.0, 1e-7, 30.0, 89.9999, 90.0})
            for (double phi_o : {0.0, 90.0, 180.0}) {
                const Vec3 wi = direction_deg(theta_i, 10), wo = direction_deg(theta_o, phi_o);
                const double r = t.f(wi, wo)[0], through = t.f_transmission(wi, -wo)[0],
                             pdf = t.exit_pdf(wi, wo);
                EXPECT_TRUE(std::isfinite(r) && r >= 0 && std::isfinite(through) && through >= 0 &&
                            std::isfinite(pdf) && pdf >= 0)
                    << theta_i << " " << theta_o << " " << phi_o;
                const std::optional<ExitSample> s = t.sample_exit(wi, 0.37, theta_o / 90, phi_o / 360);
                if (s) {
                    EXPECT_TRUE(std::isfinite(s->pdf) && s->pdf > 0 && is_finite(s->wo) &&
                                std::isfinite(s->f[0]));
                }
            }
}

// The reported standard error of f between sampled incidences is the spread of f over
// independent captures: 40 seeds of a Lambert + GGX capture, f and f_stderr at interpolated
// incidences and a spread of exits; the ratio of the observed spread to the mean reported error,
// pooled over the points, lies within 15 % of 1 (40 seeds resolve a spread to about 11 % each).
class StandardErrorOverSeeds : public testing::TestWithParam<TableLookup> {};

TEST_P(StandardErrorOverSeeds, BetweenSampledIncidencesIsTheSpreadOverSeeds) {
    const test::AnalyticBrdf brdf;
    const std::vector<double> thetas = {0, 20, 40, 60, 80};
    std::vector<BrdfTable> tables;
    for (uint64_t seed = 1; seed <= 40; ++seed)
        tables.emplace_back(test::capture_analytic(brdf, thetas, {0}, 20000, seed), "seed", GetParam());
    double ratio2 = 0;
    int points = 0;
    for (double theta_i : {10.0, 30.0, 50.0, 70.0})
        for (double theta_o : {10.0, 35.0, 60.0})
            for (double phi_o : {0.0, 90.0}) {
                const Vec3 wi = direction_deg(theta_i, 0), wo = direction_deg(theta_o, phi_o);
                double sum = 0, sum2 = 0, sigma2 = 0;
                for (const BrdfTable& t : tables) {
                    const double f = t.f(wi, wo)[0], s = t.f_stderr(wi, wo)[0];
                    sum += f;
                    sum2 += f * f;
                    sigma2 += s * s;
                }
                const double n = static_cast<double>(tables.size()), mean = sum / n;
                const double spread2 = (sum2 - n * mean * mean) / (n - 1);
                ratio2 += spread2 / (sigma2 / n);
                ++points;
            }
    const double ratio = std::sqrt(ratio2 / points);
    std::printf("observed spread / reported error between sampled incidences: %.3f\n", ratio);
    EXPECT_NEAR(ratio, 1.0, 0.15);
}

INSTANTIATE_TEST_SUITE_P(BrdfTable, StandardErrorOverSeeds,
                         testing::Values(TableLookup::Smooth, TableLookup::Reciprocal),
                         [](const testing::TestParamInfo<TableLookup>& i) {
                             return i.param == TableLookup::Smooth ? "Smooth" : "Reciprocal";
                         });

// The reciprocal lookup (brdf_table.h): where both directions lie inside the sampled thetas'
// inner range, f(wi, wo) == f(wo, wi) to rounding (the shares swap with the pair); it is the
// direct lookup's blend with the swapped one; a sample returns it; a table of s light is looked
// up directly.
TEST(BrdfTable, ReciprocalLookupIsReciprocal) {
    const BrdfTable& direct = isotropic_table();
    const BrdfTable t(direct.data(), "iso", TableLookup::Reciprocal);
    std::mt19937_64 gen(5);
    std::uniform_real_distribution<double> u(0, 1);
    int differ = 0;
    for (int i = 0; i < 2000; ++i) {
        // Thetas 0-75 deg (the last bracket, 60-80, ramps the reciprocal out over 75-80).
        const Vec3 wi = direction_deg(75 * u(gen), 360 * u(gen)),
                   wo = direction_deg(75 * u(gen), 360 * u(gen));
        const double fo = t.f(wi, wo)[0], back = t.f(wo, wi)[0];
        EXPECT_NEAR(fo, back, 1e-12 * std::max(fo, 1e-300));
        // Between the two direct lookups, the cosine of each one's exit weighting it, times the
        // gains that keep each sampled incidence's albedo (near 1: within 3 % here).
        const double a = direct.f(wi, wo)[0], b = direct.f(wo, wi)[0];
        const double gains = t.reciprocal_gain(wi, 0) * t.reciprocal_gain(wo, 0);
        EXPECT_NEAR(fo, gains * (wo.z * a + wi.z * b) / (wi.z + wo.z), 1e-12 * std::max(fo, 1e-300));
        EXPECT_NEAR(gains, 1.0, 0.03);
        if (std::fabs(a - b) > 1e-3 * a) ++differ;
    }
    EXPECT_GT(differ, 1000);  // the direct lookup is not reciprocal by itself
    // A drawn exit carries the reciprocal lookup's f; its density is the direct one's.
    for (double uc : {0.1, 0.5, 0.9}) {
        const Vec3 wi = direction_deg(37, 20);
        const std::optional<ExitSample> smp = t.sample_exit(wi, uc, 0.3, 0.7);
        ASSERT_TRUE(smp);
        EXPECT_DOUBLE_EQ(smp->f[0], t.f(wi, smp->wo)[0]);
        EXPECT_DOUBLE_EQ(smp->pdf, direct.exit_pdf(wi, smp->wo));
        EXPECT_DOUBLE_EQ(t.f_and_exit_pdf(wi, smp->wo).f[0], smp->f[0]);
    }
    // Beyond the last sampled theta the swapped lookup would only repeat it: the direct one alone
    // (with the gains).
    const Vec3 wi = direction_deg(30, 0), grazing = direction_deg(85, 120);
    EXPECT_DOUBLE_EQ(t.f(wi, grazing)[0],
                     t.reciprocal_gain(wi, 0) * t.reciprocal_gain(grazing, 0) * direct.f(wi, grazing)[0]);
    // s light: its reciprocal is another channel.
    TableData s_light = direct.data();
    s_light.polarization = Polarization::S;
    const BrdfTable s_direct(s_light, "s"), s_table(s_light, "s", TableLookup::Reciprocal);
    EXPECT_EQ(s_table.f(direction_deg(20, 0), direction_deg(50, 100))[0],
              s_direct.f(direction_deg(20, 0), direction_deg(50, 100))[0]);
}

TEST(BrdfTable, ExactAtSampledIncidencesContinuousAndSeamless) {
    const BrdfTable& t = anisotropic_table();
    Spectrum f0, f1, f2;
    // At a sampled incidence the lookup is that incidence's reconstruction at M_k wo.
    const Vec3 wi = direction_deg(30, 90), wo = direction_deg(40, 250);
    BrdfTable::Neighbour n[4];
    ASSERT_EQ(t.neighbours(wi, n), 1);
    EXPECT_DOUBLE_EQ(n[0].weight, 1.0);
    f0 = t.f(wi, wo);
    const Vec3 v = t.dome_direction(wi, wo);
    const int32_t leaf = t.data().reflection.dome.locate(v);
    EXPECT_EQ(f0[0], t.reflection().value(n[0].incidence, t.reflection().point(leaf, v), 0));
    // ... which, looking up the stored averages, is the leaf's stored value.
    const BrdfTable stored(t.data(), "anisotropic", TableLookup::Facets);
    const int64_t e = t.data().reflection.find(leaf, n[0].incidence);
    ASSERT_GE(e, 0);
    EXPECT_EQ(stored.f(wi, wo)[0], t.data().reflection.value[static_cast<size_t>(e)]);
    // Weights: non-negative, summing to 1, for arbitrary incidences.
    std::mt19937_64 gen(3);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 w = direction_deg(89.9 * u(gen), 360 * u(gen));
        const int c = t.neighbours(w, n);
        double s = 0;
        for (int k = 0; k < c; ++k) {
            EXPECT_GE(n[k].weight, 0.0);
            s += n[k].weight;
        }
        EXPECT_NEAR(s, 1.0, 1e-12);
    }
    // No seam at phi = 0 / 360: the same directions either side of it.
    f1 = t.f(direction_deg(45, 359.9999), direction_deg(45, 179.9999));
    f2 = t.f(direction_deg(45, 0.0001), direction_deg(45, 180.0001));
    EXPECT_NEAR(f1[0], f2[0], 1e-3 * f1[0]);
    // No pole artefact: at normal incidence the phi of wi does not matter.
    for (double phi : {0.0, 33.0, 90.0, 271.0}) {
        f1 = t.f(direction_deg(0, phi), direction_deg(35, 60));
        f2 = t.f(direction_deg(0, 0), direction_deg(35, 60));
        EXPECT_DOUBLE_EQ(f1[0], f2[0]) << phi;
    }
    // Continuous in wi: approaching a sampled theta from either side.
    f1 = t.f(direction_deg(30 - 1e-7, 10), direction_deg(50, 200));
    f2 = t.f(direction_deg(30 + 1e-7, 10), direction_deg(50, 200));
    EXPECT_NEAR(f1[0], f2[0], 1e-4 * std::max(f1[0], 1e-9));
}

TEST(BrdfTable, SamplingMatchesPdfChiSquare) {
    // Cells finer than the leaves: each leaf's four children (split at its edges' arc midpoints)
    // as seen from the query, clipped to the sheet's upper hemisphere. The pdf varies inside a
    // leaf (the continuous reconstruction), so each cell's expected count integrates it over the
    // clipped cell: 6 x 6 stratified uniform directions per spherical triangle of its fan.
    // Sampled and interpolated incidences; the stored-average lookup too.
    struct Case {
        const BrdfTable* table;
        Vec3 wi;
    };
    static const BrdfTable facets(isotropic_table().data(), "isotropic", TableLookup::Facets);
    const std::vector<Case> cases = {{&isotropic_table(), direction_deg(40, 0)},
                                     {&isotropic_table(), direction_deg(53, 117)},
                                     {&isotropic_table(), direction_deg(0, 0)},
                                     {&isotropic_table(), direction_deg(85, 10)},
                                     {&anisotropic_table(), direction_deg(30, 90)},
                                     {&anisotropic_table(), direction_deg(47, 222)},
                                     {&facets, direction_deg(53, 117)}};
    const double alpha = test::sidak(0.01, static_cast<int>(cases.size()));
    for (const Case& c : cases) {
        const BrdfTable& t = *c.table;
        const GeodesicDome& dome = t.data().reflection.dome;
        const Vec3 n = t.dome_normal(c.wi);
        const int samples = 200000;
        const auto children = [&](int32_t l) {
            const auto& v = dome.leaf(l).v;
            const Vec3 m01 = normalize(v[0] + v[1]), m12 = normalize(v[1] + v[2]),
                       m20 = normalize(v[2] + v[0]);
            return std::array<std::array<Vec3, 3>, 4>{
                std::array<Vec3, 3>{v[0], m01, m20}, std::array<Vec3, 3>{m01, v[1], m12},
                std::array<Vec3, 3>{m20, m12, v[2]}, std::array<Vec3, 3>{m01, m12, m20}};
        };
        const size_t cells = static_cast<size_t>(dome.leaf_count()) * 4;
        std::vector<double> observed(cells, 0), expected(cells, 0);
        double total_probability = 0;
        for (int32_t l = 0; l < dome.leaf_count(); ++l) {
            const auto kids = children(l);
            for (size_t q = 0; q < 4; ++q) {
                const std::vector<Vec3> above = clip_to_hemisphere({kids[q][0], kids[q][1], kids[q][2]}, n);
                double integral = 0;
                for (size_t i = 1; i + 1 < above.size(); ++i) {
                    const double area = spherical_triangle_solid_angle(above[0], above[i], above[i + 1]);
                    if (!(area > 0)) continue;
                    for (int a = 0; a < 6; ++a)
                        for (int b = 0; b < 6; ++b) {
                            const Vec3 v = sample_spherical_triangle(above[0], above[i], above[i + 1], area,
                                                                     (a + 0.5) / 6, (b + 0.5) / 6);
                            const Vec3 wo = t.sheet_direction(c.wi, v);
                            if (wo.z > 0) integral += t.exit_pdf(c.wi, wo) * area / 36;
                        }
                }
                expected[static_cast<size_t>(l) * 4 + q] = integral * samples;
                total_probability += integral;
            }
        }
        std::mt19937_64 gen(17);
        std::uniform_real_distribution<double> u(0, 1);
        int failures = 0;
        for (int i = 0; i < samples; ++i) {
            const double uc = u(gen), u1 = u(gen), u2 = u(gen);
            const std::optional<ExitSample> s = t.sample_exit(c.wi, uc, u1, u2);
            if (!s) {
                ++failures;
                continue;
            }
            ASSERT_TRUE(is_finite(s->wo));
            ASSERT_EQ(t.exit_pdf(c.wi, s->wo), s->pdf);  // exit_pdf(sample.wo) == sample.pdf
            const Vec3 v = t.dome_direction(c.wi, s->wo);
            const int32_t l = dome.locate(v);
            const auto kids = children(l);
            size_t q = 3;
            for (size_t k = 0; k < 3; ++k) {
                const auto b = spherical_barycentric(v, kids[k]);
                if (b[0] >= 0 && b[1] >= 0 && b[2] >= 0) q = k;
            }
            observed[static_cast<size_t>(l) * 4 + q] += 1;
        }
        // The pdf integrates to the probability of a valid sample (to the quadrature's accuracy).
        EXPECT_LE(total_probability, 1.0 + 2e-3);
        EXPECT_NEAR(total_probability, 1.0 - static_cast<double>(failures) / samples, 0.005);
        const test::Chi2Result r = test::chi2_test(observed, expected);
        std::printf("chi2: %d dof, statistic %.1f, p %.3f, %d failed samples\n", r.dof, r.statistic,
                    r.p_value, failures);
        EXPECT_GT(r.p_value, alpha) << "wi " << c.wi.x << "," << c.wi.y << "," << c.wi.z << ": chi2 "
                                    << r.statistic << " dof " << r.dof;
    }
}

TEST(BrdfTable, StiffDirectionsGiveFiniteValues) {
    const BrdfTable reciprocal(isotropic_table().data(), "iso", TableLookup::Reciprocal);
    for (const BrdfTable* table : {&isotropic_table(), &reciprocal}) {
        const BrdfTable& t = *table;
        Spectrum f, s;
        for (const Vec3& wi : {direction_deg(0, 0), direction_deg(89.9, 0), direction_deg(89.9999999, 45),
                               direction_deg(37, 359.9999999)}) {
            for (const Vec3& wo : {mirror_direction(wi), wi, direction_deg(90, 10),
                                   direction_deg(89.9999, 180), direction_deg(0, 0), Vec3{0, 0, -1}}) {
                f = t.f(wi, wo);
                s = t.f_stderr(wi, wo);
                const double p = t.exit_pdf(wi, wo);
                EXPECT_TRUE(std::isfinite(f[0]) && f[0] >= 0);
                EXPECT_TRUE(std::isfinite(s[0]) && s[0] >= 0);
                EXPECT_TRUE(std::isfinite(p) && p >= 0);
            }
            for (double uc : {0.0, 0.5, 0.9999999999}) {
                if (const std::optional<ExitSample> smp = t.sample_exit(wi, uc, 0.9999999999, 0.0)) {
                    EXPECT_TRUE(is_finite(smp->wo) && std::isfinite(smp->pdf) && smp->pdf > 0 &&
                                std::isfinite(smp->f[0]) && smp->f[0] >= 0);
                }
            }
        }
        // Below the sheet: zero.
        f = t.f(direction_deg(30, 0), Vec3{0, 0, -1});
        EXPECT_EQ(f[0], 0.0);
    }
}

}  // namespace
}  // namespace folio
