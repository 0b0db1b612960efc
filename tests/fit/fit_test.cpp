// folio-fit's fit: parameters recovered from tables made from the lobe model itself (exact and
// noisy), a stated error bound on the default simulated sheets, an unfittable mirror spike
// reported honestly, and finite autodiff derivatives at the stiff directions.
#include <ceres/jet.h>

#include <cmath>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/fit/fit_json.h"
#include "folio/fit/lobe_fit.h"
#include "folio/lobes/lobe_math.h"
#include "folio/rng.h"
#include "support/analytic_table.h"

namespace folio::fit {
namespace {

// A table whose every facet value is the model at the facet's centre (what the fit samples),
// with relative noise `noise` (and that as its standard error).
BrdfTable table_of(const FitModel& model, const std::vector<double>& thetas, const std::vector<double>& phis,
                   double noise, int depth = 3) {
    TableData d;
    d.name = "model-table";
    d.isotropic = phis.size() == 1;
    d.wavelengths_nm = model.params().wavelengths_nm;
    const size_t W = d.wavelengths_nm.size();
    d.max_depth = depth;
    for (double p : phis)
        for (double t : thetas) {
            TableIncidence inc;
            inc.theta_deg = t;
            inc.phi_deg = p;
            inc.rays = 1000000;
            inc.albedo.assign(W, 0.5);
            inc.albedo_stderr.assign(W, 0.001);
            inc.transmittance.assign(W, 0.0);
            inc.transmittance_stderr.assign(W, 0.0);
            d.incidences.push_back(inc);
        }
    d.reflection.dome = GeodesicDome(depth);
    const int32_t leaves = d.reflection.dome.leaf_count();
    const size_t K = d.incidences.size();
    for (int32_t l = 0; l <= leaves; ++l)
        d.reflection.leaf_begin.push_back(static_cast<uint32_t>(static_cast<size_t>(l) * K));
    for (int32_t l = 0; l < leaves; ++l)
        for (size_t k = 0; k < K; ++k)
            d.reflection.tag.push_back(static_cast<uint16_t>(k));
    d.reflection.value.assign(d.reflection.tag.size() * W, 0.0);
    d.reflection.stderr_ = d.reflection.value;
    const BrdfTable frames(d);
    Rng rng(5, 6);
    for (int32_t l = 0; l < leaves; ++l)
        for (size_t k = 0; k < K; ++k) {
            const Vec3 wi = direction_deg(d.incidences[k].theta_deg, d.incidences[k].phi_deg);
            const Vec3 wo = frames.sheet_direction(wi, d.reflection.dome.centre(l));
            const Spectrum f = model.f(wi, wo);
            for (size_t w = 0; w < W; ++w) {
                const size_t e = (static_cast<size_t>(l) * K + k) * W + w;
                d.reflection.value[e] = std::max(0.0, f.v[w] * (1 + noise * rng.normal()));
                d.reflection.stderr_[e] = std::max(1e-6, noise * f.v[w]);
            }
        }
    for (size_t k = 0; k < K; ++k)  // albedo from the values themselves, so sampling works
        for (size_t w = 0; w < W; ++w)
            d.incidences[k].albedo[w] = 0.5;
    return BrdfTable(d);
}

LobeParams truth() {
    LobeParams p = LobeParams::of_model("lambert+ggx+retro", {450, 550, 650});
    p.kd = {0.30, 0.45, 0.60};
    p.ks = {0.20, 0.25, 0.30};
    p.kr = {0.05, 0.06, 0.07};
    p.alpha_x = 0.12;
    p.alpha_y = 0.30;
    p.alpha_r = 0.25;
    return p;
}

// Parameters recovered from a table *captured* by Monte Carlo from the model (facet averages
// with noise, through the same TableBuilder as the simulator's exits), not from the model
// evaluated at the very facet centres the fit evaluates. The achieved errors at 10^5 and 10^6
// rays per incidence are printed and bounded.
TEST(Fit, RecoversTheParametersFromAMonteCarloCapture) {
    const LobeParams t = truth();
    const FitModel model(t);
    struct Bound {
        int64_t rays;
        double alpha, retro, kd, ks, kr;
    };
    for (const Bound& b :
         {Bound{100000, 0.10, 0.12, 0.03, 0.06, 0.12}, Bound{1000000, 0.03, 0.06, 0.01, 0.015, 0.05}}) {
        CaptureSettings settings;
        settings.max_depth = 6;
        const BrdfTable table(
            test::capture_bsdf(model, t.wavelengths_nm, {0, 20, 40, 60, 75}, {0, 90}, b.rays, 8, settings));
        FitOptions o;
        o.robust = true;
        const FitResult r = fit_table(table, o);
        const auto rel = [](double x, double truth) { return std::fabs(x - truth) / truth; };
        double kd = 0, ks = 0, kr = 0;
        for (size_t l = 0; l < 3; ++l) {
            kd = std::max(kd, rel(r.params.kd[l], t.kd[l]));
            ks = std::max(ks, rel(r.params.ks[l], t.ks[l]));
            kr = std::max(kr, rel(r.params.kr[l], t.kr[l]));
        }
        std::printf("captured, %lld rays: alpha %.4f %.4f (%.1f%%, %.1f%%) retro %.4f (%.1f%%), worst kd "
                    "%.1f%% ks %.1f%% "
                    "kr %.1f%%, log_rmse %.4f, %.2f s\n",
                    static_cast<long long>(b.rays), r.params.alpha_x, r.params.alpha_y,
                    100 * rel(r.params.alpha_x, t.alpha_x), 100 * rel(r.params.alpha_y, t.alpha_y),
                    r.params.alpha_r, 100 * rel(r.params.alpha_r, t.alpha_r), 100 * kd, 100 * ks, 100 * kr,
                    r.errors.log_rmse, r.seconds);
        EXPECT_LT(rel(r.params.alpha_x, t.alpha_x), b.alpha) << b.rays;
        EXPECT_LT(rel(r.params.alpha_y, t.alpha_y), b.alpha) << b.rays;
        EXPECT_LT(rel(r.params.alpha_r, t.alpha_r), b.retro) << b.rays;
        EXPECT_LT(kd, b.kd) << b.rays;
        EXPECT_LT(ks, b.ks) << b.rays;
        EXPECT_LT(kr, b.kr) << b.rays;
    }
}

// The default sheets (the matte-coated grade and its print in process cyan, simulated at 100 000
// rays per incidence): the stated error bound.
TEST(Fit, DefaultSheetsFitWithinTheStatedBound) {
    for (const auto& [file, bound] : {std::pair{"paper.gbrdf", 0.04}, std::pair{"inked.gbrdf", 0.1}}) {
        const BrdfTable table =
            BrdfTable::load(std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/" + file);
        const FitResult r = fit_table(table, FitOptions{});
        std::printf("%s: l2_cos %.4f log_rmse %.4f below 80 %.4f (%.2f s)\n", file, r.errors.l2_cos,
                    r.errors.log_rmse, r.errors.log_rmse_below_80, r.seconds);
        EXPECT_LT(r.errors.log_rmse, bound) << file;
        EXPECT_LT(r.errors.log_rmse_below_80, bound) << file;
    }
}

// All of every incidence's energy in the one facet at its mirror direction: no lobe can follow,
// and the fit says so with a large error instead of failing.
TEST(Fit, AMirrorSpikeIsReportedAsAPoorFit) {
    LobeParams mirror = LobeParams::of_model("lambert+ggx", {550});
    mirror.kd = {0.0};
    mirror.ks = {1.0};
    mirror.alpha_x = mirror.alpha_y = 0.003;
    const BrdfTable smooth = table_of(FitModel(mirror), {0, 30, 60}, {0}, 0.0, 2);
    // Keep only the facet holding the mirror direction, with all of its energy.
    TableData d = smooth.data();
    const size_t K = d.incidences.size();
    for (size_t k = 0; k < K; ++k) {
        const Vec3 wi = direction_deg(d.incidences[k].theta_deg, 0);
        const int32_t hit = d.reflection.dome.locate(smooth.dome_direction(wi, mirror_direction(wi)));
        for (int32_t l = 0; l < d.reflection.dome.leaf_count(); ++l)
            d.reflection.value[static_cast<size_t>(l) * K + k] =
                l == hit ? 0.9 / d.reflection.dome.solid_angle(l) / wi.z : 0.0;
    }
    const FitResult r = fit_table(BrdfTable(d), FitOptions{});
    std::printf("mirror spike: l2_cos %.3f log_rmse %.3f, alpha %.4f\n", r.errors.l2_cos, r.errors.log_rmse,
                r.params.alpha_x);
    EXPECT_TRUE(std::isfinite(r.errors.l2_cos) && std::isfinite(r.errors.log_rmse));
    EXPECT_GT(r.errors.l2_cos, 0.1);  // a table of the model's own form fits to ~1e-12
    EXPECT_TRUE(std::isfinite(r.params.alpha_x) && r.params.alpha_x > 0);
}

// Derivatives of every lobe with respect to its parameters stay finite at normal, grazing,
// mirror and exactly retro directions, and at sigma = 0.
TEST(Fit, AutodiffDerivativesAreFiniteAtTheStiffDirections) {
    using J = ceres::Jet<double, 6>;
    const std::vector<Vec3> dirs = {
        {0, 0, 1}, direction_deg(89.999, 0), direction_deg(40, 30), direction_deg(40, 210)};
    const J ax(0.2, 0), ay(0.05, 1), sigma(0.0, 2), cx(-0.9, 3), cz(0.8, 4), n(20.0, 5);
    for (const Vec3& a : dirs)
        for (const Vec3& b0 : dirs)
            for (const Vec3& b : {b0, mirror_direction(a), a}) {
                const lobes::V3<J> wi{J(a.x), J(a.y), J(a.z)}, wo{J(b.x), J(b.y), J(b.z)};
                for (const J& v : {lobes::ggx_value(ax, ay, wi, wo), lobes::retro_value(ax, ay, wi, wo),
                                   lobes::oren_nayar_value(sigma, wi, wo),
                                   lobes::lafortune_value(cx, cx, cz, n, wi, wo)}) {
                    ASSERT_TRUE(std::isfinite(v.a));
                    for (int i = 0; i < 6; ++i)
                        ASSERT_TRUE(std::isfinite(v.v[i])) << i;
                }
            }
}

TEST(FitJson, RoundTripAndClearErrors) {
    const LobeParams t = truth();
    nlohmann::json j = {{"model", t.model_name()}, {"params", params_to_json(t)}};
    const LobeParams back = params_from_json(j, "t.json");
    EXPECT_EQ(back.kd, t.kd);
    EXPECT_DOUBLE_EQ(back.alpha_y, t.alpha_y);
    j["params"]["ks"] = {0.1};
    try {
        params_from_json(j, "t.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("t.json: params.ks: expected 3 numbers"), std::string::npos)
            << e.what();
    }
    j["model"] = "phong";
    EXPECT_THROW(params_from_json(j, "t.json"), Error);
}

}  // namespace
}  // namespace folio::fit
