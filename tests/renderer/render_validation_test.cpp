// The path tracer against closed forms: a Lambertian sphere under a directional light, a white
// furnace around a table material, and the three estimators (MIS, material only, light only)
// agreeing on one scene.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/render/camera.h"
#include "render_support.h"
#include "support/analytic_table.h"

namespace folio::render {
namespace {

// Lambert: L = rho / pi * E * max(0, n.l). Pixels are compared with that closed form averaged
// over the same pixel footprint (16 x 16 sub-positions on the analytic sphere), away from the
// silhouette and the terminator, where the tessellation differs from the sphere.
TEST(RenderValidation, LambertianSphereUnderADirectionalLight) {
    const double rho = 0.5, irradiance = 2.0;
    const Vec3 to_light = normalize(Vec3{0.6, 0.5, 0.62});
    test::GltfBuilder b;
    const int m = b.material("chalk", {rho, rho, rho}, 0.0, 1.0, {0, 0, 0}, 0.0);
    b.mesh("ball", test::uv_sphere(1.0, 192, 384), m);
    const Vec3 eye{0, 0, 10};
    const double yfov = 2 * std::atan(1.15 / 10);
    b.camera(yfov, eye, {0, 0, 0});
    b.light("directional", {1, 1, 1}, irradiance, to_light * 5, {0, 0, 0});
    RenderOptions ro;
    ro.width = ro.height = 40;
    ro.spp = 32;
    const RenderResult r = test::render_built(b, "sphere", {}, ro);
    EXPECT_EQ(r.invalid_samples, 0u);

    CameraDesc cd;
    cd.present = true;
    cd.yfov_rad = yfov;
    cd.position = eye;
    cd.forward = {0, 0, -1};
    const Camera cam(cd, ro.width, ro.height, {-1, -1, -1}, {1, 1, 1});
    int compared = 0;
    double worst = 0;
    for (int y = 0; y < ro.height; ++y)
        for (int x = 0; x < ro.width; ++x) {
            double sum = 0, min_cos = 1;
            bool all_hit = true;
            for (int sy = 0; sy < 16 && all_hit; ++sy)
                for (int sx = 0; sx < 16; ++sx) {
                    Vec3 o, d;
                    cam.generate(x + (sx + 0.5) / 16, y + (sy + 0.5) / 16, o, d);
                    const double bq = dot(o, d), c = dot(o, o) - 1, disc = bq * bq - c;
                    if (disc <= 0.05) {
                        all_hit = false;
                        break;
                    }  // misses or grazes the silhouette
                    const Vec3 n = o + d * (-bq - std::sqrt(disc));
                    const double cos_l = dot(n, to_light);
                    min_cos = std::min(min_cos, cos_l);
                    sum += rho * kInvPi * irradiance * std::max(0.0, cos_l);
                }
            if (!all_hit || min_cos < 0.15) continue;
            const double expected = sum / 256, got = r.image.pixel(x, y)[1];
            const double sigma = r.standard_error.pixel(x, y)[1];
            worst = std::max(worst, std::fabs(got - expected) / (4 * sigma + 0.005 * expected));
            EXPECT_NEAR(got, expected, 4 * sigma + 0.005 * expected) << x << "," << y;
            ++compared;
        }
    std::printf("%d pixels compared, worst deviation %.2f of the tolerance (4 sigma + 0.5%%)\n", compared,
                worst);
    EXPECT_GT(compared, 300);
}

// White furnace: a page with a table lit by a uniform environment of radiance 1. The camera sees
// the page at 45 deg within a 2 deg field of view, so every pixel is L = int f(wi, wo) cos dwi,
// and the renderer evaluates the table with the viewer as its incidence (reciprocity), so that
// integral is the table's own directional albedo at the 45 deg incidence: a non-absorbing
// Lambertian table returns (its estimate of) 1, a Lambert + GGX one its albedo.
TEST(RenderValidation, WhiteFurnaceReturnsTheTableAlbedo) {
    struct Case {
        double kd, ks, floor;
    };
    for (const Case& k : {Case{1.0, 0.0, 0.002}, Case{0.55, 0.4, 0.002}}) {
        test::AnalyticBrdf brdf;
        brdf.kd = k.kd;
        brdf.ks = k.ks;
        brdf.alpha_x = brdf.alpha_y = 0.3;
        const TableData td = test::capture_analytic(brdf, {0, 15, 30, 45, 60, 75, 85}, {0}, 200000, 5);
        const std::string table = test::temp_path("furnace.gbrdf");
        write_gbrdf(td, table);
        const double albedo = td.incidences[3].albedo[0];
        const double albedo_err = td.incidences[3].albedo_stderr[0];
        if (k.ks == 0) {
            EXPECT_NEAR(albedo, 1.0, 4 * albedo_err + 1e-3);  // non-absorbing
        }
        ASSERT_DOUBLE_EQ(td.incidences[3].theta_deg, 45);

        for (const bool cosine : {false, true}) {
            test::GltfBuilder b;
            const int m = b.material("paper", {1, 1, 1}, 0.0, 1.0);
            b.mesh("page", test::quad_xz(4, 4), m);
            b.camera(radians(2.0), {0, std::sqrt(0.5), std::sqrt(0.5)}, {0, 0, 0});
            b.environment_color({1, 1, 1});
            RenderSceneOptions so;
            so.bindings.push_back(parse_binding("paper=" + table));
            so.cosine_table_sampling = cosine;
            RenderOptions ro;
            ro.width = ro.height = 24;
            ro.spp = 256;
            const RenderResult r = test::render_built(b, "furnace", so, ro);
            std::printf(
                "kd %.2f ks %.2f, %s sampling: furnace %.5f +- %.5f, expected %.5f +- %.5f, %.3g samples/s\n",
                k.kd, k.ks, cosine ? "cosine" : "table", r.mean[1], r.mean_stderr[1], albedo, albedo_err,
                r.samples_per_second);
            EXPECT_EQ(r.invalid_samples, 0u);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r.mean[static_cast<size_t>(c)], albedo,
                            4 * std::hypot(r.mean_stderr[static_cast<size_t>(c)], albedo_err) + k.floor);
        }
    }
}

// One scene, three estimators: a glossy floor and a table-covered card under an emissive panel
// and a dim sky. MIS, material sampling alone and light sampling alone must agree within their
// standard errors (image means, and the means of each image half).
TEST(RenderValidation, MisMaterialOnlyAndLightOnlyAgree) {
    test::AnalyticBrdf brdf;
    brdf.kd = 0.4;
    brdf.ks = 0.5;
    brdf.alpha_x = 0.2;
    brdf.alpha_y = 0.35;
    const std::string table = test::temp_path("mis.gbrdf");
    write_gbrdf(test::capture_analytic(brdf, {0, 20, 40, 60, 80}, {0, 90}, 40000, 9), table);

    test::GltfBuilder b;
    const int floor = b.material("floor", {0.6, 0.5, 0.4}, 0.0, 0.45);
    const int card = b.material("card", {1, 1, 1}, 0.0, 1.0);
    const int lamp = b.material("lamp", {0, 0, 0}, 0.0, 1.0, {6, 6, 5});
    b.mesh("floor", test::quad_xz(4, 4), floor);
    b.mesh("card", test::quad_xz(1, 1), card, nullptr,
           {1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0.4, 0.5, -0.6, 1});
    b.mesh("lamp", test::quad_xz(0.8, 0.8), lamp, nullptr,
           {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, -0.5, 1.6, 0.2, 1});
    b.environment_color({0.15, 0.17, 0.2});
    b.camera(0.9, {0, 1.2, 2.2}, {0, 0.2, 0});
    RenderSceneOptions so;
    so.bindings.push_back(parse_binding("card=" + table));
    RenderOptions ro;
    ro.width = 32;
    ro.height = 24;
    ro.spp = 96;
    ro.integrator.max_depth = 6;
    std::vector<RenderResult> r;
    for (Strategy s : {Strategy::Mis, Strategy::BsdfOnly, Strategy::LightOnly}) {
        ro.integrator.strategy = s;
        r.push_back(test::render_built(b, "mis", so, ro));
        EXPECT_EQ(r.back().invalid_samples, 0u);
    }
    const auto half_mean = [&](const RenderResult& x, bool left) {
        double s = 0;
        for (int yy = 0; yy < ro.height; ++yy)
            for (int xx = left ? 0 : ro.width / 2; xx < (left ? ro.width / 2 : ro.width); ++xx)
                s += static_cast<double>(x.image.pixel(xx, yy)[1]);
        return s / (ro.height * ro.width / 2);
    };
    for (size_t k = 1; k < 3; ++k) {
        std::printf("MIS %.5f +- %.5f vs %s %.5f +- %.5f\n", r[0].mean[1], r[0].mean_stderr[1],
                    k == 1 ? "material-only" : "light-only", r[k].mean[1], r[k].mean_stderr[1]);
        for (int c = 0; c < 3; ++c) {
            const double sigma = std::hypot(r[0].mean_stderr[static_cast<size_t>(c)],
                                            r[k].mean_stderr[static_cast<size_t>(c)]);
            EXPECT_NEAR(r[0].mean[static_cast<size_t>(c)], r[k].mean[static_cast<size_t>(c)],
                        4 * sigma + 1e-4)
                << k << " " << c;
        }
        for (bool left : {true, false}) {
            // each half holds about half the variance of the whole: sigma_half ~ sqrt(2) sigma
            const double sigma = std::sqrt(2.0) * std::hypot(r[0].mean_stderr[1], r[k].mean_stderr[1]);
            EXPECT_NEAR(half_mean(r[0], left), half_mean(r[k], left), 4 * sigma + 1e-4)
                << k << (left ? " left" : " right");
        }
    }
    // MIS is the least noisy of the three.
    EXPECT_LT(r[0].mean_stderr[1], r[1].mean_stderr[1]);
    EXPECT_LT(r[0].mean_stderr[1], r[2].mean_stderr[1]);
}

TEST(Render, SameImageForAnyThreadCount) {
    test::GltfBuilder b;
    const int m = b.material("floor", {0.6, 0.5, 0.4}, 0.0, 0.4);
    b.mesh("floor", test::quad_xz(4, 4), m);
    b.light("spot", {1, 0.9, 0.8}, 5.0, {0, 2, 0}, {0, 0, 0});
    b.environment_color({0.2, 0.2, 0.2});
    b.camera(0.8, {0, 1, 2}, {0, 0, 0});
    RenderOptions ro;
    ro.width = 20;
    ro.height = 12;
    ro.spp = 4;
    ro.threads = 1;
    const RenderResult a = test::render_built(b, "threads", {}, ro);
    ro.threads = 2;
    const RenderResult c = test::render_built(b, "threads", {}, ro);
    EXPECT_EQ(a.image.rgba, c.image.rgba);
}

// A camera skimming the page at 89.9 deg, a degenerate triangle, a table at grazing: no NaN.
TEST(Render, GrazingRaysAndDegenerateTrianglesStayFinite) {
    test::AnalyticBrdf brdf;
    const std::string table = test::temp_path("grazing.gbrdf");
    write_gbrdf(test::capture_analytic(brdf, {0, 45, 85}, {0}, 20000, 3), table);
    test::GltfBuilder b;
    const int m = b.material("paper", {1, 1, 1}, 0.0, 1.0);
    const int f = b.material("floor", {0.5, 0.5, 0.5}, 1.0, 0.0);  // a mirror: alpha at its floor
    test::MeshData q = test::quad_xz(2, 2);
    q.indices.insert(q.indices.end(), {1, 1, 2});
    b.mesh("page", q, m);
    b.mesh("floor", test::quad_xz(50, 50), f, nullptr, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.01, 0, 1});
    b.light("point", {1, 1, 1}, 2.0, {0, 0.3, -1}, {0, 0, 0});
    b.environment_color({0.3, 0.3, 0.3});
    const double a = radians(89.9);
    b.camera(0.5, {0, 3 * std::cos(a), 3 * std::sin(a)}, {0, 0, 0});
    RenderSceneOptions so;
    so.bindings.push_back(parse_binding("paper=" + table));
    RenderOptions ro;
    ro.width = 32;
    ro.height = 16;
    ro.spp = 16;
    const RenderResult r = test::render_built(b, "grazing", so, ro);
    EXPECT_EQ(r.invalid_samples, 0u);
    for (float v : r.image.rgba)
        ASSERT_TRUE(std::isfinite(v) && v >= 0);
}

}  // namespace
}  // namespace folio::render
