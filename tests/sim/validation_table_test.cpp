// The captured table against a closed form: a clear, non-absorbing slab on the white backing
// (theory/clear_slab.h) at sampled and interpolated incidences, in and off the plane of incidence,
// always against the truth at the query's own incidence.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/baked_table.h"
#include "folio/brdf_table.h"
#include "folio/rng.h"
#include "folio/spherical_polygon.h"
#include "folio/table_check.h"
#include "folio/theory/clear_slab.h"
#include "support/models.h"
#include "support/slab_slice.h"

namespace folio {
namespace {

const theory::ClearSlabOnWhite kSlab(1.5);

/// The slab captured at 0/30/60/80 deg (a grazing incidence, where interpolation across theta is
/// hardest) with `rays` rays per incidence.
TableData slab_capture(int64_t rays) {
    ModelSpec m = load_model(std::string(FOLIO_SOURCE_DIR) + "/assets/models/slab-on-white.model.json");
    m.theta_deg = {0, 30, 60, 80};
    SimOptions o;
    o.rays = rays;
    o.threads = 2;
    o.capture_table = true;
    return *simulate(m, o).table;
}

/// The slab as folio_table_accuracy captures it, 10^6 rays per incidence (once for the tests).
const TableData& slab_million() {
    static const TableData data = slab_capture(1000000);
    return data;
}

const BrdfTable& slab_table() {
    static const BrdfTable table = [] {
        const std::vector<uint8_t> bytes = encode_gbrdf(slab_capture(300000));
        return BrdfTable(decode_gbrdf(bytes.data(), bytes.size(), "slab"));
    }();
    return table;
}

// The closed form at the query's own incidence over the leaf in which the table looks wo up
// (the leaf of M_q wo, seen from the query): its cosine-weighted mean -- what a facet holding
// the truth at this incidence would store -- and its range over the leaf. `resolved` is false
// when the leaf expects fewer than 30 rays: too few for the normal approximation behind a
// 4-sigma test (slivers at the horizon).
struct LeafTruth {
    double mean = 0, lo = 0, hi = 0;
    bool specular = false, resolved = true;
};

LeafTruth closed_form_over_leaf(const BrdfTable& t, const Vec3& wi, const Vec3& wo) {
    const GeodesicDome& dome = t.data().reflection.dome;
    const int32_t leaf = dome.locate(t.dome_direction(wi, wo));
    LeafTruth r;
    r.specular = leaf == dome.locate({0, 0, 1});
    const auto& v = dome.leaf(leaf).v;
    const double area = spherical_triangle_solid_angle(v[0], v[1], v[2]);
    const double theta_i = theta_of(wi);
    // Stratified quadrature; finer where only a sliver of the leaf is above the horizon.
    double num = 0, den = 0;
    int points = 0;
    for (int kN = 20, above = 0; kN <= 160 && above < 200; kN *= 2) {
        num = den = 0;
        above = 0;
        points = kN * kN;
        r.lo = 1e300;
        r.hi = 0;
        for (int i = 0; i < kN; ++i)
            for (int j = 0; j < kN; ++j) {
                const Vec3 w = t.sheet_direction(
                    wi, sample_spherical_triangle(v[0], v[1], v[2], area, (i + 0.5) / kN, (j + 0.5) / kN));
                if (!(w.z > 0)) continue;
                const double f = kSlab.diffuse_brdf(theta_i, theta_of(w), Polarization::Unpolarized);
                num += f * w.z;
                den += w.z;
                r.lo = std::min(r.lo, f);
                r.hi = std::max(r.hi, f);
                ++above;
            }
    }
    r.mean = den > 0 ? num / den : 0;
    // Expected rays in the leaf: N f Omega_p, Omega_p = the leaf's projected solid angle.
    const double omega_p = area * den / points;
    r.resolved = den > 0 && r.mean * omega_p * static_cast<double>(t.data().incidences.front().rays) >= 30;
    return r;
}

TEST(ValidationTable, ClearSlabOnWhiteBackingAlbedoIsOne) {
    const BrdfTable& t = slab_table();
    for (size_t k = 0; k < t.data().incidences.size(); ++k) {
        EXPECT_NEAR(t.data().incidences[k].albedo[0], 1.0, 1e-9);
        EXPECT_NEAR(t.table_albedo(static_cast<uint16_t>(k), 0), 1.0, 2e-3);
    }
}

// The table at 300 000 rays per incidence against the closed form at the query itself, sampled
// (0/30/60/80) and interpolated (15/45/70) incidences, exits 5-85 deg at 30 deg azimuth steps.
// The default lookup: RMS below 6 %, at most 1 % of the values beyond 4 sigma + 3 % (measured: 6
// of 1496, RMS 5.3 %, at 65-85 deg exits and mostly at phi_i 140; 7 of 1499 before the horizon
// band of table_builder.h refined) and none beyond 4 sigma + 15 % (measured 4 sigma + 12.4 %).
// The reciprocal lookup: the same bounds, RMS below 5.2 % (measured 5.1 %, 4 values beyond
// 4 sigma + 3 %). The mirror leaf (a delta there; for the reciprocal
// lookup either pair's) and leaves too few rays reach for a normal error (slivers at the horizon) are left
// out.
struct ClosedFormComparison {
    int checked = 0, outside = 0;
    double rms = 0;
};

ClosedFormComparison compare_with_closed_form(const BrdfTable& t, const BakedTable* baked = nullptr) {
    ClosedFormComparison c;
    double worst = 0, sum_rel2 = 0, beyond = 0;
    const int32_t mirror = t.data().reflection.dome.locate({0, 0, 1});
    for (double theta_i : {0.0, 30.0, 60.0, 80.0, 15.0, 45.0, 70.0}) {  // sampled, then interpolated
        for (double phi_i : {0.0, 140.0}) {
            const Vec3 wi = direction_deg(theta_i, phi_i);
            for (double theta_o = 5; theta_o < 86; theta_o += 10) {
                for (double phi_o = 0; phi_o < 360; phi_o += 30) {
                    // f against the closed form at (wi, wo) itself, within 4 sigma + 3 %: the
                    // reconstruction is continuous over the dome and across theta.
                    const Vec3 wo = direction_deg(theta_o, phi_o);
                    const LeafTruth truth = closed_form_over_leaf(t, wi, wo);
                    if (truth.specular || !truth.resolved) continue;
                    if (t.lookup() == TableLookup::Reciprocal &&
                        t.data().reflection.dome.locate(t.dome_direction(wo, wi)) == mirror)
                        continue;
                    const double f = baked ? baked->f(wi, wo)[0] : t.f(wi, wo)[0], s = t.f_stderr(wi, wo)[0];
                    const double point =
                        kSlab.diffuse_brdf(radians(theta_i), radians(theta_o), Polarization::Unpolarized);
                    ++c.checked;
                    const double dev = std::fabs(f - point);
                    worst = std::max(worst, dev / s);
                    sum_rel2 += (dev / point) * (dev / point);
                    beyond = std::max(beyond, (dev - 4 * s) / point);
                    if (dev > 4 * s + 0.03 * point) {
                        ++c.outside;
                        std::printf("beyond 4 sigma + 3 %%: wi %g,%g wo %g,%g: table %.4f +- %.4f, closed "
                                    "form %.4f\n",
                                    theta_i, phi_i, theta_o, phi_o, f, s, point);
                    }
                    EXPECT_LE(dev, 4 * s + 0.15 * point)
                        << "wi " << theta_i << "," << phi_i << " wo " << theta_o << "," << phi_o;
                }
            }
        }
    }
    c.rms = std::sqrt(sum_rel2 / c.checked);
    std::printf("clear slab on white: %d table values, %d beyond 4 sigma + 3 %%, worst %.2f sigma (4 sigma + "
                "%.1f %%), RMS %.2f %%\n",
                c.checked, c.outside, worst, 100 * beyond, 100 * c.rms);
    return c;
}

TEST(ValidationTable, ClearSlabOnWhiteBackingMatchesTheClosedForm) {
    const ClosedFormComparison c = compare_with_closed_form(slab_table());
    EXPECT_GT(c.checked, 1400);
    EXPECT_LE(c.outside, c.checked / 100);  // at most 1 % beyond 4 sigma + 3 %, all within 4 sigma + 15 %
    EXPECT_LT(c.rms, 0.06);
}

TEST(ValidationTable, ReciprocalLookupMatchesTheClosedForm) {
    const BrdfTable t(slab_table().data(), "slab", TableLookup::Reciprocal);
    const ClosedFormComparison c = compare_with_closed_form(t);
    EXPECT_GT(c.checked, 1300);
    EXPECT_LE(c.outside, c.checked / 100);
    EXPECT_LT(c.rms, 0.052);
}

// What a renderer looks up, the bake of either lookup (baked_table.h), against the same closed
// form at the same points with the table's own errors: the same bounds (measured: RMS 4.8 % and
// 4.6 %, 5 and 3 values beyond 4 sigma + 3 %, against the tables' 5.3 % and 5.1 %, 6 and 4).
TEST(ValidationTable, BakedLookupMatchesTheClosedForm) {
    for (TableLookup lookup : {TableLookup::Smooth, TableLookup::Reciprocal}) {
        const auto t = std::make_shared<const BrdfTable>(slab_table().data(), "slab", lookup);
        const BakedTable b(t);
        const ClosedFormComparison c = compare_with_closed_form(*t, &b);
        EXPECT_GT(c.checked, 1300);
        EXPECT_LE(c.outside, c.checked / 100);
        EXPECT_LT(c.rms, lookup == TableLookup::Smooth ? 0.06 : 0.052);
    }
}

// A quick capture (30 000 rays per incidence, 0/30/60/80 deg) at 10^4 random direction pairs
// below 80 deg against the closed form at the pair: RMS relative error 4.2 % with the default
// lookup (the test allows 4.4 %), 2.7 % with the reciprocal one (allowed 3 %; 4.4 % and 3.4 % with
// the cubic across theta in theta itself); baked (baked_table.h) 3.9 % and 2.6 % (allowed 4.2 %
// and 3 %). The pairs whose lookup holds the mirror spike (a delta there) are left out.
TEST(ValidationTable, QuickCaptureAtRandomPairs) {
    const TableData d = slab_capture(30000);
    const auto smooth_table = std::make_shared<const BrdfTable>(d, "slab");
    const auto reciprocal_table = std::make_shared<const BrdfTable>(d, "slab", TableLookup::Reciprocal);
    const BrdfTable &smooth = *smooth_table, &reciprocal = *reciprocal_table;
    const BakedTable smooth_baked(smooth_table), reciprocal_baked(reciprocal_table);
    const GeodesicDome& dome = d.reflection.dome;
    const int32_t mirror = dome.locate({0, 0, 1});
    Rng rng(5, 1);
    double sum_smooth = 0, sum_reciprocal = 0, sum_smooth_baked = 0, sum_reciprocal_baked = 0;
    int n = 0;
    for (int i = 0; i < 10000; ++i) {
        const Vec3 wi = direction_deg(80 * rng.uniform(), 360 * rng.uniform());
        const double cos_o = std::cos(radians(80.0)) + (1 - std::cos(radians(80.0))) * rng.uniform();
        const Vec3 wo = spherical_direction(std::acos(cos_o), 2 * kPi * rng.uniform());
        if (dome.locate(smooth.dome_direction(wi, wo)) == mirror ||
            dome.locate(smooth.dome_direction(wo, wi)) == mirror)
            continue;
        const double truth = kSlab.diffuse_brdf(theta_of(wi), theta_of(wo), Polarization::Unpolarized);
        const double a = (smooth.f(wi, wo)[0] - truth) / truth, b = (reciprocal.f(wi, wo)[0] - truth) / truth;
        sum_smooth += a * a;
        sum_reciprocal += b * b;
        const double c = (smooth_baked.f(wi, wo)[0] - truth) / truth;
        const double e = (reciprocal_baked.f(wi, wo)[0] - truth) / truth;
        sum_smooth_baked += c * c;
        sum_reciprocal_baked += e * e;
        ++n;
    }
    const double rms_smooth = std::sqrt(sum_smooth / n), rms_reciprocal = std::sqrt(sum_reciprocal / n);
    std::printf("30 000 rays, %d random pairs below 80 deg: RMS %.2f %% (smooth), %.2f %% (reciprocal)\n", n,
                100 * rms_smooth, 100 * rms_reciprocal);
    EXPECT_GT(n, 9500);
    EXPECT_LT(rms_smooth, 0.044);
    EXPECT_LT(rms_reciprocal, 0.03);
    const double baked_smooth = std::sqrt(sum_smooth_baked / n),
                 baked_reciprocal = std::sqrt(sum_reciprocal_baked / n);
    std::printf("baked: RMS %.2f %% (smooth), %.2f %% (reciprocal)\n", 100 * baked_smooth,
                100 * baked_reciprocal);
    EXPECT_LT(baked_smooth, 0.042);
    EXPECT_LT(baked_reciprocal, 0.03);
}

// The in-plane slice at theta_i 45 deg (interpolated between 30 and 60), exits 0.5 deg apart, of
// the slab captured as folio_table_accuracy captures it (0/30/60/80 deg, 10^6 rays per
// incidence): beyond the closed form's own change f steps by at most 4.5 % with the default
// lookup (the test allows 5 %) and 3.8 % with the reciprocal one (allowed 4.2 %), where the
// stored facet averages, constant over each facet, jump by 27 % at a facet edge. Their bakes
// (baked_table.h), bilinear in cells a few tenths of a degree to 2 deg wide, step by 2.1 % (allowed 3 %).
// Both are continuous (below: the steps shrink with the spacing); what steps is the slope, and
// the default lookup's largest (at 74 deg) is the noise of the horizon band's finer facets
// (table_builder.h), twice the error of a base facet: 3.2 % before that band refined.
TEST(ValidationTable, InPlaneSliceHasNoStepsBeyondTheClosedForms) {
    const TableData& d = slab_million();
    const struct {
        TableLookup lookup;
        double bound;
    } cases[] = {{TableLookup::Smooth, 0.05}, {TableLookup::Reciprocal, 0.042}};
    for (const auto& c : cases) {
        const test::SliceStep s = test::largest_slice_step(BrdfTable(d, "slab", c.lookup), 45, kSlab);
        std::printf("largest step %.2f %% (exits %.1f to %.1f deg)\n", 100 * s.step, s.at_deg,
                    s.at_deg + 0.5);
        EXPECT_LT(s.step, c.bound) << s.at_deg;
    }
    for (const auto& c : cases) {
        const auto t = std::make_shared<const BrdfTable>(d, "slab", c.lookup);
        const BakedTable b(t);
        const test::SliceStep s = test::largest_slice_step(*t, 45, kSlab, &b);
        std::printf("baked: largest step %.2f %% (exits %.1f to %.1f deg)\n", 100 * s.step, s.at_deg,
                    s.at_deg + 0.5);
        EXPECT_LT(s.step, 0.03) << s.at_deg;
    }
    EXPECT_GT(test::largest_slice_step(BrdfTable(d, "slab", TableLookup::Facets), 45, kSlab).step, 0.15);
    // What steps is the slope, not the value: between exits 0.05 deg apart the largest step
    // shrinks to 0.72 % (default) and 0.49 % (reciprocal; the test allows 1 %), a tenth of the
    // spacing giving a sixth to an eighth of the step, while the stored facet averages' jump
    // stays (39.7 %; allowed > 15 %).
    for (const auto& c : cases) {
        const double fine =
            test::largest_slice_step(BrdfTable(d, "slab", c.lookup), 45, kSlab, nullptr, 0.05).step;
        std::printf("at 0.05 deg spacing: largest step %.2f %%\n", 100 * fine);
        EXPECT_LT(fine, 0.01);
    }
    EXPECT_GT(
        test::largest_slice_step(BrdfTable(d, "slab", TableLookup::Facets), 45, kSlab, nullptr, 0.05).step,
        0.15);
}

// At 10^6 rays per incidence every value of the exit grid (exits 0-85 deg in 5 deg steps, in the
// plane of incidence on both sides and across it) at the sampled (0/30/60/80) and interpolated
// (15/45/70) incidences lies within 4 sigma + 3 % of the closed form at the query, for the
// default and the reciprocal lookups and their bakes: 369 values each, none outside (before the
// horizon band of table_builder.h refined, 1-10 per lookup, exits of 80-85 deg).
TEST(ValidationTable, EveryExitWithinFourSigmaAtAMillionRays) {
    for (TableLookup lookup : {TableLookup::Smooth, TableLookup::Reciprocal}) {
        const auto t = std::make_shared<const BrdfTable>(slab_million(), "slab", lookup);
        const BakedTable b(t);
        for (const BakedTable* baked : {static_cast<const BakedTable*>(nullptr), &b}) {
            int values = 0;
            for (double theta_i : {0.0, 30.0, 60.0, 80.0, 15.0, 45.0, 70.0}) {
                const auto report = [&](const Vec3& wo, double f, double sigma, double truth) {
                    ADD_FAILURE() << "lookup " << static_cast<int>(lookup) << (baked ? " baked" : "")
                                  << ", theta_i " << theta_i << ", exit (" << degrees(theta_of(wo)) << ", "
                                  << degrees(phi_of(wo)) << "): " << f << " +- " << sigma << ", closed form "
                                  << truth;
                };
                values += test::exit_grid(*t, theta_i, kSlab, baked, report).n;
            }
            EXPECT_GE(values, 365);
        }
    }
}

TEST(ValidationTable, MirrorSpikeHoldsTheFresnelReflectance) {
    // The leaf at the pole of each sampled incidence holds R(theta_i) as energy, plus the
    // diffuse light through it.
    const BrdfTable& t = slab_table();
    const GeodesicDome& dome = t.data().reflection.dome;
    const int32_t pole = dome.locate({0, 0, 1});
    for (size_t k = 0; k < t.data().incidences.size(); ++k) {
        const double theta = radians(t.data().incidences[k].theta_deg);
        const int64_t e = t.data().reflection.find(pole, static_cast<uint16_t>(k));
        ASSERT_GE(e, 0);
        const double omega_p = t.projected_solid_angle(static_cast<uint16_t>(k), pole);
        const double energy = t.data().reflection.value[static_cast<size_t>(e)] * omega_p;
        const double sigma = t.data().reflection.stderr_[static_cast<size_t>(e)] * omega_p;
        const double diffuse = kSlab.diffuse_brdf(theta, theta, Polarization::Unpolarized) * omega_p;
        const double expected = kSlab.specular(theta, Polarization::Unpolarized) + diffuse;
        EXPECT_NEAR(energy, expected, 4 * sigma + 0.02 * diffuse + 1e-3) << k;
    }
}

// The smoothing leaves the mirror spike of the smooth slab where it is: the pole leaf of every
// sampled incidence keeps its stored value (its neighbours lie hundreds of standard errors below).
TEST(ValidationTable, SmoothingKeepsTheMirrorSpike) {
    const BrdfTable& t = slab_table();
    ASSERT_EQ(t.lookup(), TableLookup::Smooth);
    const GeodesicDome& dome = t.data().reflection.dome;
    const int32_t pole = dome.locate({0, 0, 1});
    for (size_t k = 0; k < t.data().incidences.size(); ++k) {
        const int64_t e = t.data().reflection.find(pole, static_cast<uint16_t>(k));
        ASSERT_GE(e, 0);
        const double stored = t.data().reflection.value[static_cast<size_t>(e)];
        EXPECT_NEAR(t.reflection().leaf_value(static_cast<uint16_t>(k), pole, 0), stored, 1e-3 * stored) << k;
        // And the continuous reconstruction keeps the spike's energy in its leaf.
        const Vec3 wi = direction_deg(t.data().incidences[k].theta_deg, 0);
        EXPECT_GT(t.f(wi, mirror_direction(wi))[0], 0.5 * stored) << k;
    }
}

// Simulated tables are reciprocal within their errors; made non-reciprocal on purpose (each
// incidence's values scaled by 1 + 0.5 sin theta_i) the same table fails the check.
TEST(ValidationTable, SimulatedTablesPassTheReciprocityCheckAndBrokenOnesFail) {
    ModelSpec m = load_model(std::string(FOLIO_SOURCE_DIR) + "/assets/models/slab-on-white.model.json");
    m.theta_deg = {0, 15, 30, 45, 60, 75, 85};
    for (int64_t rays : {20000, 200000}) {
        SimOptions o;
        o.rays = rays;
        o.threads = 2;
        o.capture_table = true;
        const Report r = simulate(m, o);
        const ReciprocityCheck ok = check_reciprocity(BrdfTable(*r.table));
        EXPECT_TRUE(ok.passed()) << rays << " rays: " << ok.beyond_4_sigma << " of " << ok.pairs
                                 << " beyond 4 sigma, largest " << ok.largest_z;
        TableData broken = *r.table;
        for (size_t e = 0; e < broken.reflection.entries(); ++e)
            broken.reflection.value[e] *=
                1 + 0.5 * std::sin(radians(broken.incidences[broken.reflection.tag[e]].theta_deg));
        const ReciprocityCheck bad = check_reciprocity(BrdfTable(broken));
        if (rays >= 200000) {
            EXPECT_FALSE(bad.passed());
        }
        std::printf("%lld rays: simulated %zu/%zu beyond 4 sigma (largest %.1f), broken %zu/%zu (largest "
                    "%.1f, p %.2g)\n",
                    static_cast<long long>(rays), ok.beyond_4_sigma, ok.pairs, ok.largest_z,
                    bad.beyond_4_sigma, bad.pairs, bad.largest_z, bad.p_value);
    }
}

}  // namespace
}  // namespace folio
