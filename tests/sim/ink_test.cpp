// Ink on a sheet: an absorbing layer with coverage and relief.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "support/models.h"

namespace folio {
namespace {

Json inked_web(double coverage, bool with_ink) {
    Json j = test::layers_json({});
    j["light"]["polarization"] = "s";
    j["incidence"]["theta_deg"] = {0, 20, 45, 75};
    j["materials"]["ink"] = {{"ior", 1.5}, {"k", 0.08}};
    j["sample"]["tile_um"] = {170, 170};
    Json comps = Json::array({{{"type", "fiber_web"},
                               {"fibers_per_layer", 20},
                               {"layers", 2},
                               {"length_um", 150},
                               {"outer_diameter_um", 20},
                               {"lumen_diameter_um", 10},
                               {"flatten", 0.5},
                               {"orientation", "random"},
                               {"material", "cellulose"}}});
    if (with_ink)
        comps.push_back({{"type", "ink"},
                         {"thickness_um", 2},
                         {"material", "ink"},
                         {"coverage", coverage},
                         {"roughness_um", 0.3}});
    j["sample"]["components"] = comps;
    j["capture"] = {{"assume_isotropic", true}};  // these tests look at R and T, not at the table's azimuths
    return j;
}

TEST(Ink, LowersReflectanceAtEveryIncidence) {
    const Report plain = test::run(inked_web(1, false), 8000, 4);
    const Report inked = test::run(inked_web(1, true), 8000, 4);
    for (size_t i = 0; i < plain.incidences.size(); ++i) {
        const Estimate& a = plain.incidences[i].reflectance[0];
        const Estimate& b = inked.incidences[i].reflectance[0];
        std::printf("theta %g: plain R %.4f +- %.4f, inked R %.4f +- %.4f\n",
                    plain.incidences[i].incidence.theta_deg, a.mean, a.stderr_, b.mean, b.stderr_);
        EXPECT_LT(b.mean + 4 * std::hypot(a.stderr_, b.stderr_), a.mean) << i;
    }
}

TEST(Ink, PartialCoverageConservesEnergy) {
    const Report r = test::run(inked_web(0.5, true), 4000, 5);
    EXPECT_NEAR(r.components[1]["coverage"].get<double>(), 0.5, 1e-12);
    for (const IncidenceResult& inc : r.incidences) {
        EXPECT_NEAR(inc.reflectance[0].mean + inc.transmittance[0].mean + inc.absorptance[0].mean +
                        inc.lost[0].mean,
                    1.0, 1e-9);
        EXPECT_LT(inc.lost[0].mean, 1e-3);
    }
}

TEST(Ink, PartialCoverageOnAFlatTopIsAClearError) {
    Json j = test::layers_json({});
    j["materials"]["ink"] = {{"ior", 1.5}, {"k", 0.08}};
    j["sample"]["components"].push_back(
        {{"type", "ink"}, {"thickness_um", 2}, {"material", "ink"}, {"coverage", 0.5}, {"roughness_um", 0}});
    try {
        test::run(j, 10);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("partial coverage directly on a flat layer top"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace folio
