// Colour conversion, images and their files.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/render/color_system.h"
#include "folio/render/distribution.h"
#include "folio/render/environment.h"
#include "folio/render/image.h"
#include "folio/rng.h"
#include "render_support.h"

namespace folio::render {
namespace {

std::vector<double> visible(int n) {
    std::vector<double> wl;
    for (int i = 0; i < n; ++i)
        wl.push_back(400 + 300.0 * i / (n - 1));
    return wl;
}

TEST(ColorSystem, CieFitPeaksWhereTheObserverDoes) {
    // ybar peaks at 555 nm with value ~1.0; xbar's main lobe near 600, zbar near 445 nm.
    EXPECT_NEAR(ColorSystem::cie_xyz(555)[1], 1.0, 0.02);
    EXPECT_GT(ColorSystem::cie_xyz(600)[0], ColorSystem::cie_xyz(520)[0]);
    EXPECT_GT(ColorSystem::cie_xyz(445)[2], 1.7);
}

TEST(ColorSystem, RgbSurvivesTheTripThroughASpectrum) {
    for (int n : {8, 16, 31, 64}) {
        const ColorSystem cs = ColorSystem::spectral(visible(n));
        const Rgb white = cs.to_rgb(cs.constant(1.0));
        for (double v : white)
            EXPECT_NEAR(v, 1.0, 1e-9) << n;  // the flat spectrum is the white
        EXPECT_NEAR(cs.luminance(cs.constant(1.0)), 1.0, 1e-9);
        for (const Rgb& c :
             {Rgb{0.5, 0.5, 0.5}, Rgb{0.8, 0.3, 0.2}, Rgb{0.2, 0.6, 0.3}, Rgb{0.3, 0.35, 0.7}}) {
            const Channels s = cs.from_rgb_emission(c);
            const Rgb back = cs.to_rgb(s);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(back[static_cast<size_t>(k)], c[static_cast<size_t>(k)], 2e-3) << n;
            for (int i = 0; i < s.n; ++i)
                EXPECT_GE(s[i], 0.0f);
        }
    }
}

TEST(ColorSystem, WavelengthsThatCannotCarryColourAreRefused) {
    EXPECT_FALSE(ColorSystem::can_carry_colour({670}));
    EXPECT_FALSE(ColorSystem::can_carry_colour({550, 600, 650}));
    EXPECT_THROW(ColorSystem::spectral({550, 600, 650}), Error);
    // RGB mode: a one-wavelength table is grey.
    const ColorSystem rgb = ColorSystem::rgb();
    const double v = 0.25;
    const Channels c = rgb.from_table(&v, 1);
    EXPECT_EQ(c.n, 3);
    EXPECT_FLOAT_EQ(c[0], 0.25f);
    EXPECT_FLOAT_EQ(c[2], 0.25f);
}

TEST(Image, ExrRoundTripIsExact) {
    Image img(7, 5);
    for (size_t i = 0; i < img.rgba.size(); ++i)
        img.rgba[i] = static_cast<float>(std::sin(0.37 * static_cast<double>(i)) * 100.0);
    const std::string path = test::temp_path("roundtrip.exr");
    write_exr(path, img);
    const Image back = read_exr(path);
    ASSERT_EQ(back.width, 7);
    ASSERT_EQ(back.height, 5);
    for (size_t i = 0; i < img.rgba.size(); ++i)
        EXPECT_EQ(back.rgba[i], img.rgba[i]) << i;
}

TEST(Image, PngPreviewIsTheSrgbEncoding) {
    Image img(16, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c)
                img.pixel(x, y)[c] = static_cast<float>((x + 16 * c) / 47.0 * 1.2);  // some above 1
    const std::string path = test::temp_path("preview.png");
    write_png(path, img, 0.0);
    const Texels t = read_8bit_image(path);
    ASSERT_EQ(t.width, 16);
    ASSERT_EQ(t.channels, 3);
    for (int x = 0; x < 16; ++x)
        for (int c = 0; c < 3; ++c) {
            const double expected = srgb_encode(static_cast<double>(img.pixel(x, 2)[c]));
            EXPECT_NEAR(
                static_cast<double>(t.rgba[(static_cast<size_t>(2 * 16 + x)) * 4 + static_cast<size_t>(c)]),
                expected, 0.5 / 255 + 1e-6);
        }
    EXPECT_NEAR(srgb_decode(srgb_encode(0.2)), 0.2, 1e-12);
}

TEST(Image, UnreadableFilesAreClearErrors) {
    const std::string path = test::temp_path("not-an-exr.exr");
    std::ofstream(path) << "hello";
    try {
        read_exr(path);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not-an-exr.exr"), std::string::npos) << e.what();
    }
    EXPECT_THROW(read_exr(test::temp_path("missing.exr")), Error);
    EXPECT_THROW(read_8bit_image(path), Error);
}

TEST(Distribution, SamplesHaveTheDensityTheyReport) {
    const Distribution2D d({0, 1, 2, 3, 0, 0, 5, 1}, 4, 2);
    Rng rng(1, 2);
    std::vector<double> counts(8, 0);
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        double x, y, pdf;
        d.sample(rng.uniform(), rng.uniform(), x, y, pdf);
        ASSERT_NEAR(pdf, d.pdf(x, y), 1e-9);
        counts[static_cast<size_t>(std::min(1, static_cast<int>(y * 2)) * 4 +
                                   std::min(3, static_cast<int>(x * 4)))] += 1;
    }
    const double total = 12;
    const double w[8] = {0, 1, 2, 3, 0, 0, 5, 1};
    for (int i = 0; i < 8; ++i) {
        const double p = w[i] / total, sigma = std::sqrt(n * p * (1 - p));
        EXPECT_NEAR(counts[static_cast<size_t>(i)], n * p, 4 * sigma + 1) << i;
    }
}

}  // namespace
}  // namespace folio::render

namespace folio::render {
namespace {

// A latitude-longitude map with a bright sun patch: the sampled density is the density pdf()
// reports, integrates to 1 over the sphere, and puts most samples on the sun.
TEST(Environment, ImportanceSamplingIsConsistent) {
    Image img(64, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) {
            const bool sun = x >= 40 && x < 44 && y >= 8 && y < 11;
            for (int c = 0; c < 3; ++c)
                img.pixel(x, y)[c] = sun ? 500.0f : 0.2f + 0.01f * static_cast<float>(y);
            img.pixel(x, y)[3] = 1;
        }
    const std::string path = test::temp_path("sky.exr");
    write_exr(path, img);
    EnvironmentDesc d;
    d.exr_path = path;
    const ColorSystem cs = ColorSystem::rgb();
    const std::unique_ptr<Environment> env = Environment::create(d, cs);
    ASSERT_TRUE(env);
    Rng rng(4, 5);
    int on_sun = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        Vec3 dir;
        Channels L;
        double pdf = 0;
        ASSERT_TRUE(env->sample(rng.uniform(), rng.uniform(), dir, L, pdf));
        EXPECT_NEAR(pdf, env->pdf(dir), 1e-6 * pdf);
        if (L[0] > 100) ++on_sun;
    }
    // integral of pdf over the sphere by uniform sampling: E[4 pi pdf] = 1
    double s = 0;
    for (int i = 0; i < 200000; ++i) {
        const double z = 1 - 2 * rng.uniform(), r = std::sqrt(std::max(0.0, 1 - z * z)),
                     ph = 2 * kPi * rng.uniform();
        s += 4 * kPi * env->pdf({r * std::cos(ph), z, r * std::sin(ph)});
    }
    EXPECT_NEAR(s / 200000, 1.0, 0.03);
    EXPECT_GT(on_sun, n * 0.9);
    EXPECT_FALSE(Environment::create(EnvironmentDesc{}, cs));  // no environment, nothing built
}

}  // namespace
}  // namespace folio::render
