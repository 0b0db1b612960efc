// Hollow fibres and fibre webs: exact intersection, the drop without interpenetration, and the
// stiff cases.
#include "folio/geometry/fibres.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/error.h"
#include "support/models.h"

namespace folio {
namespace {

Json web_model(const Json& web, double tile_x, double tile_y) {
    Json j = test::layers_json({});
    j["sample"]["tile_um"] = {tile_x, tile_y};
    j["sample"]["components"] = Json::array({web});
    j["capture"] = {{"assume_isotropic", true}};  // these tests look at R and T, not at the table's azimuths
    return j;
}

Json web(const Json& orientation, int per_layer, int layers, double length, double flatten,
         double lumen = 10) {
    return {{"type", "fiber_web"}, {"fibers_per_layer", per_layer}, {"layers", layers},
            {"length_um", length}, {"outer_diameter_um", 20},       {"lumen_diameter_um", lumen},
            {"flatten", flatten},  {"orientation", orientation},    {"material", "cellulose"}};
}

TEST(EllipticCylinder, IntersectionIsOnTheSurface) {
    EllipticCylinder c;
    c.centre = {50, 40, 12};
    c.angle_rad = 0.7;
    c.half_length = 100;
    c.a = 10;
    c.b = 2.5;
    std::mt19937_64 gen(2);
    std::uniform_real_distribution<double> u(-1, 1);
    int hits = 0;
    for (int k = 0; k < 2000; ++k) {
        const Vec3 o = c.centre + Vec3{150 * u(gen), 150 * u(gen), 30 * u(gen)};
        const Vec3 target = c.centre + Vec3{80 * u(gen), 80 * u(gen), 2 * u(gen)};
        const Vec3 d = normalize(target - o);
        double t;
        Vec3 n;
        if (!c.intersect(o, d, 0, 1e9, t, n)) continue;
        ++hits;
        const Vec3 p = o + d * t;
        // On the surface: just inside along -n, just outside along +n.
        EXPECT_TRUE(c.contains(p - n * 1e-7));
        EXPECT_FALSE(c.contains(p + n * 1e-7));
        EXPECT_NEAR(length(n), 1.0, 1e-12);
    }
    EXPECT_GT(hits, 200);
}

TEST(FibreWeb, ContactHeightIsTheMaximumOverTheCommonFootprint) {
    // Against a brute-force grid over F's footprint, for crossing, oblique and nearly parallel pairs.
    std::mt19937_64 gen(8);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 40; ++k) {
        EllipticCylinder F, G;
        F.half_length = 60;
        G.half_length = 45;
        F.a = 10;
        G.a = 7;
        F.b = 3;
        G.b = 5;
        F.centre = {0, 0, 0};
        G.centre = {100 * u(gen) - 50, 30 * u(gen) - 15, 0};
        F.angle_rad = 0.3;
        G.angle_rad = 0.3 + (k % 3 == 0 ? 0.01 : (k % 3 == 1 ? 1.2 : 0.3)) * (u(gen) - 0.5);
        double brute = -1;
        const Vec3 uF = F.axis(), vF{-uF.y, uF.x, 0};
        for (int i = 0; i <= 600; ++i)
            for (int j = 0; j <= 200; ++j) {
                const double s = -F.half_length + 2 * F.half_length * i / 600.0,
                             l = -F.a + 2 * F.a * j / 200.0;
                const double x = s * uF.x + l * vF.x, y = s * uF.y + l * vF.y;
                const double a = F.half_thickness_at(x, y), b = G.half_thickness_at(x, y);
                if (a >= 0 && b >= 0) brute = std::max(brute, a + b);
            }
        const double c = fibre_contact_height(F, G);
        if (brute < 0) {
            EXPECT_LT(c, 0.05) << k;  // no common footprint (or a sliver the brute grid missed)
            continue;
        }
        EXPECT_GE(c, brute - 1e-9) << k;
        EXPECT_LE(c, brute + 0.02 * (F.b + G.b)) << k;
    }
}

TEST(FibreWeb, FibresDropWithoutInterpenetrating) {
    for (const Json& orientation :
         {Json("random"), Json{{"mean_deg", 0}, {"spread_deg", 15}}, Json("aligned")}) {
        FibreWebSpec s;
        s.per_layer = 40;
        s.layers = 4;
        s.length_um = 150;
        s.outer_d = 20;
        s.lumen_d = 8;
        s.flatten = 0.4;
        s.orientation = orientation.is_string()
                            ? (orientation == "random" ? FibreOrientation::Random : FibreOrientation::Aligned)
                            : FibreOrientation::Spread;
        s.spread_deg = 15;
        const double W = 300, H = 260;
        const std::vector<EllipticCylinder> placed = place_fibre_web(s, W, H, 0, 9, "test");
        ASSERT_EQ(placed.size(), 160u);
        std::mt19937_64 gen(4);
        std::uniform_real_distribution<double> u(0, 1);
        int inside = 0, tested = 0;
        for (size_t i = 0; i < placed.size(); ++i) {
            const EllipticCylinder& f = placed[i];
            EXPECT_GE(f.centre.z - f.b, -1e-9);  // on or above the base
            for (int k = 0; k < 60; ++k) {
                // A point just inside f's surface.
                const double along = (2 * u(gen) - 1) * f.half_length, ang = 2 * kPi * u(gen);
                const Vec3 local{along, 0.999 * f.a * std::cos(ang), 0.999 * f.b * std::sin(ang)};
                const double cu = std::cos(f.angle_rad), su = std::sin(f.angle_rad);
                const Vec3 p =
                    f.centre + Vec3{cu * local.x - su * local.y, su * local.x + cu * local.y, local.z};
                for (size_t j = 0; j < placed.size(); ++j) {
                    if (j == i) continue;
                    for (int sx = -1; sx <= 1; ++sx)
                        for (int sy = -1; sy <= 1; ++sy) {
                            EllipticCylinder g = placed[j];
                            g.centre = g.centre + Vec3{sx * W, sy * H, 0};
                            g.a *= 0.999;  // contact is allowed
                            g.b *= 0.999;
                            inside += g.contains(p);
                        }
                }
                ++tested;
            }
        }
        EXPECT_EQ(inside, 0) << orientation.dump() << ": " << inside << " of " << tested
                             << " surface points inside another fibre";
    }
}

TEST(FibreWeb, StiffCasesBuildAndConserveEnergy) {
    // No lumen, strongly flattened fibres, random (so crossing the tile's edges), a web taller
    // than the tile is wide, and grazing incidence.
    const std::vector<Json> models = {
        web_model(web("random", 8, 3, 100, 0.05, 0), 130, 130),
        web_model(web("aligned", 6, 30, 100, 1.0, 10), 125, 125),
    };
    for (const Json& m : models) {
        Json j = m;
        j["incidence"]["theta_deg"] = {0, 89.9};
        // (With some absorption: a lossless fibre can trap light by total internal reflection
        // for ever, which the safety caps would then report as lost.)
        const Report r = test::run(j, 3000);
        for (const IncidenceResult& inc : r.incidences) {
            EXPECT_NEAR(inc.reflectance[0].mean + inc.transmittance[0].mean + inc.absorptance[0].mean +
                            inc.lost[0].mean,
                        1.0, 1e-9);
            EXPECT_LT(inc.lost[0].mean, 1e-3);
            EXPECT_TRUE(std::isfinite(inc.reflectance[0].mean));
        }
    }
    // The tall web is taller than the tile is wide.
    Json tall = models[1];
    const Report r = test::run(tall, 100);
    EXPECT_GT(r.components[0]["height_um"].get<double>(), 125.0);
}

TEST(FibreWeb, TileShorterThanAFibreIsAClearError) {
    const Json j = web_model(web("random", 4, 1, 200, 0.5), 150, 150);
    try {
        test::run(j, 10);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("must be longer than a fibre"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace folio
