// glTF loading: what a scene gives, what a broken file says, subdivision.
#include <cmath>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/fit/gltf_material.h"
#include "folio/render/gltf_loader.h"
#include "folio/render/render_scene.h"
#include "render_support.h"
#include "support/analytic_table.h"
#include "support/errors.h"

namespace folio::render {
namespace {

using test::error_of;

TEST(Gltf, LoadsMeshesMaterialsCameraAndLights) {
    test::GltfBuilder b;
    const int m = b.material("paper", {0.9, 0.8, 0.7}, 0.0, 0.5, {0, 0, 0}, 0.0);
    b.mesh("page", test::quad_xz(0.2, 0.3), m, nullptr, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.5, 0, 1});
    b.camera(0.6, {0, 1, 1}, {0, 0, 0});
    b.light("point", {1, 1, 1}, 3.0, {0, 2, 0}, {0, 0, 0});
    b.environment_color({0.1, 0.2, 0.3});
    const std::string path = test::temp_path("basic.gltf");
    b.write(path);
    const SceneDesc s = load_gltf(path);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].triangles.size(), 2u);
    EXPECT_NEAR(s.meshes[0].positions[0].y, 0.5, 1e-6);  // the node's translation
    EXPECT_EQ(s.find_material("paper"), 0);
    EXPECT_DOUBLE_EQ(s.materials[0].specular, 0.0);
    EXPECT_TRUE(s.camera.present);
    EXPECT_NEAR(s.camera.forward.z, -std::sqrt(0.5), 1e-9);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_NEAR(s.lights[0].position.y, 2.0, 1e-9);
    EXPECT_NEAR(s.environment.color[2], 0.3, 1e-12);
}

TEST(Gltf, AMissingBufferIsAClearError) {
    test::GltfBuilder b;
    b.mesh("page", test::quad_xz(1, 1), -1);
    b.json()["asset"] = {{"version", "2.0"}};
    const std::string path = test::temp_path("missing-buffer.gltf");
    b.write(path);
    nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
    j["buffers"][0]["uri"] = "nowhere.bin";
    std::ofstream(path) << j.dump();
    const std::string msg = error_of([&] { load_gltf(path); });
    EXPECT_NE(msg.find("missing-buffer.gltf"), std::string::npos) << msg;
    EXPECT_NE(msg.find("nowhere.bin"), std::string::npos) << msg;
}

TEST(Gltf, AnIndexOutOfRangeIsAClearError) {
    test::GltfBuilder b;
    test::MeshData q = test::quad_xz(1, 1);
    q.indices[4] = 17;
    b.mesh("page", q, -1);
    const std::string path = test::temp_path("bad-index.gltf");
    b.write(path);
    const std::string msg = error_of([&] { load_gltf(path); });
    EXPECT_NE(msg.find("index 17"), std::string::npos) << msg;
    EXPECT_NE(msg.find("out of range (4 vertices)"), std::string::npos) << msg;
}

TEST(Gltf, AnAccessorPastItsBufferIsAClearError) {
    test::GltfBuilder b;
    b.mesh("page", test::quad_xz(1, 1), -1);
    const std::string path = test::temp_path("short-buffer.gltf");
    b.write(path);
    nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
    j["accessors"][0]["count"] = 4000;
    std::ofstream(path) << j.dump();
    const std::string msg = error_of([&] { load_gltf(path); });
    EXPECT_NE(msg.find("short-buffer.gltf"), std::string::npos) << msg;
}

// A scene of one quad with one material, written to a temporary file; returns its path.
std::string one_material_scene(const std::string& file, const std::string& material) {
    test::GltfBuilder b;
    const int m = b.material(material, {0.8, 0.8, 0.8}, 0.0, 0.6);
    b.mesh(material, test::quad_xz(1, 1), m);
    const std::string path = test::temp_path(file);
    b.write(path);
    return path;
}

// What building the scene with MATERIAL=TABLE bound says ("(no error)" when it loads).
std::string bind_error(const std::string& scene, const std::string& binding) {
    RenderSceneOptions o;
    o.bindings.push_back(parse_binding(binding));
    return error_of([&] { RenderScene s(load_gltf(scene), o); });
}

TEST(Gltf, AnUnknownBoundMaterialNamesTheOnesThereAre) {
    const std::string msg = bind_error(one_material_scene("bind.gltf", "desk"), "paper=paper.gbrdf");
    EXPECT_NE(msg.find("--bind paper: no material of that name (the scene has \"desk\")"), std::string::npos)
        << msg;
    EXPECT_THROW(parse_binding("paper"), Error);
    EXPECT_THROW(parse_binding("paper=a.gbrdf,,c.png"), Error);
    EXPECT_THROW(parse_binding("paper=a,b,c,d"), Error);
}

// An s- or p-polarised table is not reciprocal: binding it is refused, naming its polarisation
// and the fix; the same table unpolarised loads.
TEST(Gltf, APolarisedTableIsRefused) {
    const std::string scene = one_material_scene("polarised.gltf", "paper");
    for (Polarization pol : {Polarization::Unpolarized, Polarization::S, Polarization::P}) {
        TableData t = test::capture_analytic({}, {0, 45}, {0}, 4000, 3);
        t.polarization = pol;
        const std::string table = test::temp_path(std::string("polarised-") + to_string(pol) + ".gbrdf");
        write_gbrdf(t, table);
        const std::string msg = bind_error(scene, "paper=" + table);
        if (pol == Polarization::Unpolarized) {
            EXPECT_EQ(msg, "(no error)");
            continue;
        }
        EXPECT_NE(msg.find(table + ": the table was simulated with " + to_string(pol) + "-polarised light"),
                  std::string::npos)
            << msg;
        EXPECT_NE(msg.find("\"polarization\": \"unpolarized\""), std::string::npos) << msg;
    }
}

TEST(Gltf, DegenerateTrianglesAreDropped) {
    test::GltfBuilder b;
    test::MeshData q = test::quad_xz(1, 1);
    q.indices.insert(q.indices.end(), {0, 0, 1, 2, 2, 2});
    b.mesh("page", q, -1);
    const std::string path = test::temp_path("degenerate.gltf");
    b.write(path);
    const SceneDesc s = load_gltf(path);
    EXPECT_EQ(s.degenerate_triangles, 2);
    EXPECT_EQ(s.meshes[0].triangles.size(), 2u);
}

// Catmull-Clark on a 3 x 3 grid of quads (stored as triangle pairs) bent into a curl: every
// level multiplies the quads by 4, boundary corners stay where they are, the refined surface
// lies inside the control hull's bounds, normals are unit and face the control normals' way.
TEST(Subdivision, RefinesACurledPageSmoothly) {
    test::MeshData grid;
    const int n = 3;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
            grid.positions.push_back({u, 0.2 * u * u, v});
            grid.normals.push_back(normalize(Vec3{-0.4 * u, 1, 0}));
            grid.uvs.push_back({u, v});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = static_cast<uint32_t>(j * (n + 1) + i), bb = a + 1,
                           c = a + static_cast<uint32_t>(n + 1), d = c + 1;
            grid.indices.insert(grid.indices.end(), {a, c, d, a, d, bb});
        }
    test::GltfBuilder b;
    b.mesh("page", grid, -1, {{"subdivide", 3}});
    const std::string path = test::temp_path("subdivide.gltf");
    b.write(path);
    const SceneDesc s = load_gltf(path);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.subdivided_meshes, 1);
    const MeshDesc& m = s.meshes[0];
    EXPECT_EQ(m.triangles.size(), static_cast<size_t>(n * n * 64 * 2));
    bool corner00 = false, corner11 = false;
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const Vec3& p = m.positions[i];
        EXPECT_GE(p.x, -1e-9);
        EXPECT_LE(p.x, 1 + 1e-6);
        EXPECT_GE(p.y, -1e-9);
        EXPECT_LE(p.y, 0.2 + 1e-6);
        EXPECT_NEAR(length(m.normals[i]), 1.0, 1e-9);
        EXPECT_GT(m.normals[i].y, 0.8);
        corner00 = corner00 || length(p - Vec3{0, 0, 0}) < 1e-9;
        corner11 = corner11 || length(p - Vec3{1, 0.2, 1}) < 1e-6;
        EXPECT_NEAR(m.uvs[i][0], p.x, 1e-6);  // varying uv: bilinear in the control net
    }
    EXPECT_TRUE(corner00);
    EXPECT_TRUE(corner11);
}

TEST(Subdivision, ASceneWithoutItNeverRefines) {
    test::GltfBuilder b;
    b.mesh("page", test::quad_xz(1, 1), -1);
    const std::string path = test::temp_path("flat.gltf");
    b.write(path);
    EXPECT_EQ(load_gltf(path).subdivided_meshes, 0);
}

}  // namespace
}  // namespace folio::render

namespace folio::render {
namespace {

// The loop of folio-fit --export-gltf: the document it writes, loaded by the renderer's glTF
// path, shades with exactly the BRDF the fit judged (fit::gltf_bsdf), KHR_materials_specular's
// factor and KHR_materials_ior's ior read.
TEST(Gltf, AnExportedMaterialRendersWithTheBrdfItWasFittedAs) {
    fit::GltfFit f;
    f.material.base_color = {0.79, 0.78, 0.71};
    f.material.roughness = 0.55;
    f.material.specular = 0.7;
    f.material.ior = 3.9;
    const std::string path = test::temp_path("exported.gltf");
    std::ofstream(path) << fit::gltf_material_document(f, {});
    SceneDesc s = load_gltf(path);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_DOUBLE_EQ(s.materials[0].specular, 0.7);
    EXPECT_DOUBLE_EQ(s.materials[0].ior, 3.9);
    const RenderScene scene(std::move(s), RenderSceneOptions{});
    ASSERT_FALSE(scene.colour().is_spectral());
    BsdfArena arena;
    const Bsdf& rendered = scene.material_of_mesh(0).bsdf(ShadingPoint{0.5, 0.5}, Side::Front, arena);
    const GltfPbrBsdf judged = fit::gltf_bsdf(f.material);
    for (double ti : {0.0, 30.0, 70.0})
        for (double to : {10.0, 45.0, 85.0})
            for (double dphi : {0.0, 90.0, 180.0}) {
                const Vec3 wi = direction_deg(ti, 0), wo = direction_deg(to, dphi);
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(rendered.f(wi, wo)[c], judged.f(wi, wo)[c], 1e-6 * judged.f(wi, wo)[c]);
            }
}

TEST(Gltf, SpecularColourAndIorAreRead) {
    test::GltfBuilder b;
    b.material(nlohmann::json{{"name", "m"},
                              {"extensions",
                               {{"KHR_materials_specular", {{"specularColorFactor", {0.5, 1.0, 2.0}}}},
                                {"KHR_materials_ior", {{"ior", 1.8}}}}}});
    b.mesh("q", test::quad_xz(1, 1), 0);
    const std::string path = test::temp_path("specular-colour.gltf");
    b.write(path);
    const SceneDesc s = load_gltf(path);
    EXPECT_DOUBLE_EQ(s.materials[0].specular, 1.0);
    EXPECT_DOUBLE_EQ(s.materials[0].specular_color[2], 2.0);
    EXPECT_DOUBLE_EQ(s.materials[0].ior, 1.8);
    nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
    j["materials"][0]["extensions"]["KHR_materials_ior"]["ior"] = 0.5;
    std::ofstream(path) << j.dump();
    const std::string msg = test::error_of([&] { load_gltf(path); });
    EXPECT_NE(msg.find("KHR_materials_ior ior 0.5"), std::string::npos) << msg;
}

TEST(Gltf, ReplaceMaterialDressesASceneMaterialAndNamesWhatIsMissing) {
    test::GltfBuilder scene;
    const int paper = scene.material("paper", {1, 1, 1}, 0, 1);
    scene.json()["materials"][0]["extras"] = {{"folio_bind", "paper.gbrdf"}};
    scene.mesh("page", test::quad_xz(1, 1), paper);
    const std::string scene_path = test::temp_path("dress-scene.gltf");
    scene.write(scene_path);
    test::GltfBuilder other;
    other.material("exported", {0.2, 0.3, 0.4}, 0.0, 0.6, {0, 0, 0}, 0.5);
    other.mesh("sheet", test::quad_xz(1, 1), 0);
    const std::string other_path = test::temp_path("dress-material.gltf");
    other.write(other_path);
    SceneDesc s = load_gltf(scene_path);
    ASSERT_EQ(s.materials[0].default_binding.size(), 1u);
    replace_material(s, "paper", other_path);
    EXPECT_EQ(s.materials[0].name, "paper");
    EXPECT_DOUBLE_EQ(s.materials[0].base_color[2], 0.4);
    EXPECT_DOUBLE_EQ(s.materials[0].roughness, 0.6);
    EXPECT_DOUBLE_EQ(s.materials[0].specular, 0.5);
    EXPECT_TRUE(s.materials[0].default_binding.empty());
    const std::string msg = test::error_of([&] { replace_material(s, "ink", other_path); });
    EXPECT_NE(msg.find("--material ink="), std::string::npos) << msg;
    EXPECT_NE(msg.find("the scene has \"paper\""), std::string::npos) << msg;
}

}  // namespace
}  // namespace folio::render
