// Bad input gives a clear error that names the file, the key and what was expected.
#include "folio/model/model_spec.h"

#include <gtest/gtest.h>

#include <fstream>

#include "folio/error.h"
#include "folio/run/simulate.h"
#include "support/models.h"

namespace folio {
namespace {

std::string error_of(const Json& j) {
    try {
        const ModelSpec m = parse_model(j, "bad.model.json");
        SimOptions o;
        o.rays = 10;
        o.threads = 1;
        simulate(m, o);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

void expect_error(const Json& j, const std::string& fragment) {
    const std::string e = error_of(j);
    EXPECT_NE(e.find(fragment), std::string::npos)
        << "got: '" << e << "', expected to contain: '" << fragment << "'";
    EXPECT_EQ(e.rfind("bad.model.json", 0), 0u) << e;
}

Json good() {
    return test::layers_json({});
}

TEST(ModelSpec, TheExampleModelParses) {
    const ModelSpec m =
        load_model(std::string(FOLIO_SOURCE_DIR) + "/assets/models/scallan-borch-10.model.json");
    EXPECT_EQ(m.wavelengths_nm.size(), 1u);
    EXPECT_EQ(m.components.size(), 1u);
}

// The demo's sheet is the matte-coated grade preset: the same materials and microstructure
// (only the capture differs: 8 wavelengths, both sides), and its printed variant is that sheet
// under a 1 um film of the library's process cyan -- so the demo cannot drift from the grade.
TEST(ModelSpec, TheDemoSheetIsTheMatteCoatedGrade) {
    const std::string models = std::string(FOLIO_SOURCE_DIR) + "/assets/models/";
    const auto read = [&](const std::string& file) {
        std::ifstream in(models + file);
        return Json::parse(in);
    };
    const Json grade = read("grades/matte-coated-60.model.json");
    const Json paper = read("default-paper.model.json");
    const Json printed = read("default.model.json");
    EXPECT_EQ(paper["materials"], grade["materials"]);
    EXPECT_EQ(paper["sample"], grade["sample"]);
    EXPECT_EQ(paper["capture"]["sides"], "both");

    Json printed_materials = printed["materials"];
    ASSERT_EQ(printed_materials["ink"], Json({{"library", "ink-cyan"}}));
    printed_materials.erase("ink");
    EXPECT_EQ(printed_materials, grade["materials"]);
    Json printed_sample = printed["sample"];
    const Json ink = printed_sample["components"].back();
    EXPECT_EQ(ink["type"], "ink");
    EXPECT_EQ(ink["material"], "ink");
    EXPECT_DOUBLE_EQ(ink["thickness_um"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(ink["coverage"].get<double>(), 1.0);
    printed_sample["components"].erase(printed_sample["components"].size() - 1);
    EXPECT_EQ(printed_sample, grade["sample"]);
    for (const Json* j : {&paper, &printed}) {
        EXPECT_EQ((*j)["light"], paper["light"]);
        EXPECT_EQ((*j)["incidence"], grade["incidence"]);
        EXPECT_EQ((*j)["capture"], paper["capture"]);
    }
    // Both parse as models.
    EXPECT_EQ(load_model(models + "default-paper.model.json").components.size(), 2u);
    EXPECT_EQ(load_model(models + "default.model.json").components.size(), 3u);
}

// A turbid slab's keys: the asymmetry inside (-1, 1), an index from "ior" or "material" (not
// both), absorption once, a solid fraction only with a solid.
TEST(ModelSpec, TurbidKeys) {
    const auto turbid = [](const Json& extra) {
        Json j = good();
        Json c = {{"type", "turbid"}, {"thickness_um", 100}, {"mu_s_per_mm", 10}};
        for (const auto& [k, v] : extra.items())
            c[k] = v;
        j["sample"]["components"] = Json::array({c});
        return j;
    };
    EXPECT_EQ(error_of(turbid({{"g", 0.9}, {"ior", 1.5}})), "");
    expect_error(turbid({{"g", 1.0}}),
                 "sample.components[0].g: the Henyey-Greenstein asymmetry must lie in (-1, 1)");
    expect_error(turbid({{"g", {{"nm", {400, 700}}, {"g", {0.5, -1.2}}}}}), "components[0].g: the Henyey");
    expect_error(turbid({{"mu_s_per_mm", -1}}), "sample.components[0].mu_s_per_mm: expected a number >= 0");
    expect_error(turbid({{"ior", 1.5}, {"material", "cellulose"}}),
                 "components[0].ior: give \"ior\" or \"material\"");
    expect_error(turbid({{"material", "cellulose"}, {"mu_a_per_mm", 1}}),
                 "components[0].mu_a_per_mm: the material \"cellulose\" absorbs already");
    expect_error(turbid({{"solid_fraction", 0.5}}), "components[0].solid_fraction: only with \"material\"");
    expect_error(turbid({{"material", "cellulose"}, {"solid_fraction", 1.5}}),
                 "solid_fraction: expected a fraction");
    expect_error(turbid({{"material", "pulp"}}), "components[0].material: no material named 'pulp'");
    Json missing = turbid({});
    missing["sample"]["components"][0].erase("mu_s_per_mm");
    expect_error(missing, "components[0].mu_s_per_mm");
}

TEST(ModelSpec, MalformedJsonNamesLineAndColumn) {
    try {
        parse_json_text("{\n  \"name\": \"x\",\n  \"light\": { \"wavelengths_nm\": [670,] }\n}", "m.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("m.json:3:", 0), 0u) << e.what();
        EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
    }
}

TEST(ModelSpec, UnknownMissingAndWrongKeys) {
    Json j = good();
    j["rays_per_incidance"] = 5;
    expect_error(j, "rays_per_incidance: unknown key");
    j = good();
    j["sample"]["components"][0]["thikness_um"] = 5;
    expect_error(j, "sample.components[0].thikness_um: unknown key");
    j = good();
    j.erase("light");
    expect_error(j, "light: missing required key");
    j = good();
    j["sample"]["components"][0]["count"] = "ten";
    expect_error(j, "sample.components[0].count: expected an integer, got a string");
    j = good();
    j["sample"]["components"][0]["type"] = "lasagne";
    expect_error(j, "unknown component type 'lasagne'");
    j = good();
    j["sample"]["components"][0]["material"] = "unobtainium";
    expect_error(j, "no material named 'unobtainium'");
}

TEST(ModelSpec, PhysicallyImpossibleValues) {
    Json j = good();
    j["sample"]["components"][0]["thickness_um"] = -5;
    expect_error(j, "thickness_um: expected a number > 0, got -5");
    j = good();
    j["sample"]["tile_um"] = {100, 0};
    expect_error(j, "sample.tile_um");
    j = good();
    j["materials"]["cellulose"]["ior"] = 0;
    expect_error(j, "materials.cellulose.ior: expected a number > 0");
    j = good();
    j["materials"]["cellulose"]["ior"] = -1.5;
    expect_error(j, "materials.cellulose.ior");
    j = good();
    j["incidence"]["theta_deg"] = {0, 90};
    expect_error(j, "incidence.theta_deg: incidence angles must lie in [0, 90) degrees, got 90");
    j = good();
    j["incidence"]["theta_deg"] = {-1};
    expect_error(j, "incidence.theta_deg");
    j = good();
    j["rays_per_incidence"] = 1e15;
    expect_error(j, "rays_per_incidence: expected an integer in [1, 10000000000]");
    j = good();
    j["rays_per_incidence"] = 0;
    expect_error(j, "rays_per_incidence");
    j = good();
    j["light"]["polarization"] = "circular";
    expect_error(j, "light.polarization: polarization 'circular' is not one of");
    j = good();
    j["materials"]["cellulose"]["k"] = 0.1;
    expect_error(j, "give either k or absorption_per_um");
    j = good();
    j["sample"]["backing"] = "grey";
    expect_error(j, "sample.backing: expected \"none\", \"black\" or \"white\"");
    j = good();
    j["capture"] = {{"sampling", "halton"}};
    expect_error(j, "capture.sampling: expected \"random\" or \"sobol\", got \"halton\"");
}

TEST(ModelSpec, WavelengthOutsideAMaterialTable) {
    Json j = good();
    j["materials"]["cellulose"]["ior"] = {{"nm", {400, 600}}, {"n", {1.57, 1.55}}};
    expect_error(j, "materials.cellulose.ior: wavelength 670 nm is outside the table's range [400, 600] nm");
}

TEST(ModelSpec, FormationCellsMustTileThePeriodicSample) {
    Json j = good();
    j["sample"]["components"] = Json::array({{{"type", "formation"},
                                              {"mean_layers", 5},
                                              {"distribution", "poisson"},
                                              {"cell_um", 30},
                                              {"material", "cellulose"},
                                              {"thickness_um", 5},
                                              {"gap_um", 5}}});
    expect_error(j, "cell_um 30 must divide the tile's x size 100 um");
    j["sample"]["components"][0]["distribution"] = "gaussian";
    j["sample"]["components"][0]["cell_um"] = 50;
    expect_error(j, "sample.components[0].sigma: missing required key");
}

TEST(ModelSpec, HalfspaceMustBeLowest) {
    Json j = good();
    j["sample"]["components"].push_back({{"type", "halfspace"}, {"material", "cellulose"}});
    expect_error(j, "halfspace must be the first (lowest) component");
}

}  // namespace
}  // namespace folio

namespace folio {
namespace {

Json aligned_web_model(const std::vector<double>& phi_deg) {
    Json j = test::layers_json({});
    j["incidence"]["phi_deg"] = phi_deg;
    j["sample"]["tile_um"] = {150, 150};
    j["sample"]["components"] = Json::array({{{"type", "fiber_web"},
                                              {"fibers_per_layer", 4},
                                              {"layers", 1},
                                              {"length_um", 100},
                                              {"outer_diameter_um", 20},
                                              {"lumen_diameter_um", 10},
                                              {"flatten", 0.5},
                                              {"orientation", "aligned"},
                                              {"material", "cellulose"}}});
    return j;
}

// One azimuth writes an isotropic table: refused for an anisotropic sample, naming the component
// and the fix, unless the model assumes isotropy -- which the table then records.
TEST(ModelSpec, AnisotropicSampleWithOneAzimuthIsRefused) {
    expect_error(aligned_web_model({0}),
                 "sample.components[0].type: fiber_web is anisotropic (its fibres are aligned)");
    expect_error(aligned_web_model({0}), "sample phi_deg over [0, 360)");
    expect_error(aligned_web_model({0}), "\"assume_isotropic\": true");
    Json rough_ink = test::layers_json({});
    rough_ink["materials"]["ink"] = {{"ior", 1.5}, {"k", 0.08}};
    rough_ink["sample"]["components"].push_back(
        {{"type", "ink"}, {"thickness_um", 2}, {"material", "ink"}, {"coverage", 1}, {"roughness_um", 0.3}});
    expect_error(rough_ink, "sample.components[1].type: ink is anisotropic");
    // Flat ink, random webs, layers: isotropic, accepted.
    rough_ink["sample"]["components"][1]["roughness_um"] = 0;
    EXPECT_EQ(error_of(rough_ink), "");

    SimOptions o;
    o.rays = 200;
    o.threads = 1;
    o.capture_table = true;
    Json assumed = aligned_web_model({0});
    assumed["capture"] = {{"assume_isotropic", true}};
    const Report r = simulate(parse_model(assumed, "assumed.model.json"), o);
    ASSERT_TRUE(r.table);
    EXPECT_TRUE(r.table->isotropic);
    EXPECT_TRUE(r.table->isotropy_assumed);
    const std::vector<uint8_t> bytes = encode_gbrdf(*r.table);
    const TableData back = decode_gbrdf(bytes.data(), bytes.size(), "assumed");
    EXPECT_TRUE(back.isotropy_assumed);

    const Report sampled =
        simulate(parse_model(aligned_web_model({0, 90, 180, 270}), "sampled.model.json"), o);
    EXPECT_FALSE(sampled.table->isotropic);
    EXPECT_FALSE(sampled.table->isotropy_assumed);
}

// A sample that cannot fit in memory is refused at parse, before anything is allocated, with
// the estimate: 10^9 spheres, an absurd tile of formation cells.
TEST(ModelSpec, WhatCannotFitInMemoryIsRefusedWithTheEstimate) {
    Json spheres = test::layers_json({});
    spheres["sample"]["tile_um"] = {1000, 1000};
    spheres["sample"]["components"] = Json::array({{{"type", "spheres"},
                                                    {"radius_um", 0.1},
                                                    {"volume_fraction", 0.3},
                                                    {"thickness_um", 100},
                                                    {"material", "cellulose"}}});
    expect_error(spheres, "sample.components[0].type: the sample needs an estimated");
    expect_error(spheres, "spheres (7.2e+09 spheres");
    Json tile = test::layers_json({});
    tile["sample"]["tile_um"] = {1e7, 1e7};
    tile["sample"]["components"] = Json::array({{{"type", "formation"},
                                                 {"mean_layers", 5},
                                                 {"distribution", "poisson"},
                                                 {"cell_um", 50},
                                                 {"material", "cellulose"},
                                                 {"thickness_um", 5},
                                                 {"gap_um", 5}}});
    expect_error(tile, "formation (4e+10 formation cells");
    // The same at a sensible size parses.
    tile["sample"]["tile_um"] = {100, 100};
    EXPECT_NO_THROW(parse_model(tile, "ok.model.json"));
}

}  // namespace
}  // namespace folio
