// Spheres and coatings: packing, nested media, energy, and the stiff cases.
#include "folio/geometry/spheres.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/theory/stack_of_plates.h"
#include "folio/transport/path_tracer.h"
#include "support/models.h"

namespace folio {
namespace {

Json sphere_model(const Json& component, double tile = 20, const std::string& backing = "none") {
    Json j = test::layers_json({});
    j["materials"]["calcite"] = {{"ior", 1.6}};
    j["materials"]["binder"] = {{"ior", 1.1}};
    j["materials"]["matched"] = {{"ior", 1.1}};
    j["sample"]["tile_um"] = {tile, tile};
    j["sample"]["backing"] = backing;
    j["sample"]["components"] = Json::array({component});
    return j;
}

TEST(SpherePacking, ReachesTheTargetWithoutOverlap) {
    const PackingResult p = pack_spheres(10, 12, 0, 5, 0.5, 0.3, 7);
    ASSERT_TRUE(p.reached);
    EXPECT_NEAR(p.achieved_fraction, 0.3, 4.0 / 3.0 * 3.14159 * 0.125 / (10 * 12 * 5));
    for (size_t i = 0; i < p.spheres.size(); ++i) {
        EXPECT_GE(p.spheres[i].centre.z, 0.5 - 1e-12);
        EXPECT_LE(p.spheres[i].centre.z, 4.5 + 1e-12);
        for (size_t j = i + 1; j < p.spheres.size(); ++j) {
            Vec3 e = p.spheres[i].centre - p.spheres[j].centre;
            e.x -= 10 * std::round(e.x / 10);
            e.y -= 12 * std::round(e.y / 12);
            ASSERT_GE(length(e), 1.0 - 1e-9) << i << " " << j;  // touching allowed, no overlap
        }
    }
    // Periodic copies: every sphere crossing a side appears on the other side too.
    const std::vector<Sphere> all = with_periodic_copies(p.spheres, 10, 12);
    EXPECT_GT(all.size(), p.spheres.size());
}

TEST(SpherePacking, ATargetAboveTheJammingLimitSaysTheMaximum) {
    const Json j = sphere_model({{"type", "spheres"},
                                 {"radius_um", 0.5},
                                 {"volume_fraction", 0.5},
                                 {"thickness_um", 3},
                                 {"material", "calcite"}},
                                6);
    try {
        test::run(j, 100);
        FAIL();
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("volume_fraction 0.5 is above what random insertion reaches ("),
                  std::string::npos)
            << what;
        EXPECT_NE(what.find("sample.components[0] (spheres)"), std::string::npos) << what;
    }
    // A pack near its maximum still builds and traces.
    const Json near = sphere_model({{"type", "spheres"},
                                    {"radius_um", 0.5},
                                    {"volume_fraction", 0.28},
                                    {"thickness_um", 3},
                                    {"material", "calcite"}},
                                   6);
    const Report r = test::run(near, 2000);
    EXPECT_NEAR(r.incidences[0].reflectance[0].mean + r.incidences[0].transmittance[0].mean, 1.0, 1e-9);
}

TEST(Spheres, LosslessSpheresConserveEnergy) {
    Json j = sphere_model({{"type", "spheres"},
                           {"radius_um", 0.5},
                           {"volume_fraction", 0.3},
                           {"thickness_um", 4},
                           {"material", "calcite"}});
    j["incidence"]["theta_deg"] = {0, 60};
    const Report r = test::run(j, 4000);
    for (const IncidenceResult& inc : r.incidences) {
        EXPECT_NEAR(inc.reflectance[0].mean + inc.transmittance[0].mean, 1.0, 1e-9);
        EXPECT_EQ(inc.lost[0].mean, 0.0);
        EXPECT_GT(inc.reflectance[0].mean, 0.1);
        EXPECT_EQ(inc.mode, PolarizationMode::Stokes);
    }
}

TEST(Spheres, IndexMatchedSpheresAreInvisible) {
    Json j = sphere_model({{"type", "spheres"},
                           {"radius_um", 0.5},
                           {"volume_fraction", 0.3},
                           {"thickness_um", 4},
                           {"material", "matched"}});
    j["materials"]["matched"]["ior"] = 1.0;
    const Report r = test::run(j, 2000);
    EXPECT_EQ(r.incidences[0].reflectance[0].mean, 0.0);
    EXPECT_EQ(r.incidences[0].transmittance[0].mean, 1.0);
}

// Pigment of the binder's own index, fully embedded (binder_fill 1): the coating must be
// exactly a flat binder slab, a single Scallan-Borch layer -- nested media resolved right.
TEST(Coating, PigmentMatchedToItsBinderIsAFlatSlab) {
    for (double theta : {0.0, 50.0}) {
        Json j = sphere_model({{"type", "coating"},
                               {"radius_um", 0.5},
                               {"volume_fraction", 0.3},
                               {"thickness_um", 4},
                               {"pigment", "matched"},
                               {"binder", "binder"},
                               {"binder_fill", 1.0}});
        j["incidence"]["theta_deg"] = {theta};
        j["light"]["polarization"] = "s";
        const Report r = test::run(j, 20000, 5);
        theory::SheetSpec s;
        s.layers = 1;
        s.ior = 1.1;
        s.thickness_um = 4;
        s.theta_deg = theta;
        const double expected = theory::stack_of_plates(s, Polarization::S).reflectance;
        const Estimate& R = r.incidences[0].reflectance[0];
        EXPECT_TRUE(test::within(R.mean, expected, R.stderr_, 2e-4))
            << theta << ": " << R.mean << " vs " << expected;
    }
}

TEST(Coating, SpheresStickingOutOfTheBinder) {
    Json j = sphere_model({{"type", "coating"},
                           {"radius_um", 0.5},
                           {"volume_fraction", 0.3},
                           {"thickness_um", 4},
                           {"pigment", "calcite"},
                           {"binder", "binder"},
                           {"binder_fill", 0.6}});
    j["incidence"]["theta_deg"] = {0, 75};
    const Report r = test::run(j, 4000);
    for (const IncidenceResult& inc : r.incidences) {
        EXPECT_NEAR(inc.reflectance[0].mean + inc.transmittance[0].mean, 1.0, 1e-9);
        EXPECT_EQ(inc.lost[0].mean, 0.0);
    }
    EXPECT_EQ(r.components[0]["binder_fill"], 0.6);
}

TEST(Spheres, TouchingSpheresTraceCleanly) {
    // Two spheres touching at one point; rays aimed at and around the contact point (and
    // grazing it) must conserve energy and leave no NaN.
    std::map<std::string, Material> materials;
    Material calcite;
    calcite.name = "calcite";
    calcite.ior = SpectralCurve(1.6);
    materials["calcite"] = calcite;
    SceneBuilder builder(materials, {670}, 10, 10, Backing::None, "touching");
    SphereMedia media;
    media.inside = builder.medium("calcite");
    builder.add_geometry(sphere_geometry({{{5, 5, 1}, 1.0}, {{5, 5, 3}, 1.0}}, media));
    const std::unique_ptr<SampleScene> scene = builder.commit(4.0);
    PathSetup setup;
    setup.mode = PolarizationMode::Stokes;
    setup.wavelengths = 1;
    Rng rng(3);
    double total = 0;
    for (int k = 0; k < 4000; ++k) {
        // Incidences from normal to grazing; the tracer's own random start points cover the
        // tile, the contact point included.
        const double theta = radians(89.9 * (k % 10) / 9.0);
        setup.wi = {std::sin(theta), 0, std::cos(theta)};
        setup.s_axis = {0, 1, 0};
        PathOutcome out;
        trace_path(*scene, setup, k, rng, out);
        ASSERT_NE(out.kind, ExitKind::Lost);
        if (out.kind == ExitKind::Top || out.kind == ExitKind::Bottom) {
            ASSERT_TRUE(std::isfinite(out.weight[0]) && is_finite(out.direction));
            total += out.weight[0];
        }
    }
    EXPECT_NEAR(total / 4000, 1.0, 0.05);  // lossless: every ray leaves (weights ~1)
}

TEST(Spheres, TinyAndHugeSpheresResolveExactly) {
    // A single sphere geometry probed directly: the double-precision re-intersection puts the
    // hit on the surface to a relative 1e-12 for radii from 1 nm to 1 m.
    for (double r : {1e-3, 0.5, 1e6}) {
        const Vec3 c{3 * r, 2 * r, 5 * r};
        GeometrySource src = sphere_geometry({{c, r}}, {});
        const Vec3 o = c + Vec3{-10 * r, 0.3 * r, 0.2 * r};
        const Vec3 d{1, 0, 0};
        const SurfaceHit h = src.surfaces->resolve(0, o, d, 10 * r);
        EXPECT_NEAR(length(o + d * h.t - c), r, 1e-12 * r) << r;
        EXPECT_NEAR(length(h.normal), 1.0, 1e-12);
    }
}

}  // namespace
}  // namespace folio
