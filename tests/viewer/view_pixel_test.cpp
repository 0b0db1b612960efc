// folio-view under xvfb-run (Mesa llvmpipe): the GPU's pixels against the CPU evaluation of the
// same fitted lobes (FitModel) in the same layout, light and tone mapping.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include <sys/wait.h>

#include <gtest/gtest.h>
#include <stb_image.h>

#include "folio/conventions.h"
#include "folio/fit/fit_json.h"
#include "preview.h"

namespace folio::view {
namespace {

double srgb(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

// The shader's local frame: z the normal, x view x projected onto the tangent plane.
Vec3 to_local(const Vec3& n, const Vec3& w) {
    Vec3 t = Vec3{1, 0, 0} - n * n.x;
    t = dot(t, t) > 1e-8 ? normalize(t) : Vec3{0, 1, 0};
    const Vec3 b = cross(n, t);
    return {dot(w, t), dot(w, b), dot(w, n)};
}

TEST(Viewer, ScreenshotMatchesTheCpuEvaluationOfTheLobes) {
    for (const char* fit_name : {"paper.fit.json", "inked.fit.json"}) {
        const std::string fit = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/" + fit_name;
        const std::string png =
            (std::filesystem::temp_directory_path() / ("folio_view_test_" + std::string(fit_name) + ".png"))
                .string();
        std::filesystem::remove(png);
        const int W = 480, H = 240;
        const std::string cmd =
            "xvfb-run -a -s '-screen 0 1024x768x24' '" + std::string(FOLIO_VIEW) + "' '" + fit +
            "' --no-ui --size 480x240 --ambient 0 --light 35,20 --exposure 0.5 --frames 2 --screenshot '" +
            png + "' > /dev/null";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        int w = 0, h = 0, c = 0;
        unsigned char* img = stbi_load(png.c_str(), &w, &h, &c, 3);
        ASSERT_TRUE(img) << png;
        ASSERT_EQ(w, W);
        ASSERT_EQ(h, H);

        const FitModel model(fit::read_fit(fit));
        const SpectralWeights weights = spectral_weights(model.params().wavelengths_nm);
        PreviewSettings s;
        s.light_theta_deg = 35;
        s.light_phi_deg = 20;
        const Vec3 light = light_direction(s);
        const Disk d = sphere_layout(W, H);
        int compared = 0;
        double worst = 0;
        for (int y = 0; y < H; y += 7)
            for (int x = 0; x < W / 2; x += 7) {
                const double qx = (x + 0.5 - d.cx) / d.radius, qy = -(y + 0.5 - d.cy) / d.radius;
                if (qx * qx + qy * qy > 0.9) continue;
                const Vec3 n{qx, qy, std::sqrt(1 - qx * qx - qy * qy)};
                const Vec3 wi = to_local(n, light), wo = to_local(n, {0, 0, 1});
                const Rgb3 rgb = spectrum_to_linear_srgb(weights, model.f(wi, wo).data());
                for (int k = 0; k < 3; ++k) {
                    const double expected =
                        255 * srgb(rgb[static_cast<size_t>(k)] * std::max(0.0, wi.z) * std::exp2(0.5));
                    const double got = img[(static_cast<size_t>(y) * W + static_cast<size_t>(x)) * 3 +
                                           static_cast<size_t>(k)];
                    worst = std::max(worst, std::fabs(got - expected));
                    // One code value: the 8-bit rounding (0.5) plus the GPU's float arithmetic.
                    EXPECT_NEAR(got, expected, 1.0)
                        << fit_name << " pixel " << x << "," << y << " channel " << k;
                }
                ++compared;
            }
        // Outside the sphere the background stays.
        EXPECT_LT(img[(5 * static_cast<size_t>(W) + 5) * 3], 40);
        stbi_image_free(img);
        std::printf("%s: %d sphere pixels, worst difference %.2f of 255\n", fit_name, compared, worst);
        EXPECT_GT(compared, 200);
    }
}

TEST(Viewer, BadInputIsAClearErrorBeforeAnyWindow) {
    const std::string out = (std::filesystem::temp_directory_path() / "folio_view_err.txt").string();
    const auto run = [&](const std::string& args) {
        const int r = std::system(
            ("'" + std::string(FOLIO_VIEW) + "' " + args + " > /dev/null 2> '" + out + "'").c_str());
        std::ifstream f(out);
        std::stringstream text;
        text << f.rdbuf();
        return std::pair<int, std::string>{WEXITSTATUS(r), text.str()};
    };
    auto [code, err] = run("/nonexistent/fit.json --screenshot /tmp/x.png");
    EXPECT_EQ(code, 1);
    EXPECT_NE(err.find("folio-view: error: /nonexistent/fit.json: no such file"), std::string::npos) << err;
    std::tie(code, err) = run("--bogus");
    EXPECT_EQ(code, 2);
    std::tie(code, err) = run("--size 10x10");
    EXPECT_EQ(code, 1);
    EXPECT_NE(err.find("--size 10x10"), std::string::npos) << err;
}

}  // namespace
}  // namespace folio::view
