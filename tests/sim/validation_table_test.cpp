// The captured table against a closed form: a clear, non-absorbing slab on the white backing
// (theory/clear_slab.h) at sampled and interpolated incidences, in and off the plane of incidence.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/brdf_table.h"
#include "folio/spherical_polygon.h"
#include "folio/table_check.h"
#include "folio/theory/clear_slab.h"
#include "support/models.h"

namespace folio {
namespace {

const theory::ClearSlabOnWhite kSlab(1.5);

const BrdfTable& slab_table() {
    static const BrdfTable table = [] {
        ModelSpec m = load_model(std::string(FOLIO_SOURCE_DIR) + "/assets/models/slab-on-white.model.json");
        SimOptions o;
        o.rays = 300000;
        o.threads = 2;
        o.capture_table = true;
        const Report r = simulate(m, o);
        const std::vector<uint8_t> bytes = encode_gbrdf(*r.table);
        return BrdfTable(decode_gbrdf(bytes.data(), bytes.size(), "slab"));
    }();
    return table;
}

// The closed form as the table holds it: neighbour k's diffuse BRDF averaged (cosine-weighted)
// over the leaf, seen in k's frame.
// `resolved` is false when a neighbour's leaf expects fewer than 30 rays: too few for the
// normal approximation behind a 4-sigma test (slivers at the horizon).
double expected_f(const BrdfTable& t, const Vec3& wi, const Vec3& wo, bool& specular_leaf, bool& resolved) {
    const GeodesicDome& dome = t.data().reflection.dome;
    const int32_t leaf = dome.locate(t.dome_direction(wi, wo));
    specular_leaf = leaf == dome.locate({0, 0, 1});
    BrdfTable::Neighbour n[4];
    const int count = t.neighbours(wi, n);
    const auto& v = dome.leaf(leaf).v;
    const double area = spherical_triangle_solid_angle(v[0], v[1], v[2]);
    double f = 0;
    resolved = true;
    for (int c = 0; c < count; ++c) {
        const TableIncidence& inc = t.data().incidences[n[c].incidence];
        const SpecularFrame m = SpecularFrame::reflection(radians(inc.theta_deg), radians(inc.phi_deg));
        // Stratified quadrature; finer where only a sliver of the leaf is above the horizon.
        double num = 0, den = 0;
        for (int kN = 20, above = 0; kN <= 160 && above < 200; kN *= 2) {
            num = den = 0;
            above = 0;
            for (int i = 0; i < kN; ++i)
                for (int j = 0; j < kN; ++j) {
                    const Vec3 w = m.to_sheet(
                        sample_spherical_triangle(v[0], v[1], v[2], area, (i + 0.5) / kN, (j + 0.5) / kN));
                    if (!(w.z > 0)) continue;
                    num +=
                        kSlab.diffuse_brdf(radians(inc.theta_deg), theta_of(w), Polarization::Unpolarized) *
                        w.z;
                    den += w.z;
                    ++above;
                }
        }
        if (den > 0) f += n[c].weight * num / den;
        const double expected_rays = (den > 0 ? num / den : 0) *
                                     t.projected_solid_angle(n[c].incidence, leaf) *
                                     static_cast<double>(inc.rays);
        if (n[c].weight > 0 && expected_rays < 30) resolved = false;
    }
    return f;
}

TEST(ValidationTable, ClearSlabOnWhiteBackingAlbedoIsOne) {
    const BrdfTable& t = slab_table();
    for (size_t k = 0; k < t.data().incidences.size(); ++k) {
        EXPECT_NEAR(t.data().incidences[k].albedo[0], 1.0, 1e-9);
        EXPECT_NEAR(t.table_albedo(static_cast<uint16_t>(k), 0), 1.0, 2e-3);
    }
}

TEST(ValidationTable, ClearSlabOnWhiteBackingMatchesTheClosedForm) {
    const BrdfTable& t = slab_table();
    int checked = 0, outside = 0;
    double worst = 0;
    for (double theta_i : {0.0, 30.0, 60.0, 15.0, 45.0, 52.5}) {  // sampled, then interpolated
        for (double phi_i : {0.0, 140.0}) {
            const Vec3 wi = direction_deg(theta_i, phi_i);
            for (double theta_o = 5; theta_o < 86; theta_o += 10) {
                for (double phi_o = 0; phi_o < 360; phi_o += 30) {
                    const Vec3 wo = direction_deg(theta_o, phi_o);
                    bool specular = false, resolved = true;
                    const double expected = expected_f(t, wi, wo, specular, resolved);
                    if (specular || !resolved) continue;
                    const double f = t.f(wi, wo)[0], s = t.f_stderr(wi, wo)[0];
                    ++checked;
                    const double dev = std::fabs(f - expected);
                    worst = std::max(worst, dev / s);
                    if (dev > 4 * s + 2e-3 * expected) {
                        ++outside;
                        ADD_FAILURE_AT(__FILE__, __LINE__)
                            << "wi " << theta_i << "," << phi_i << " wo " << theta_o << "," << phi_o
                            << ": table " << f << " +- " << s << ", closed form " << expected;
                    }
                    // Against the point value of the closed form at the query's own incidence, with
                    // the facet averaging as the allowance (away from the horizon, where 1 - R
                    // falls steeply across a facet).
                    if (theta_o > 70) continue;
                    const double point =
                        kSlab.diffuse_brdf(radians(theta_i), radians(theta_o), Polarization::Unpolarized);
                    EXPECT_NEAR(f, point, 4 * s + 0.25 * point) << theta_i << " " << theta_o;
                }
            }
        }
    }
    std::printf("clear slab on white: %d table values, %d beyond 4 sigma, worst %.2f sigma\n", checked,
                outside, worst);
    EXPECT_GT(checked, 1000);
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
