// The paper's findings (Schramm & Meyer, Figures 7-10), asserted on small versions of the
// experiments in assets/experiments: 670 nm, s light, in-plane sweeps along MD and CD.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/run/experiment.h"
#include "support/models.h"

namespace folio {
namespace {

Json paper_model(const Json& components, double tile, std::vector<double> thetas) {
    Json j;
    j["name"] = "paper-small";
    j["light"] = {{"wavelengths_nm", {670}}, {"polarization", "s"}};
    j["incidence"] = {{"theta_deg", thetas}, {"phi_deg", {0, 90}}};
    j["rays_per_incidence"] = 10000;
    j["seed"] = 3;
    j["materials"] = {{"cellulose", {{"ior", 1.56}, {"absorption_per_um", 0.002}}},
                      {"calcite", {{"ior", 1.6}}},
                      {"binder", {{"ior", 1.1}}}};
    j["sample"] = {{"tile_um", {tile, tile}}, {"backing", "none"}, {"components", components}};
    j["capture"] = {{"transmission", false}, {"max_depth", 6}, {"target_rel_error", 0.05}};
    return j;
}

Json web(const Json& orientation, int per_layer, int layers, double length) {
    return {{"type", "fiber_web"}, {"fibers_per_layer", per_layer}, {"layers", layers},
            {"length_um", length}, {"outer_diameter_um", 20},       {"lumen_diameter_um", 10},
            {"flatten", 0.5},      {"orientation", orientation},    {"material", "cellulose"}};
}

std::vector<InPlaneCurve> curves_of(const Json& model, int64_t rays) {
    SimOptions o;
    o.rays = rays;
    o.threads = 2;
    o.capture_table = true;
    const Report r = simulate(parse_model(model, "paper.model.json"), o);
    const std::vector<uint8_t> bytes = encode_gbrdf(*r.table);
    return in_plane_curves(BrdfTable(decode_gbrdf(bytes.data(), bytes.size(), "t")), 1.0);
}

double mean_over(const InPlaneCurve& c, double from, double to) {
    double s = 0;
    int n = 0;
    for (size_t i = 0; i < c.exit_deg.size(); ++i)
        if (c.exit_deg[i] >= from && c.exit_deg[i] <= to) {
            s += c.brdf[i];
            ++n;
        }
    return n ? s / n : 0.0;
}

// Fig. 7: every surface of a fibre along MD has its normal perpendicular to the fibre, so a ray
// keeps the x component of its direction through every reflection and refraction (in air).
// Light along MD therefore leaves on the cone wo.x = -sin(theta_i), which meets the plane of
// incidence only at the mirror: the MD sweep is a mirror spike and almost nothing else (the
// fibres' end caps add a weak cone through the retro direction). Light along CD keeps
// wo.x = 0: everything leaves in the plane of incidence, so the CD sweep is broad.
TEST(ValidationPaper, Figure7OrientedWebConservesTheDirectionAlongTheFibres) {
    const std::vector<InPlaneCurve> c =
        curves_of(paper_model(Json::array({web("aligned", 10, 5, 200)}), 220, {45, 75}), 40000);
    for (double theta : {45.0, 75.0}) {
        const InPlaneCurve* md = find_curve(c, theta, 0);
        const InPlaneCurve* cd = find_curve(c, theta, 90);
        ASSERT_TRUE(md && cd);
        const double md_elsewhere = mean_over(*md, -60, theta - 15);
        const double cd_elsewhere = mean_over(*cd, -60, theta - 15);
        std::printf(
            "%g deg: MD mirror %.4g, MD elsewhere %.3g, CD mirror %.4g, CD elsewhere %.3g, MD/CD %.3f\n",
            theta, md->mirror(), md_elsewhere, cd->mirror(), cd_elsewhere, md->mirror() / cd->mirror());
        double md_max = 0;
        for (double v : md->brdf)
            md_max = std::max(md_max, v);
        EXPECT_EQ(md->mirror(), md_max) << theta;
        EXPECT_LT(md_elsewhere, 0.02 * md->mirror()) << theta;
        EXPECT_GT(cd_elsewhere, 10 * md_elsewhere) << theta;
        EXPECT_GT(md->mirror(), cd->mirror()) << theta;  // the paper measured MD > CD at 75 deg
    }
}

// Fig. 8a: with a 15-degree spread each fibre still keeps the direction component along its own
// axis, and for a fibre at angle a to MD that cone meets the MD plane of incidence only at the
// mirror again; light that meets fibres of different angles loses the invariant, so the MD
// sweep fills in between the peaks, but the grain direction still shows: the CD sweep stays
// broader than the MD one, and at 75 deg the MD specular peak stays above the CD one.
TEST(ValidationPaper, Figure8aSpreadWebKeepsTheGrainDirection) {
    const Json spread = {{"mean_deg", 0}, {"spread_deg", 15}};
    const std::vector<InPlaneCurve> c =
        curves_of(paper_model(Json::array({web(spread, 10, 5, 200)}), 220, {75}), 40000);
    const InPlaneCurve* md = find_curve(c, 75, 0);
    const InPlaneCurve* cd = find_curve(c, 75, 90);
    ASSERT_TRUE(md && cd);
    const double md_elsewhere = mean_over(*md, -60, 60);
    const double cd_elsewhere = mean_over(*cd, -60, 60);
    std::printf("75 deg: MD mirror %.4g, MD elsewhere %.3g, CD mirror %.4g, CD elsewhere %.3g, MD/CD %.3f\n",
                md->mirror(), md_elsewhere, cd->mirror(), cd_elsewhere, md->mirror() / cd->mirror());
    EXPECT_GT(md->mirror(), cd->mirror());
    EXPECT_GT(cd_elsewhere, 2 * md_elsewhere);
    EXPECT_GT(md->mirror(), 20 * md_elsewhere);
}

// Fig. 8b: a randomly oriented web has no machine direction: MD and CD sweeps agree.
TEST(ValidationPaper, Figure8bRandomWebIsIsotropic) {
    const std::vector<InPlaneCurve> c =
        curves_of(paper_model(Json::array({web("random", 150, 3, 100)}), 400, {45}), 40000);
    const InPlaneCurve* md = find_curve(c, 45, 0);
    const InPlaneCurve* cd = find_curve(c, 45, 90);
    ASSERT_TRUE(md && cd);
    // Compared in 30-degree bins: the sweeps along x and y cross different facets of the dome,
    // so point values differ by the facet averaging where the lobe is steep; bin means do not.
    for (double from = -90; from < 80; from += 30) {
        const double to = std::min(from + 30, 80.0);
        double m = 0, c2 = 0, var = 0;
        int n = 0;
        for (size_t i = 0; i < md->exit_deg.size(); ++i) {
            if (md->exit_deg[i] < from || md->exit_deg[i] > to) continue;
            m += md->brdf[i];
            c2 += cd->brdf[i];
            var += md->brdf_stderr[i] * md->brdf_stderr[i] + cd->brdf_stderr[i] * cd->brdf_stderr[i];
            ++n;
        }
        m /= n;
        c2 /= n;
        const double sigma =
            std::sqrt(var) / n * std::sqrt(static_cast<double>(n) / 4);  // facets span ~4 samples
        std::printf("exits %g..%g: MD %.4g CD %.4g +- %.2g\n", from, to, m, c2, sigma);
        EXPECT_LE(std::fabs(m - c2), 4 * sigma + 0.1 * std::max(m, c2)) << from << ".." << to;
    }
}

// Fig. 9: a volume of transparent CaCO3 spheres scatters most towards the light.
TEST(ValidationPaper, Figure9SpheresPeakAtTheRetroDirection) {
    const Json spheres = {{"type", "spheres"},
                          {"radius_um", 0.5},
                          {"volume_fraction", 0.3},
                          {"thickness_um", 15},
                          {"material", "calcite"}};
    const std::vector<InPlaneCurve> c = curves_of(paper_model(Json::array({spheres}), 30, {45}), 30000);
    for (const InPlaneCurve& k : c) {
        double max = 0, at = 0;
        for (size_t i = 0; i < k.exit_deg.size(); ++i)
            if (k.brdf[i] > max) {
                max = k.brdf[i];
                at = k.exit_deg[i];
            }
        std::printf("spheres, phi %g: retro %.4g mirror %.4g, maximum %.4g at %g deg\n", k.phi_deg, k.retro(),
                    k.mirror(), max, at);
        EXPECT_LT(std::fabs(at + 45), 20.0);  // the maximum is on the light's side, around retro
        EXPECT_GT(k.retro(), 1.5 * k.mirror());
    }
}

// The noise-aware smoothing keeps the peaks a user reads: the ~3 deg retro peak of the Fig. 9
// sphere pack at the capture's own 30 000 rays. Per sampled incidence, the smoothed average of
// the leaf holding the retro direction against the stored one, and its contrast against the
// leaves 20-25 deg away on the same side.
TEST(ValidationPaper, SmoothingKeepsTheRetroPeakOfASpherePack) {
    const Json spheres = {{"type", "spheres"},
                          {"radius_um", 0.5},
                          {"volume_fraction", 0.3},
                          {"thickness_um", 15},
                          {"material", "calcite"}};
    SimOptions o;
    o.rays = 30000;
    o.threads = 2;
    o.capture_table = true;
    const Report r =
        simulate(parse_model(paper_model(Json::array({spheres}), 30, {45}), "spheres.model.json"), o);
    const BrdfTable t(*r.table, "spheres");
    ASSERT_EQ(t.lookup(), TableLookup::Smooth);
    const GeodesicDome& dome = t.data().reflection.dome;
    for (uint16_t k = 0; k < t.data().incidences.size(); ++k) {
        const TableIncidence& inc = t.data().incidences[k];
        const Vec3 wi = direction_deg(inc.theta_deg, inc.phi_deg);
        const auto leaf_of = [&](double exit) {
            const Vec3 wo = direction_deg(std::fabs(exit), exit < 0 ? inc.phi_deg : inc.phi_deg + 180);
            return dome.locate(t.dome_direction(wi, wo));
        };
        const int32_t retro = leaf_of(-inc.theta_deg);
        const int64_t e = t.data().reflection.find(retro, k);
        ASSERT_GE(e, 0);
        const double stored = t.data().reflection.value[static_cast<size_t>(e)];
        const double sigma = t.data().reflection.stderr_[static_cast<size_t>(e)];
        const double smoothed = t.reflection().leaf_value(k, retro, 0);
        double side_stored = 0, side_smoothed = 0;
        for (double exit :
             {-inc.theta_deg - 25, -inc.theta_deg - 20, -inc.theta_deg + 20, -inc.theta_deg + 25}) {
            const int32_t l = leaf_of(exit);
            const int64_t f = t.data().reflection.find(l, k);
            side_stored += (f < 0 ? 0.0 : t.data().reflection.value[static_cast<size_t>(f)]) / 4;
            side_smoothed += t.reflection().leaf_value(k, l, 0) / 4;
        }
        std::printf(
            "incidence %u (phi %g): retro leaf smoothed %.4f, stored %.4f +- %.4f; contrast %.3f vs %.3f\n",
            k, inc.phi_deg, smoothed, stored, sigma, smoothed / side_smoothed, stored / side_stored);
        EXPECT_NEAR(smoothed, stored, 4 * sigma) << k;
        EXPECT_GT(smoothed / side_smoothed, 0.9 * stored / side_stored) << k;
    }
}

// Fig. 10: the coating over a web gives a specular and a retro peak; the same web uncoated has
// no retro peak.
TEST(ValidationPaper, Figure10CoatingAddsARetroPeak) {
    const Json w = web("random", 20, 2, 150);
    const Json coat = {{"type", "coating"}, {"radius_um", 0.5},     {"volume_fraction", 0.25},
                       {"thickness_um", 4}, {"pigment", "calcite"}, {"binder", "binder"},
                       {"binder_fill", 0.6}};
    const std::vector<InPlaneCurve> coated = curves_of(paper_model(Json::array({w, coat}), 170, {45}), 30000);
    const std::vector<InPlaneCurve> bare = curves_of(paper_model(Json::array({w}), 170, {45}), 30000);
    for (double phi : {0.0, 90.0}) {
        const InPlaneCurve* a = find_curve(coated, 45, phi);
        const InPlaneCurve* b = find_curve(bare, 45, phi);
        ASSERT_TRUE(a && b);
        const double a_side = mean_over(*a, -15, 15), b_side = mean_over(*b, -15, 15);
        std::printf(
            "phi %g: coated retro %.4g mirror %.4g side %.4g; uncoated retro %.4g mirror %.4g side %.4g\n",
            phi, a->retro(), a->mirror(), a_side, b->retro(), b->mirror(), b_side);
        EXPECT_GT(a->retro(), 1.2 * a_side);   // a retro peak above the curve between the peaks
        EXPECT_GT(a->mirror(), 1.2 * a_side);  // and a specular one
        EXPECT_LT(b->retro(), 1.2 * b_side);   // no retro peak without the coating
    }
}

}  // namespace
}  // namespace folio
