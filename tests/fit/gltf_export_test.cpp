// folio-fit --export-gltf: the glTF material fitted to a table captured from a glTF material
// recovers its factors; on the default sheets it stays within the stated errors of the lobes;
// the document is a glTF 2.0 asset with the factors the fit found.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/fit/gltf_export.h"
#include "folio/fit/lobe_fit.h"
#include "support/analytic_table.h"

namespace folio::fit {
namespace {

const std::string kTables = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/";

// The truth: base 0.6, roughness 0.45, specularFactor 0.8 (F90), ior 1.5 (F0 0.04 x 0.8),
// captured by Monte Carlo at one wavelength (which linear sRGB sees as grey: R = G = B = f).
TEST(GltfExport, RecoversTheFactorsOfACapturedGltfMaterial) {
    GltfMaterialParams truth;
    truth.base_color = {0.6, 0.6, 0.6};
    truth.roughness = 0.45;
    truth.specular = 0.8;
    truth.ior = 1.5;
    GltfPbrBsdf::Params p = gltf_bsdf(truth).params();
    p.base = Spectrum(1, 0.6);
    p.dielectric_f0 = Spectrum(1, 0.04 * 0.8);
    const GltfPbrBsdf one(p);
    const BrdfTable table(test::capture_bsdf(one, {550.0}, {0, 20, 40, 60, 75, 85}, {0}, 200000, 3));
    const GltfFit f = fit_gltf_material(table, one, "captured");
    const GltfMaterialParams& m = f.material;
    const double f0 = gltf_f0_of_ior(m.ior) * m.specular;
    std::printf("base %.4f %.4f %.4f roughness %.4f specular (F90) %.4f ior %.3f (F0 %.4f); l2_cos %.4f\n",
                m.base_color[0], m.base_color[1], m.base_color[2], m.roughness, m.specular, m.ior, f0,
                f.errors.l2_cos);
    for (double c : m.base_color)
        EXPECT_NEAR(c, 0.6, 0.02);
    EXPECT_NEAR(m.roughness, 0.45, 0.03);
    EXPECT_NEAR(m.specular, 0.8, 0.12);
    EXPECT_NEAR(f0, 0.032, 0.01);
    // Its own BRDF against the capture: what is left is the capture's noise and the table's
    // facet averaging, the same as the truth's.
    EXPECT_LT(f.errors.l2_cos, 1.2 * f.lobe_errors.l2_cos + 0.01);
}

// The default sheets (docs/gltf-export.md): the paper loses to the lobes what glTF cannot hold
// (the retro lobe; the lobes' GGX amplitude free of Fresnel); the cyan print is held better by
// glTF than by the lobes, whose GGX has no Fresnel rise towards grazing.
TEST(GltfExport, TheDefaultSheetsWithinTheirStatedErrors) {
    const struct {
        std::string file;
        double l2_cos, log_rmse;
    } cases[] = {{"paper.gbrdf", 0.29, 0.038}, {"inked.gbrdf", 0.46, 0.056}};
    for (const auto& c : cases) {
        const BrdfTable table = BrdfTable::load(kTables + c.file);
        FitOptions o;
        const FitResult lobes = fit_table(table, o);
        const GltfFit g = fit_gltf_material(table, FitModel(lobes.params), "sheet");
        const GltfMaterialParams& m = g.material;
        std::printf(
            "%s: base %.3f %.3f %.3f roughness %.3f specular %.3f ior %.3f; glTF l2_cos %.4f log_rmse %.4f, "
            "lobes %.4f %.4f (linear sRGB)\n",
            c.file.c_str(), m.base_color[0], m.base_color[1], m.base_color[2], m.roughness, m.specular, m.ior,
            g.errors.l2_cos, g.errors.log_rmse, g.lobe_errors.l2_cos, g.lobe_errors.log_rmse);
        EXPECT_LT(g.errors.l2_cos, c.l2_cos) << c.file;
        EXPECT_LT(g.errors.log_rmse, c.log_rmse) << c.file;
        if (c.file == "inked.gbrdf") {
            EXPECT_LT(m.base_color[0], 0.05);  // cyan: no red
            EXPECT_GT(m.base_color[2], m.base_color[1]);
        }
    }
}

TEST(GltfExport, TheDocumentIsAGltfAssetWithTheFittedFactors) {
    GltfFit f;
    f.material.name = "paper";
    f.material.base_color = {0.8, 0.7, 0.6};
    f.material.roughness = 0.55;
    f.material.specular = 0.7;
    f.material.ior = 3.9;
    const nlohmann::json d = nlohmann::json::parse(gltf_material_document(f, {{"table", "t.gbrdf"}}));
    EXPECT_EQ(d["asset"]["version"], "2.0");
    const nlohmann::json& m = d["materials"][0];
    EXPECT_EQ(m["name"], "paper");
    EXPECT_EQ(m["pbrMetallicRoughness"]["baseColorFactor"], nlohmann::json({0.8, 0.7, 0.6, 1.0}));
    EXPECT_EQ(m["pbrMetallicRoughness"]["metallicFactor"], 0.0);
    EXPECT_EQ(m["pbrMetallicRoughness"]["roughnessFactor"], 0.55);
    EXPECT_EQ(m["extensions"]["KHR_materials_specular"]["specularFactor"], 0.7);
    EXPECT_EQ(m["extensions"]["KHR_materials_ior"]["ior"], 3.9);
    EXPECT_EQ(m["extras"]["folio"]["table"], "t.gbrdf");
    const std::vector<std::string> used = d["extensionsUsed"];
    EXPECT_NE(std::find(used.begin(), used.end(), "KHR_materials_specular"), used.end());
    EXPECT_NE(std::find(used.begin(), used.end(), "KHR_materials_ior"), used.end());
    EXPECT_EQ(d["meshes"][0]["primitives"][0]["material"], 0);
    EXPECT_EQ(d["scenes"][0]["nodes"].size(), 1u);
}

}  // namespace
}  // namespace folio::fit
