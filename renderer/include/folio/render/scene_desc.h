#pragma once
// A scene as loaded from glTF, in world space (glTF's units, metres; y up), before it is built
// into an Embree scene: meshes flattened through their node transforms, materials, textures,
// the camera, punctual lights and the environment.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "folio/render/channels.h"
#include "folio/render/texture.h"
#include "folio/vec3.h"

namespace folio::render {

/// glTF metallic-roughness material (core spec, KHR_materials_emissive_strength,
/// KHR_materials_specular -- specularFactor 0 makes a pure Lambertian -- and KHR_materials_ior).
struct MaterialDesc {
    std::string name;
    Rgb base_color{1, 1, 1};
    int base_color_texture = -1;  ///< index into SceneDesc::textures
    double metallic = 1, roughness = 1;
    int metallic_roughness_texture = -1;  ///< roughness in G, metallic in B (glTF)
    Rgb emissive{0, 0, 0};                ///< emissiveFactor x emissive strength (radiance)
    double specular = 1;                  ///< KHR_materials_specular specularFactor (also F90)
    Rgb specular_color{1, 1, 1};          ///< KHR_materials_specular specularColorFactor
    double ior = 1.5;                     ///< KHR_materials_ior (F0 = ((ior - 1) / (ior + 1))^2)
    bool double_sided = false;
    /// extras.folio_bind: "TABLE.gbrdf[,INKED.gbrdf,COVERAGE.png]" relative to the glTF file --
    /// the tables this material renders with unless --bind says otherwise (paths resolved).
    std::vector<std::string> default_binding;
    /// extras.folio_bind_back: the same for the sheet's back (as --bind-back).
    std::vector<std::string> default_back_binding;
};

struct MeshDesc {
    std::string name;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;               ///< empty: flat shading from the triangles
    std::vector<std::array<double, 2>> uvs;  ///< empty: no texture coordinates
    std::vector<std::array<uint32_t, 3>> triangles;
    int material = -1;  ///< -1: the default grey material
};

struct CameraDesc {
    bool present = false;
    bool perspective = true;
    double yfov_rad = 0.8;
    double aspect = 0;          ///< 0: from the image size
    double xmag = 1, ymag = 1;  ///< orthographic half-extents
    Vec3 position{0, 0, 0}, forward{0, 0, -1}, up{0, 1, 0};
};

/// KHR_lights_punctual: intensity in the file's units is used as radiometric (W/sr for point
/// and spot, W/m^2 for directional), times the colour.
struct PunctualLightDesc {
    enum class Kind { Point, Spot, Directional } kind = Kind::Point;
    Vec3 position{0, 0, 0};
    Vec3 direction{0, 0, -1};  ///< the way the light travels
    Rgb color{1, 1, 1};
    double intensity = 1;
    double inner_cone_rad = 0, outer_cone_rad = 0.7853981633974483;
};

/// Scene extras: "environment_exr" (lat-long, relative to the glTF file), or
/// "environment_color" [r, g, b]; "environment_strength" scales either.
struct EnvironmentDesc {
    std::string exr_path;
    Rgb color{0, 0, 0};
    double strength = 1;
    bool present() const { return !exr_path.empty() || color[0] > 0 || color[1] > 0 || color[2] > 0; }
};

struct SceneDesc {
    std::string source;  ///< the file it came from, for messages
    std::vector<MeshDesc> meshes;
    std::vector<MaterialDesc> materials;
    std::vector<Texture> textures;
    CameraDesc camera;
    std::vector<PunctualLightDesc> lights;
    EnvironmentDesc environment;
    int subdivided_meshes = 0;     ///< how many meshes went through OpenSubdiv
    int degenerate_triangles = 0;  ///< zero-area triangles dropped at load

    /// Index of the material called `name`, or -1.
    int find_material(const std::string& name) const;
};

}  // namespace folio::render
