// Thin sheets that transmit, seen from either side, against closed forms: a white furnace (a
// non-absorbing sheet returns 1 from both sides, an absorbing one its stored R + T, a two-sided
// one each side's own), a sheet between the camera and a lamp (the table's transmission
// integrated over the lamp), and a sheet that transmits nothing.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/gbrdf_format.h"
#include "folio/render/image.h"
#include "folio/table_bsdf.h"
#include "render_support.h"
#include "support/analytic_table.h"

namespace folio::render {
namespace {

const std::vector<double> kThetas = {0, 15, 30, 45, 60, 75, 85};

// The camera sees the page at 45 deg within a 2 deg field of view, from above (its front: the
// quad's normal is +y) or from below; a uniform environment of radiance 1 surrounds it, so each
// pixel is L = int f(wi, wo) |cos| dwi over the whole sphere: the stored R + T of the side seen,
// at the 45 deg incidence (reciprocity: the viewer is the table's incidence).
TEST(RenderTranslucent, WhiteFurnaceSeesReflectionAndTransmission) {
    struct Case {
        const char* name;
        double r, t, r_back;  // r_back < 0: a one-sided table (the back is the front again)
    };
    for (const Case& k : {Case{"non-absorbing", 0.6, 0.4, -1}, Case{"two-sided, absorbing", 0.3, 0.2, 0.5},
                          Case{"R = 0 (all transmitted)", 0.0, 1.0, -1}}) {
        const TableData td = test::capture_translucent(k.r, k.t, k.r_back, kThetas, 200000, 3);
        const std::string table = test::temp_path(std::string("translucent_furnace.gbrdf"));
        write_gbrdf(td, table);
        for (bool from_back : {false, true}) {
            const TableData& side = from_back && td.back ? *td.back : td;
            ASSERT_DOUBLE_EQ(side.incidences[3].theta_deg, 45);
            const double expected = side.incidences[3].albedo[0] + side.incidences[3].transmittance[0];
            const double expected_err =
                std::hypot(side.incidences[3].albedo_stderr[0], side.incidences[3].transmittance_stderr[0]);
            if (k.r_back < 0) {
                EXPECT_NEAR(expected, 1.0, 1e-9);  // every ray leaves on one side or the other
            }
            test::GltfBuilder b;
            const int m = b.material("paper", {1, 1, 1}, 0.0, 1.0);
            b.mesh("page", test::quad_xz(4, 4), m);
            b.camera(radians(2.0), {0, (from_back ? -1 : 1) * std::sqrt(0.5), std::sqrt(0.5)}, {0, 0, 0});
            b.environment_color({1, 1, 1});
            RenderSceneOptions so;
            so.bindings.push_back(parse_binding("paper=" + table));
            RenderOptions ro;
            ro.width = ro.height = 24;
            ro.spp = 256;
            const RenderResult r = test::render_built(b, "translucent_furnace", so, ro);
            std::printf(
                "%s, seen from the %s: furnace %.5f +- %.5f, stored R + T %.5f +- %.5f (R alone %.5f)\n",
                k.name, from_back ? "back" : "front", r.mean[1], r.mean_stderr[1], expected, expected_err,
                side.incidences[3].albedo[0]);
            EXPECT_EQ(r.invalid_samples, 0u);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r.mean[static_cast<size_t>(c)], expected,
                            4 * std::hypot(r.mean_stderr[static_cast<size_t>(c)], expected_err) + 0.002)
                    << k.name << (from_back ? " back" : " front");
        }
    }
}

// A sheet between the camera and a lamp: a square emitter of radiance Le, half-size s, a height
// h below the sheet and facing it, nothing else lit. At the sheet's centre, seen along its
// normal, L = Le int_lamp f_T(wo, wi) |cos theta_i| dw_i, and over the lamp dw cos = cos_l dA / d^2
// with cos_l = cos theta_i = h / d: L = Le int_lamp f_T h^2 / d^4 dA, integrated here by a
// 96 x 96 midpoint rule over the lamp with the table's own f_T. For a Lambertian transmitter
// (f_T = t / pi) that is Le t 4 F, F = [X/sqrt(1+X^2) atan(Y/sqrt(1+X^2)) + Y/sqrt(1+Y^2)
// atan(X/sqrt(1+Y^2))] / (2 pi) the form factor from a point to a parallel rectangle X = Y = s/h
// over one of its corners. The camera sees only the sheet (2 deg field of view); T = 0 gives black.
TEST(RenderTranslucent, SheetBetweenCameraAndLamp) {
    const double t = 0.4, le = 2.0, s = 1.0, h = 1.0;
    for (double transmittance : {t, 0.0}) {
        const TableData td = test::capture_translucent(0.5, transmittance, -1, kThetas, 200000, 5);
        const std::string table = test::temp_path("translucent_lamp.gbrdf");
        write_gbrdf(td, table);
        const auto bt = std::make_shared<const BrdfTable>(td);
        const TableBsdf bsdf(bt);
        double expected = 0;
        const int n = 96;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double x = -s + 2 * s * (i + 0.5) / n, z = -s + 2 * s * (j + 0.5) / n;
                const double d2 = x * x + z * z + h * h;
                // The sheet's local frame: z its normal (+y), x its u direction (+x), y = z x x.
                const Vec3 wi = normalize(Vec3{x, z, -h});  // towards the lamp point, in the sheet frame
                expected += le * bsdf.f(wi, {0, 0, 1})[0] * h * h / (d2 * d2) * (2 * s / n) * (2 * s / n);
            }
        const double X = s / h,
                     form = (X / std::sqrt(1 + X * X) * std::atan(X / std::sqrt(1 + X * X))) * 2 / (2 * kPi);
        std::printf("T %.2f: the table over the lamp %.5f, the Lambertian closed form %.5f\n", transmittance,
                    expected, le * transmittance * 4 * form);
        EXPECT_NEAR(expected, le * transmittance * 4 * form, 0.03 * le * transmittance * 4 * form + 1e-12);

        test::GltfBuilder b;
        const int paper = b.material("paper", {1, 1, 1}, 0.0, 1.0);
        const int lamp = b.material("lamp", {0, 0, 0}, 0.0, 1.0, {le, le, le});
        b.mesh("page", test::quad_xz(6, 6), paper);
        b.mesh("lamp", test::quad_xz(2 * s, 2 * s), lamp, nullptr,
               {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -h, 0, 1});
        b.camera(radians(2.0), {0, 3, 0}, {0, 0, 0}, {0, 0, -1});
        RenderSceneOptions so;
        so.bindings.push_back(parse_binding("paper=" + table));
        RenderOptions ro;
        ro.width = ro.height = 16;
        ro.spp = 512;
        const RenderResult r = test::render_built(b, "translucent_lamp", so, ro);
        std::printf("T %.2f: render %.5f +- %.5f, expected %.5f\n", transmittance, r.mean[1],
                    r.mean_stderr[1], expected);
        EXPECT_EQ(r.invalid_samples, 0u);
        if (transmittance == 0) {
            EXPECT_EQ(r.mean[1], 0.0);
            continue;
        }
        EXPECT_NEAR(r.mean[1], expected, 4 * r.mean_stderr[1] + 0.01 * expected);
    }
}

// Grazing from the back: a camera 0.1 deg above the back of a two-sided translucent page under
// a sky and a lamp behind the front gives only finite, non-negative pixels.
TEST(RenderTranslucent, GrazingFromTheBackStaysFinite) {
    const std::string table = test::temp_path("translucent_grazing.gbrdf");
    write_gbrdf(test::capture_translucent(0.3, 0.5, 0.6, kThetas, 20000, 9), table);
    test::GltfBuilder b;
    const int m = b.material("paper", {1, 1, 1}, 0.0, 1.0);
    const int lamp = b.material("lamp", {0, 0, 0}, 0.0, 1.0, {4, 4, 4});
    b.mesh("page", test::quad_xz(4, 4), m);
    b.mesh("lamp", test::quad_xz(1, 1), lamp, nullptr, {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 2, 0, 1});
    const double a = radians(0.1);
    b.camera(radians(20.0), {0, -3 * std::sin(a), 3 * std::cos(a)}, {0, 0, 0});
    b.environment_color({0.3, 0.3, 0.3});
    RenderSceneOptions so;
    so.bindings.push_back(parse_binding("paper=" + table));
    RenderOptions ro;
    ro.width = ro.height = 24;
    ro.spp = 16;
    const RenderResult r = test::render_built(b, "translucent_grazing", so, ro);
    EXPECT_EQ(r.invalid_samples, 0u);
    for (float v : r.image.rgba)
        ASSERT_TRUE(std::isfinite(v) && v >= 0);
}

// Show-through: a sheet printed only on its back (the left half of the back's coverage image),
// seen from the front. The back print is a two-sided table of the sheet turned over with its ink
// on top: its front is the ink (R 0.08, T 0.08), its back the paper over the ink (R 0.40, the same
// T by reciprocity); the paper is R 0.50, T 0.40. Lit from behind, the front shows the print by
// transmission, contrast 1 - 0.08/0.40 = 0.80; lit from the front by reflection only, 1 -
// 0.40/0.50 = 0.20: the contrast falls, and the print sits where the back's image put it (left,
// x < 0, as seen from the front: the back's image read at the same texture coordinates).
TEST(RenderTranslucent, BackPrintShowsThroughMoreWhenLitFromBehind) {
    const std::string paper = test::temp_path("show_paper.gbrdf"),
                      inked = test::temp_path("show_inked.gbrdf");
    write_gbrdf(test::capture_translucent(0.5, 0.4, -1, kThetas, 100000, 11), paper);
    write_gbrdf(test::capture_translucent(0.08, 0.08, 0.4, kThetas, 100000, 12), inked);
    Image coverage(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 4; ++c)
                coverage.rgba[static_cast<size_t>((y * 64 + x) * 4 + c)] = (x < 32 && c < 3) ? 0.0f : 1.0f;
    const std::string png = test::temp_path("show_back.png");
    write_png(png, coverage);
    double contrast[2] = {0, 0};
    for (int behind = 0; behind < 2; ++behind) {
        test::GltfBuilder b;
        const int page = b.material("page", {1, 1, 1}, 0.0, 1.0);
        const int lamp = b.material("lamp", {0, 0, 0}, 0.0, 1.0, {3, 3, 3});
        b.mesh("page", test::quad_xz(4, 4), page);
        // Below the sheet facing up, or above the camera facing down.
        if (behind)
            b.mesh("lamp", test::quad_xz(8, 8), lamp, nullptr,
                   {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1.5, 0, 1});
        else
            b.mesh("lamp", test::quad_xz(8, 8), lamp, nullptr,
                   {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 4, 0, 1});
        b.camera(2 * std::atan(1.0 / 3), {0, 3, 0}, {0, 0, 0}, {0, 0, -1});
        RenderSceneOptions so;
        so.bindings.push_back(parse_binding("page=" + paper));
        so.bindings.push_back(parse_binding("page=" + paper + "," + inked + "," + png, false, true));
        RenderOptions ro;
        ro.width = ro.height = 32;
        ro.spp = 64;
        const RenderResult r = test::render_built(b, "show_through", so, ro);
        EXPECT_EQ(r.invalid_samples, 0u);
        double side[2] = {0, 0};  // left (x < 0, printed behind), right
        for (int y = 4; y < 28; ++y)
            for (int x = 2; x < 30; ++x) {
                if (x >= 14 && x < 18) continue;  // the print's edge
                side[x < 16 ? 0 : 1] += static_cast<double>(r.image.pixel(x, y)[1]);
            }
        contrast[behind] = 1 - side[0] / side[1];
        std::printf("lit from %s: left %.4f right %.4f, contrast %.3f\n", behind ? "behind" : "the front",
                    side[0] / (24 * 12), side[1] / (24 * 12), contrast[behind]);
    }
    EXPECT_NEAR(contrast[1], 0.80, 0.03);
    EXPECT_NEAR(contrast[0], 0.20, 0.03);
    EXPECT_GT(contrast[1], contrast[0]);
    EXPECT_GT(contrast[0], 0.1);
}

}  // namespace
}  // namespace folio::render
