// The RGL measured-BSDF export (rgl_export.h) and the reader it is checked with (rgl_bsdf.h):
// the container, the bilinear warp against its own definition, the reader's sampling against
// its density, and the exported files against what they were made from -- a Lambertian sheet
// (closed form), the shipped paper and inked tables, an anisotropic GGX capture, the RGB
// variant -- at random direction pairs, never at the grid nodes the file was built on.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/rgl/rgl_export.h"
#include "folio/rng.h"
#include "support/analytic_table.h"
#include "support/bsdf_checks.h"
#include "support/chi2.h"

namespace folio {
namespace {

const std::string kPaper = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/paper.gbrdf";
const std::string kInked = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/inked.gbrdf";

RglBsdf round_trip(const TensorFile& f) {
    const std::vector<uint8_t> bytes = f.encode();
    return RglBsdf(TensorFile::decode(bytes.data(), bytes.size(), "test.bsdf"), "test.bsdf");
}

/// The table with every reflection value set to albedo / pi: a Lambertian sheet, exactly.
BrdfTable lambertian(double albedo) {
    TableData d = read_gbrdf(kPaper);
    for (double& v : d.reflection.value)
        v = albedo * kInvPi;
    d.back = nullptr;
    d.has_transmission = false;
    d.transmission = {};
    return BrdfTable(d);
}

Vec3 random_direction(Rng& rng, double max_theta_deg) {
    const double c = 1 - rng.uniform() * (1 - std::cos(radians(max_theta_deg)));
    return spherical_direction(std::acos(c), 2 * kPi * rng.uniform());
}

TEST(TensorFile, RoundTripsFieldsAndAlignsTheirData) {
    TensorFile f;
    f.add_bytes("description", "three bytes? no: more");
    f.add_floats("grid", {2, 3}, {1, 2, 3, 4, 5, 6.5f});
    f.add_u8("flag", {1}, {1});
    const std::vector<uint8_t> bytes = f.encode();
    ASSERT_EQ(std::string(bytes.begin(), bytes.begin() + 11), "tensor_file");
    const TensorFile g = TensorFile::decode(bytes.data(), bytes.size(), "t");
    ASSERT_EQ(g.fields().size(), 3u);
    EXPECT_EQ(g.field("grid", "t").shape, (std::vector<uint64_t>{2, 3}));
    EXPECT_EQ(g.field("grid", "t").floats("t"), (std::vector<float>{1, 2, 3, 4, 5, 6.5f}));
    EXPECT_EQ(g.field("flag", "t").type, TensorType::UInt8);
    const std::string text(g.field("description", "t").bytes.begin(),
                           g.field("description", "t").bytes.end());
    EXPECT_EQ(text, "three bytes? no: more");
    // Every field's data starts on an 8-byte boundary: the first offset is at byte 12 + 2 + 4 + 2 + 11 + 2
    // + 1.
    uint64_t offset = 0;
    for (int b = 0; b < 8; ++b)
        offset |= static_cast<uint64_t>(bytes[12 + 2 + 4 + 2 + 11 + 2 + 1 + b]) << (8 * b);
    EXPECT_EQ(offset % 8, 0u);
}

TEST(TensorFile, RefusesBrokenFilesNamingThemAndTheField) {
    TensorFile f;
    f.add_floats("grid", {2, 2}, {1, 2, 3, 4});
    const std::vector<uint8_t> good = f.encode();
    auto message = [](std::vector<uint8_t> b) {
        try {
            TensorFile::decode(b.data(), b.size(), "broken.bsdf");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    std::vector<uint8_t> b = good;
    b[0] = 'x';
    EXPECT_NE(message(b).find("broken.bsdf: not a tensor file"), std::string::npos) << message(b);
    b = good;
    b[12] = 2;
    EXPECT_NE(message(b).find("version 2.0, expected 1.0"), std::string::npos) << message(b);
    b.assign(good.begin(), good.begin() + 20);
    EXPECT_NE(message(b).find("truncated"), std::string::npos) << message(b);
    b.assign(good.begin(), good.end() - 4);
    EXPECT_NE(message(b).find("field 'grid'"), std::string::npos) << message(b);
    b = good;
    b[12 + 2 + 4 + 2 + 4 + 2] = 42;  // the dtype code
    EXPECT_NE(message(b).find("dtype code 42"), std::string::npos) << message(b);
    EXPECT_THROW(TensorFile::read("/nonexistent/x.bsdf"), Error);
}

/// A lumpy 5 x 4 grid with a zero corner, two parameter nodes.
BilinearWarp lumpy_warp() {
    std::vector<float> v;
    for (int p = 0; p < 2; ++p)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 5; ++x)
                v.push_back(p == 0 ? static_cast<float>((x == 0 && y == 0) ? 0 : 1 + x * y + (x == 3 ? 4 : 0))
                                   : static_cast<float>(1 + 3 * y));  // 1 + 9 y over y = j / 3
    return BilinearWarp(5, 4, v, {{10, 20}}, true, true);
}

TEST(BilinearWarp, InvertUndoesSampleAndBothCarryTheDensity) {
    const BilinearWarp w = lumpy_warp();
    Rng rng(3);
    for (double p : {10.0, 13.0, 20.0}) {
        for (int k = 0; k < 2000; ++k) {
            const double ux = rng.uniform(), uy = rng.uniform();
            const WarpPoint s = w.sample(ux, uy, &p);
            const WarpPoint back = w.invert(s.x, s.y, &p);
            EXPECT_NEAR(back.x, ux, 1e-9);
            EXPECT_NEAR(back.y, uy, 1e-9);
            EXPECT_NEAR(s.pdf, w.eval(s.x, s.y, &p), 1e-9 * s.pdf);
            EXPECT_NEAR(back.pdf, s.pdf, 1e-9 * s.pdf);
        }
    }
}

TEST(BilinearWarp, BlendsTheNormalisedGridsOfItsParameters) {
    const BilinearWarp w = lumpy_warp();
    // The second grid, 1 + 9 y, integrates to 5.5 on the unit square.
    const double p1 = 20;
    EXPECT_NEAR(w.eval(0.3, 0.6, &p1), (1 + 9 * 0.6) / 5.5, 1e-12);
    const double p0 = 10, mid = 12.5, beyond = 99;
    EXPECT_NEAR(w.eval(0.3, 0.6, &mid), 0.75 * w.eval(0.3, 0.6, &p0) + 0.25 * w.eval(0.3, 0.6, &p1), 1e-12);
    EXPECT_NEAR(w.eval(0.3, 0.6, &beyond), w.eval(0.3, 0.6, &p1), 1e-12);  // clamped at the ends
    // Each grid integrates to 1 (midpoints of a 200 x 200 subdivision; the interpolant is bilinear).
    for (double p : {10.0, 15.0}) {
        double sum = 0;
        for (int i = 0; i < 200; ++i)
            for (int j = 0; j < 200; ++j)
                sum += w.eval((i + 0.5) / 200, (j + 0.5) / 200, &p);
        EXPECT_NEAR(sum / 40000, 1.0, 1e-4) << p;
    }
}

TEST(BilinearWarp, SamplesItsDensity) {
    const BilinearWarp w = lumpy_warp();
    const int bins = 16, n = 200000, sub = 32;
    for (double p : {10.0, 13.0, 20.0}) {
        std::vector<double> observed(bins * bins, 0), expected(bins * bins, 0);
        Rng rng(1);
        for (int k = 0; k < n; ++k) {
            const WarpPoint s = w.sample(rng.uniform(), rng.uniform(), &p);
            observed[static_cast<size_t>(std::min(bins - 1, static_cast<int>(s.y * bins)) * bins +
                                         std::min(bins - 1, static_cast<int>(s.x * bins)))]++;
        }
        for (int j = 0; j < bins; ++j)
            for (int i = 0; i < bins; ++i) {
                double sum = 0;
                for (int a = 0; a < sub; ++a)
                    for (int b = 0; b < sub; ++b)
                        sum += w.eval((i + (a + 0.5) / sub) / bins, (j + (b + 0.5) / sub) / bins, &p);
                expected[static_cast<size_t>(j * bins + i)] = sum / (sub * sub) / (bins * bins) * n;
            }
        const test::Chi2Result r = test::chi2_test(observed, expected);
        std::printf("parameter %.0f: chi2 %.1f, p %.3g\n", p, r.statistic, r.p_value);
        EXPECT_GT(r.p_value, test::sidak(0.01, 3)) << p;
    }
}

// A Lambertian sheet's file against f = albedo / pi: what the format's interpolation alone costs
// (the file is exact at its nodes; the pairs are random, nowhere near them on purpose). The
// worst pairs lie near the mirror at grazing incidence, where the slices of neighbouring theta_i
// are blended at equal points of their own, very different warps.
TEST(RglExport, ALambertianSheetSurvivesWithinOneAndAHalfPercentRms) {
    const double albedo = 0.8;
    const BrdfTable table = lambertian(albedo);
    Rng rng(4);
    // The premise: the table is Lambertian, to 0.2 % (between sampled incidences, towards 80 deg
    // exits, the reconstructions of the neighbours differ by up to 0.1 % where the horizon cuts
    // their facets).
    for (int k = 0; k < 100; ++k) {
        const Vec3 wi = random_direction(rng, 85), wo = random_direction(rng, 85);
        ASSERT_NEAR(table.f(wi, wo)[0], albedo * kInvPi, 2e-3 * albedo * kInvPi);
    }
    RglExportOptions o;
    o.resolution = 32;
    const RglBsdf file = round_trip(export_rgl(table, o));
    std::vector<double> rel;
    double sum2 = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 wi = random_direction(rng, 80), wo = random_direction(rng, 80);
        const double r = file.f(wi, wo)[0] / (albedo * kInvPi) - 1;
        sum2 += r * r;
        rel.push_back(std::fabs(r));
    }
    std::sort(rel.begin(), rel.end());
    const double rms = std::sqrt(sum2 / static_cast<double>(rel.size())), p99 = rel[rel.size() * 99 / 100];
    std::printf(
        "Lambertian, resolution 32: RMS %.3f %%, median %.3f %%, 99th percentile %.2f %%, worst %.1f %%\n",
        100 * rms, 100 * rel[rel.size() / 2], 100 * p99, 100 * rel.back());
    EXPECT_LT(rms, 0.015);
    EXPECT_LT(rel[rel.size() / 2], 0.0025);
    EXPECT_LT(p99, 0.07);
}

// The reader's sampling against its own density (chi-square, pdf and f carried by every sample)
// and its estimate of the albedo against a quadrature of the file's f cos -- on the file of the
// shipped paper table, through the Bsdf a renderer would use. The quadrature runs in theta
// (d omega = sin theta d theta d phi, 2000 x 400 midpoints) because the paper's narrow peak at
// normal incidence and the VNDF warp's density near the mirror (which goes as 1 / theta_m: the
// grid's first cell is linear in u, the solid angle cubic) need it; the chi-square helper's
// (cos theta, phi) cells resolve neither at the pole, so its directions stay off it.
TEST(RglExport, TheReadersSamplingDrawsItsDensity) {
    RglExportOptions o;
    o.resolution = 16;
    const RglMaterial m(round_trip(export_rgl(BrdfTable::load(kPaper), o)));
    for (double theta : {0.0, 5.0, 35.0, 70.0}) {
        const Vec3 wo = direction_deg(theta, 20);
        if (theta > 0) {
            const test::Chi2Result r = test::bsdf_sampling_chi2(m, wo, 200000, 5);
            std::printf("theta %.0f: chi2 %.1f, p %.3g\n", theta, r.statistic, r.p_value);
            EXPECT_GT(r.p_value, test::sidak(0.01, 3)) << theta;
        }
        const test::SampledAlbedo a = test::sampled_albedo(m, wo, 200000, 7, 1);
        const double quad = test::quadrature_albedo(m, wo, 2000, 400);
        std::printf("  albedo sampled %.5f +- %.5f, quadrature %.5f\n", a.mean, a.stderr_, quad);
        EXPECT_NEAR(a.mean, quad, 4 * a.stderr_ + 1e-3 * quad) << theta;
    }
}

struct Fidelity {
    int resolution;
    double rms, median, mirror, retro;  // bounds
};

// The shipped tables: what survives the format, the figures docs/rgl-export.md and the README
// give (measured at 10^4 random pairs below 80 deg, the same seed; each bound a little above
// the measured value). The narrow retro-reflection peak is what the format loses: its half
// vector is wi itself, where the grid has no reason to be dense.
TEST(RglExport, TheShippedTablesSurviveAsDocumented) {
    const struct {
        const std::string& path;
        std::vector<Fidelity> bounds;
    } cases[] = {
        {kPaper,
         {{16, 0.125, 0.033, 0.088, 0.28},
          {32, 0.092, 0.026, 0.017, 0.16},
          {64, 0.051, 0.011, 0.0065, 0.13}}},
        {kInked, {{32, 0.23, 0.04, 0.026, 0.52}, {64, 0.14, 0.018, 0.0075, 0.42}}},
    };
    for (const auto& c : cases) {
        const BrdfTable table = BrdfTable::load(c.path);
        double previous = 1e9;
        for (const Fidelity& b : c.bounds) {
            RglExportOptions o;
            o.resolution = b.resolution;
            const RglFidelity f = compare_rgl(round_trip(export_rgl(table, o)), table, 10000, 1);
            std::printf(
                "%s resolution %d: RMS %.2f %%, median %.2f %%, p90 %.2f %%, mirror %.2f %%, retro %.2f %%\n",
                c.path.c_str(), b.resolution, 100 * f.rms_rel, 100 * f.median_abs_rel, 100 * f.p90_abs_rel,
                100 * f.mirror_rms_rel, 100 * f.retro_rms_rel);
            EXPECT_LT(f.rms_rel, b.rms) << b.resolution;
            EXPECT_LT(f.median_abs_rel, b.median) << b.resolution;
            EXPECT_LT(f.mirror_rms_rel, b.mirror) << b.resolution;
            EXPECT_LT(f.retro_rms_rel, b.retro) << b.resolution;
            EXPECT_LT(f.rms_rel, previous);  // finer grids, closer files
            previous = f.rms_rel;
        }
    }
}

// A material the format was designed for -- an anisotropic GGX lobe over Lambert, captured as
// a table at four azimuths -- exported with phi_i over the whole circle.
TEST(RglExport, AnAnisotropicTableKeepsItsAzimuths) {
    const BrdfTable table(test::capture_analytic({0.2, 0.5, 0.15, 0.4}, {0, 20, 40, 60, 80},
                                                 {0, 45, 90, 135, 180, 225, 270, 315}, 20000, 21));
    ASSERT_FALSE(table.data().isotropic);
    RglExportOptions o;
    o.resolution = 32;
    o.phi_count = 33;  // 11.25 deg apart: the slices blend at equal s, not equal directions
    const TensorFile tf = export_rgl(table, o);
    const RglBsdf file = round_trip(tf);
    EXPECT_FALSE(file.isotropic());
    EXPECT_NEAR(file.phi_i_rad().front(), -kPi, 1e-6);
    EXPECT_NEAR(file.phi_i_rad().back(), kPi, 1e-6);
    const RglFidelity f = compare_rgl(file, table, 10000, 2);
    std::printf("anisotropic GGX: RMS %.2f %%, median %.2f %%, mirror %.2f %%, retro %.2f %%\n",
                100 * f.rms_rel, 100 * f.median_abs_rel, 100 * f.mirror_rms_rel, 100 * f.retro_rms_rel);
    EXPECT_LT(f.rms_rel, 0.105);
    EXPECT_LT(f.median_abs_rel, 0.028);
    EXPECT_LT(f.mirror_rms_rel, 0.01);
    // Turning the sheet turns the file's lobe: the mirror at phi 0 and at phi 90 differ as the
    // table's do (alpha 0.15 along x, 0.4 along y).
    const Vec3 wi0 = direction_deg(50, 0), wi90 = direction_deg(50, 90);
    const double t0 = table.f(wi0, mirror_direction(wi0))[0], t90 = table.f(wi90, mirror_direction(wi90))[0];
    const double f0 = file.f(wi0, mirror_direction(wi0))[0], f90 = file.f(wi90, mirror_direction(wi90))[0];
    std::printf("mirror at 50 deg: table %.3f / %.3f, file %.3f / %.3f\n", t0, t90, f0, f90);
    EXPECT_NEAR(f0 / f90, t0 / t90, 0.1 * t0 / t90);
}

TEST(RglExport, TheRgbVariantHoldsTheTablesLinearSrgb) {
    const BrdfTable table = BrdfTable::load(kInked);
    RglExportOptions o;
    o.rgb = true;
    const TensorFile tf = export_rgl(table, o);
    EXPECT_TRUE(tf.has("rgb"));
    EXPECT_FALSE(tf.has("spectra"));
    EXPECT_FALSE(tf.has("wavelengths"));
    const RglBsdf file = round_trip(tf);
    ASSERT_TRUE(file.rgb());
    EXPECT_EQ(file.channel_count(), 3);
    const RglFidelity f = compare_rgl(file, table, 10000, 3);
    std::printf("inked, RGB: RMS %.2f %%, median %.2f %%\n", 100 * f.rms_rel, 100 * f.median_abs_rel);
    EXPECT_LT(f.rms_rel, 0.23);
    EXPECT_LT(f.median_abs_rel, 0.04);
    // Cyan: more blue-green than red, in the file as on the sheet.
    const std::vector<double> c = file.f(direction_deg(30, 0), direction_deg(20, 120));
    EXPECT_GT(c[2], 2 * c[0]);
}

TEST(RglBsdf, RefusesFilesTheRenderersWouldRefuseNamingTheField) {
    RglExportOptions o;
    o.resolution = 8;
    const TensorFile good = export_rgl(BrdfTable::load(kPaper), o);
    auto message = [](const TensorFile& f) {
        try {
            RglBsdf(f, "bad.bsdf");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    auto without = [&](const std::string& name, TensorField* replacement = nullptr) {
        TensorFile f;
        for (const TensorField& g : good.fields())
            if (g.name != name)
                f.add(g);
            else if (replacement)
                f.add(*replacement);
        return f;
    };
    EXPECT_NE(message(without("sigma")).find("bad.bsdf: no field 'sigma'"), std::string::npos);
    TensorField wrong = good.field("vndf", "x");
    wrong.shape = {1, 3, 8, 24};
    EXPECT_NE(message(without("vndf", &wrong)).find("vndf is [1, 3, 8, 24]"), std::string::npos)
        << message(without("vndf", &wrong));
    TensorField flat = good.field("ndf", "x");
    flat.type = TensorType::UInt8;
    flat.bytes.resize(64);
    EXPECT_NE(message(without("ndf", &flat)).find("'ndf' is uint8"), std::string::npos);
    TensorField half = good.field("phi_i", "x");  // anisotropic, over half the circle
    TensorFile f;
    f.add_floats("phi_i", {3}, {0, 1.5f, 3.1f});
    EXPECT_NE(message(f).find("no field"), std::string::npos);  // a file of one field: the first missing
    (void)half;
}

// Exactly normal, exactly retro and mirror, grazing and below the sheet: finite, and 0 below.
TEST(RglBsdf, EdgeDirectionsGiveFiniteValues) {
    RglExportOptions o;
    o.resolution = 16;
    const RglMaterial m(round_trip(export_rgl(BrdfTable::load(kPaper), o)));
    const RglBsdf& file = m.file();
    const Vec3 n{0, 0, 1}, grazing = normalize(Vec3{1, 0, 1e-12}), below{0.6, 0, -0.8};
    const Vec3 dirs[] = {n,
                         grazing,
                         direction_deg(89.999, 33),
                         direction_deg(45, 0),
                         direction_deg(45, 180),
                         direction_deg(1e-7, 90)};
    for (const Vec3& a : dirs)
        for (const Vec3& b : dirs) {
            for (double v : file.f(a, b))
                EXPECT_TRUE(std::isfinite(v) && v >= 0);
            EXPECT_TRUE(std::isfinite(file.pdf(a, b)) && file.pdf(a, b) >= 0);
        }
    for (double v : file.f(n, below))
        EXPECT_EQ(v, 0.0);
    for (double v : file.f(below, n))
        EXPECT_EQ(v, 0.0);
    EXPECT_EQ(file.pdf(n, below), 0.0);
    EXPECT_FALSE(file.sample(below, 0.3, 0.3).has_value());
    EXPECT_GT(file.f(n, n)[0], 0.0);  // normal incidence, retro = mirror
    Rng rng(8);
    for (int k = 0; k < 2000; ++k) {
        const std::optional<BsdfSample> s = m.sample(grazing, 0, rng.uniform(), rng.uniform());
        if (!s) continue;
        EXPECT_TRUE(std::isfinite(s->pdf) && s->pdf > 0);
        EXPECT_TRUE(is_finite(s->wi) && s->wi.z > 0);
    }
}

TEST(RglExport, RefusesOptionsOutOfRange) {
    const BrdfTable table = lambertian(0.5);
    RglExportOptions o;
    o.resolution = 3;
    EXPECT_THROW(export_rgl(table, o), Error);
    o.resolution = 16;
    o.theta_count = 1;
    EXPECT_THROW(export_rgl(table, o), Error);
}

}  // namespace
}  // namespace folio
