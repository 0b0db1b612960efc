#include "folio/render/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "folio/error.h"
#include "folio/render/subdivision.h"

namespace folio::render {
namespace {

using Mat4 = std::array<double, 16>;  // column-major, as glTF

constexpr Mat4 kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int rr = 0; rr < 4; ++rr) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += a[k * 4 + rr] * b[c * 4 + k];
            r[c * 4 + rr] = s;
        }
    return r;
}

// T * R * S from a node's TRS, or its matrix.
Mat4 local_transform(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        Mat4 m;
        std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
        return m;
    }
    Mat4 t = kIdentity, r = kIdentity, s = kIdentity;
    if (n.translation.size() == 3) {
        t[12] = n.translation[0];
        t[13] = n.translation[1];
        t[14] = n.translation[2];
    }
    if (n.scale.size() == 3) {
        s[0] = n.scale[0];
        s[5] = n.scale[1];
        s[10] = n.scale[2];
    }
    if (n.rotation.size() == 4) {
        double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
        const double len = std::sqrt(x * x + y * y + z * z + w * w);
        if (len > 0) {
            x /= len;
            y /= len;
            z /= len;
            w /= len;
        }
        r = {1 - 2 * (y * y + z * z),
             2 * (x * y + z * w),
             2 * (x * z - y * w),
             0,
             2 * (x * y - z * w),
             1 - 2 * (x * x + z * z),
             2 * (y * z + x * w),
             0,
             2 * (x * z + y * w),
             2 * (y * z - x * w),
             1 - 2 * (x * x + y * y),
             0,
             0,
             0,
             0,
             1};
    }
    return multiply(t, multiply(r, s));
}

Vec3 transform_point(const Mat4& m, const Vec3& p) {
    return {m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
            m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}
Vec3 transform_vector(const Mat4& m, const Vec3& v) {
    return {m[0] * v.x + m[4] * v.y + m[8] * v.z, m[1] * v.x + m[5] * v.y + m[9] * v.z,
            m[2] * v.x + m[6] * v.y + m[10] * v.z};
}
// Normals transform by the inverse transpose of the upper 3x3: the cofactor matrix does it up
// to a positive scale (and the sign of the determinant), and normals are renormalised anyway.
Vec3 transform_normal(const Mat4& m, const Vec3& n) {
    const Vec3 c0{m[0], m[1], m[2]}, c1{m[4], m[5], m[6]}, c2{m[8], m[9], m[10]};
    const Vec3 r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
    const double det = dot(c0, r0);
    const Vec3 out = r0 * n.x + r1 * n.y + r2 * n.z;
    return det < 0 ? -out : out;
}

class Reader {
  public:
    Reader(const tinygltf::Model& m, const std::string& path) : m_model(m), m_path(path) {}

    [[noreturn]] void fail(const std::string& what) const { throw Error(m_path + ": " + what); }

    // Reads `count` elements of `components` numbers each from accessor `index`, converting
    // FLOAT and normalised UNSIGNED_BYTE/SHORT; every byte read is bounds-checked.
    std::vector<double> floats(int index, int components, const std::string& what) const {
        const tinygltf::Accessor& a = accessor(index, what);
        if (tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)) != components)
            fail(what + ": accessor " + std::to_string(index) + " has the wrong type (" +
                 std::to_string(components) + " components expected)");
        std::vector<double> out(a.count * static_cast<size_t>(components));
        read(a, index, what, components, [&](size_t i, const unsigned char* p) {
            double v = 0;
            switch (a.componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                float f;
                std::memcpy(&f, p, 4);
                v = f;
                break;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                v = *p / 255.0;
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                uint16_t s;
                std::memcpy(&s, p, 2);
                v = s / 65535.0;
                break;
            }
            default:
                fail(what + ": accessor " + std::to_string(index) + " has an unsupported component type");
            }
            if (!std::isfinite(v))
                fail(what + ": accessor " + std::to_string(index) + " holds a non-finite number");
            out[i] = v;
        });
        return out;
    }

    std::vector<uint32_t> indices(int index, const std::string& what) const {
        const tinygltf::Accessor& a = accessor(index, what);
        if (a.type != TINYGLTF_TYPE_SCALAR)
            fail(what + ": index accessor " + std::to_string(index) + " is not SCALAR");
        std::vector<uint32_t> out(a.count);
        read(a, index, what, 1, [&](size_t i, const unsigned char* p) {
            switch (a.componentType) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                out[i] = *p;
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                uint16_t s;
                std::memcpy(&s, p, 2);
                out[i] = s;
                break;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                uint32_t s;
                std::memcpy(&s, p, 4);
                out[i] = s;
                break;
            }
            default:
                fail(what + ": index accessor " + std::to_string(index) + " is not an unsigned integer type");
            }
        });
        return out;
    }

  private:
    const tinygltf::Accessor& accessor(int index, const std::string& what) const {
        if (index < 0 || static_cast<size_t>(index) >= m_model.accessors.size())
            fail(what + ": accessor " + std::to_string(index) + " does not exist");
        const tinygltf::Accessor& a = m_model.accessors[static_cast<size_t>(index)];
        if (a.sparse.isSparse) fail(what + ": sparse accessors are not supported");
        return a;
    }

    template <class F>
    void read(const tinygltf::Accessor& a, int index, const std::string& what, int components,
              F&& each) const {
        const std::string name = what + ": accessor " + std::to_string(index);
        if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= m_model.bufferViews.size())
            fail(name + " has no buffer view");
        const tinygltf::BufferView& view = m_model.bufferViews[static_cast<size_t>(a.bufferView)];
        if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= m_model.buffers.size())
            fail(name + ": buffer view " + std::to_string(a.bufferView) + " names a missing buffer");
        const std::vector<unsigned char>& data = m_model.buffers[static_cast<size_t>(view.buffer)].data;
        const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
        if (comp_size <= 0) fail(name + " has an unknown component type");
        const size_t elem = static_cast<size_t>(comp_size) * static_cast<size_t>(components);
        const size_t stride = view.byteStride ? view.byteStride : elem;
        const size_t start = view.byteOffset + a.byteOffset;
        if (a.count > 0) {
            const size_t last = start + stride * (a.count - 1) + elem;
            if (a.byteOffset + stride * (a.count - 1) + elem > view.byteLength ||
                view.byteOffset + view.byteLength > data.size() || last > data.size())
                fail(name + " reads past the end of its buffer (" + std::to_string(data.size()) + " bytes)");
        }
        for (size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = data.data() + start + stride * i;
            for (int c = 0; c < components; ++c)
                each(i * static_cast<size_t>(components) + static_cast<size_t>(c), p + c * comp_size);
        }
    }

    const tinygltf::Model& m_model;
    const std::string& m_path;
};

Rgb rgb_of(const std::vector<double>& v, const Rgb& fallback) {
    return v.size() >= 3 ? Rgb{v[0], v[1], v[2]} : fallback;
}

double number(const tinygltf::Value& v, const char* key, double fallback) {
    return v.IsObject() && v.Has(key) && v.Get(key).IsNumber() ? v.Get(key).GetNumberAsDouble() : fallback;
}

/// An extension's array of three numbers (a colour), or the fallback when it is not one.
Rgb rgb_value(const tinygltf::Value& v, const char* key, const Rgb& fallback) {
    if (!v.IsObject() || !v.Has(key)) return fallback;
    const tinygltf::Value& a = v.Get(key);
    if (!a.IsArray() || a.ArrayLen() != 3) return fallback;
    Rgb out = fallback;
    for (int c = 0; c < 3; ++c)
        if (a.Get(c).IsNumber()) out[static_cast<size_t>(c)] = a.Get(c).GetNumberAsDouble();
    return out;
}

}  // namespace

int SceneDesc::find_material(const std::string& name) const {
    for (size_t i = 0; i < materials.size(); ++i)
        if (materials[i].name == name) return static_cast<int>(i);
    return -1;
}

namespace {

tinygltf::Model read_model(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such file");
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    const std::string ext = std::filesystem::path(path).extension().string();
    const bool ok = (ext == ".glb" || ext == ".GLB") ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                                     : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    if (!ok) {
        std::string msg = err.empty() ? warn : err;
        while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
            msg.pop_back();
        throw Error(path + ": not a loadable glTF file: " + msg);
    }
    return model;
}

/// A parsed glTF model turned into Folio's scene description, one part at a time: textures (on
/// demand), materials, the environment, then the node tree with its cameras, lights and meshes.
class Importer {
  public:
    Importer(const tinygltf::Model& model, const std::string& path)
        : m_model(model), m_reader(model, path), m_dir(std::filesystem::path(path).parent_path()),
          m_texture_srgb(model.textures.size(), -1), m_texture_linear(model.textures.size(), -1) {
        m_scene.source = path;
    }

    SceneDesc run() {
        for (const tinygltf::Material& m : m_model.materials)
            m_scene.materials.push_back(material(m));
        const int scene_index = m_model.defaultScene >= 0 ? m_model.defaultScene : 0;
        if (m_model.scenes.empty()) m_reader.fail("no scene");
        if (static_cast<size_t>(scene_index) >= m_model.scenes.size())
            m_reader.fail("the default scene does not exist");
        const tinygltf::Scene& gscene = m_model.scenes[static_cast<size_t>(scene_index)];
        environment(gscene.extras);
        for (int n : gscene.nodes)
            visit(n, kIdentity);
        if (m_scene.meshes.empty()) m_reader.fail("the scene has no triangles");
        return std::move(m_scene);
    }

  private:
    /// The scene texture of glTF texture tex_index, decoded once per colour space (colour
    /// textures are sRGB, data textures linear); -1 for none.
    int texture(int tex_index, bool srgb) {
        if (tex_index < 0) return -1;
        if (static_cast<size_t>(tex_index) >= m_model.textures.size())
            m_reader.fail("texture " + std::to_string(tex_index) + " does not exist");
        int& slot = (srgb ? m_texture_srgb : m_texture_linear)[static_cast<size_t>(tex_index)];
        if (slot >= 0) return slot;
        const int src = m_model.textures[static_cast<size_t>(tex_index)].source;
        if (src < 0 || static_cast<size_t>(src) >= m_model.images.size())
            m_reader.fail("texture " + std::to_string(tex_index) + " names a missing image");
        const tinygltf::Image& im = m_model.images[static_cast<size_t>(src)];
        if (im.width <= 0 || im.height <= 0 || im.component < 1 || im.component > 4 || im.bits != 8 ||
            im.image.size() != static_cast<size_t>(im.width) * static_cast<size_t>(im.height) *
                                   static_cast<size_t>(im.component))
            m_reader.fail("image " + std::to_string(src) + " (" + im.uri + ") is not a decoded 8-bit image");
        std::vector<float> rgba(static_cast<size_t>(im.width) * static_cast<size_t>(im.height) * 4, 1.0f);
        for (size_t p = 0, n = rgba.size() / 4; p < n; ++p)
            for (int c = 0; c < 4; ++c) {
                const int from = im.component >= 3 ? c : (c < 3 ? 0 : 1);
                if (c == 3 && im.component != 4 && im.component != 2) continue;
                rgba[p * 4 + static_cast<size_t>(c)] =
                    im.image[p * static_cast<size_t>(im.component) + static_cast<size_t>(from)] / 255.0f;
            }
        m_scene.textures.emplace_back(im.width, im.height, std::move(rgba), srgb);
        slot = static_cast<int>(m_scene.textures.size()) - 1;
        return slot;
    }

    MaterialDesc material(const tinygltf::Material& m) {
        MaterialDesc d;
        d.name = m.name;
        d.base_color = rgb_of(m.pbrMetallicRoughness.baseColorFactor, {1, 1, 1});
        d.base_color_texture = texture(m.pbrMetallicRoughness.baseColorTexture.index, true);
        d.metallic = m.pbrMetallicRoughness.metallicFactor;
        d.roughness = m.pbrMetallicRoughness.roughnessFactor;
        d.metallic_roughness_texture = texture(m.pbrMetallicRoughness.metallicRoughnessTexture.index, false);
        double strength = 1;
        if (auto it = m.extensions.find("KHR_materials_emissive_strength"); it != m.extensions.end())
            strength = number(it->second, "emissiveStrength", 1.0);
        d.emissive = rgb_of(m.emissiveFactor, {0, 0, 0});
        for (double& e : d.emissive)
            e *= strength;
        if (auto it = m.extensions.find("KHR_materials_specular"); it != m.extensions.end()) {
            d.specular = number(it->second, "specularFactor", 1.0);
            d.specular_color = rgb_value(it->second, "specularColorFactor", {1, 1, 1});
        }
        if (auto it = m.extensions.find("KHR_materials_ior"); it != m.extensions.end()) {
            d.ior = number(it->second, "ior", 1.5);
            if (!(d.ior == 0 || d.ior >= 1))
                m_reader.fail("material \"" + m.name + "\": KHR_materials_ior ior " + std::to_string(d.ior) +
                              " must be 0 or at least 1");
        }
        d.double_sided = m.doubleSided;
        for (const char* key : {"folio_bind", "folio_bind_back"}) {
            if (!m.extras.IsObject() || !m.extras.Has(key)) continue;
            const tinygltf::Value& b = m.extras.Get(key);
            if (!b.IsString())
                m_reader.fail("material \"" + m.name + "\": extras." + key +
                              " must be a string of file names");
            std::vector<std::string>& files =
                std::string(key) == "folio_bind" ? d.default_binding : d.default_back_binding;
            std::stringstream list(b.Get<std::string>());
            for (std::string f; std::getline(list, f, ',');)
                files.push_back((m_dir / f).string());
            if (files.empty() || files.size() > 3)
                m_reader.fail("material \"" + m.name + "\": extras." + key +
                              " names 1 to 3 files (TABLE[,INKED,COVERAGE])");
        }
        if (!d.default_back_binding.empty() && d.default_binding.empty())
            m_reader.fail("material \"" + m.name +
                          "\": extras.folio_bind_back needs extras.folio_bind (the front)");
        return d;
    }

    /// The scene's extras: an environment map or colour and its strength.
    void environment(const tinygltf::Value& x) {
        if (!x.IsObject()) return;
        if (x.Has("environment_exr") && x.Get("environment_exr").IsString())
            m_scene.environment.exr_path = (m_dir / x.Get("environment_exr").Get<std::string>()).string();
        if (x.Has("environment_color") && x.Get("environment_color").IsArray() &&
            x.Get("environment_color").ArrayLen() == 3)
            for (int c = 0; c < 3; ++c)
                m_scene.environment.color[static_cast<size_t>(c)] =
                    x.Get("environment_color").Get(c).GetNumberAsDouble();
        m_scene.environment.strength = number(x, "environment_strength", 1.0);
    }

    /// A node and its subtree under the parent's world transform; cycles are refused.
    void visit(int node_index, const Mat4& parent) {
        if (node_index < 0 || static_cast<size_t>(node_index) >= m_model.nodes.size())
            m_reader.fail("node " + std::to_string(node_index) + " does not exist");
        if (std::find(m_visiting.begin(), m_visiting.end(), node_index) != m_visiting.end())
            m_reader.fail("node " + std::to_string(node_index) + " is its own ancestor");
        m_visiting.push_back(node_index);
        const tinygltf::Node& node = m_model.nodes[static_cast<size_t>(node_index)];
        const Mat4 world = multiply(parent, local_transform(node));
        if (node.camera >= 0 && !m_scene.camera.present) camera(node_index, node.camera, world);
        if (auto it = node.extensions.find("KHR_lights_punctual"); it != node.extensions.end())
            light(node_index, static_cast<int>(number(it->second, "light", -1)), world);
        if (node.mesh >= 0) mesh(node_index, node.mesh, world);
        for (int child : node.children)
            visit(child, world);
        m_visiting.pop_back();
    }

    /// The first camera met: perspective or orthographic, placed by its node.
    void camera(int node_index, int index, const Mat4& world) {
        if (static_cast<size_t>(index) >= m_model.cameras.size())
            m_reader.fail("node " + std::to_string(node_index) + " names missing camera " +
                          std::to_string(index));
        const tinygltf::Camera& c = m_model.cameras[static_cast<size_t>(index)];
        CameraDesc& cam = m_scene.camera;
        cam.present = true;
        cam.perspective = c.type != "orthographic";
        if (cam.perspective) {
            cam.yfov_rad = c.perspective.yfov;
            cam.aspect = c.perspective.aspectRatio;
            if (!(cam.yfov_rad > 0 && cam.yfov_rad < 3.1))
                m_reader.fail("camera " + std::to_string(index) + ": yfov must be in (0, pi)");
        } else {
            cam.xmag = c.orthographic.xmag;
            cam.ymag = c.orthographic.ymag;
            if (!(cam.xmag > 0 && cam.ymag > 0))
                m_reader.fail("camera " + std::to_string(index) + ": xmag and ymag must be > 0");
        }
        cam.position = transform_point(world, {0, 0, 0});
        cam.forward = normalize(transform_vector(world, {0, 0, -1}));
        cam.up = normalize(transform_vector(world, {0, 1, 0}));
    }

    /// A KHR_lights_punctual light placed by its node.
    void light(int node_index, int li, const Mat4& world) {
        if (li < 0 || static_cast<size_t>(li) >= m_model.lights.size())
            m_reader.fail("node " + std::to_string(node_index) + " names missing light " +
                          std::to_string(li));
        const tinygltf::Light& l = m_model.lights[static_cast<size_t>(li)];
        PunctualLightDesc d;
        if (l.type == "point")
            d.kind = PunctualLightDesc::Kind::Point;
        else if (l.type == "spot")
            d.kind = PunctualLightDesc::Kind::Spot;
        else if (l.type == "directional")
            d.kind = PunctualLightDesc::Kind::Directional;
        else
            m_reader.fail("light " + std::to_string(li) + ": unknown type \"" + l.type + "\"");
        d.color = rgb_of(l.color, {1, 1, 1});
        d.intensity = l.intensity;
        d.inner_cone_rad = l.spot.innerConeAngle;
        d.outer_cone_rad = l.spot.outerConeAngle;
        d.position = transform_point(world, {0, 0, 0});
        d.direction = normalize(transform_vector(world, {0, 0, -1}));
        if (!(d.intensity >= 0) || !std::isfinite(d.intensity))
            m_reader.fail("light " + std::to_string(li) + ": intensity must be >= 0");
        m_scene.lights.push_back(d);
    }

    /// Every triangle primitive of a mesh, subdivided if its extras ask, in world space.
    void mesh(int node_index, int index, const Mat4& world) {
        if (static_cast<size_t>(index) >= m_model.meshes.size())
            m_reader.fail("node " + std::to_string(node_index) + " names missing mesh " +
                          std::to_string(index));
        const tinygltf::Mesh& gm = m_model.meshes[static_cast<size_t>(index)];
        const int levels = static_cast<int>(number(gm.extras, "subdivide", 0));
        if (levels < 0 || levels > kMaxSubdivisionLevels)
            m_reader.fail("mesh \"" + gm.name + "\": extras.subdivide must be 0.." +
                          std::to_string(kMaxSubdivisionLevels));
        for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
            const tinygltf::Primitive& prim = gm.primitives[pi];
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;  // no surface
            MeshDesc mesh =
                primitive(gm.name, prim, "mesh \"" + gm.name + "\" primitive " + std::to_string(pi));
            if (levels > 0) {
                subdivide_catmull_clark(mesh, levels);
                ++m_scene.subdivided_meshes;
            }
            to_world(mesh, world);
            drop_degenerate_triangles(mesh);
            if (!mesh.triangles.empty()) m_scene.meshes.push_back(std::move(mesh));
        }
    }

    /// One primitive's vertices (positions, normals, uvs) and triangles, every index checked.
    MeshDesc primitive(const std::string& name, const tinygltf::Primitive& prim,
                       const std::string& what) const {
        const auto pos = prim.attributes.find("POSITION");
        if (pos == prim.attributes.end()) m_reader.fail(what + ": no POSITION");
        MeshDesc mesh;
        mesh.name = name;
        mesh.material = prim.material;
        if (mesh.material >= static_cast<int>(m_scene.materials.size()))
            m_reader.fail(what + ": material " + std::to_string(prim.material) + " does not exist");
        const std::vector<double> p = m_reader.floats(pos->second, 3, what + " POSITION");
        const size_t nv = p.size() / 3;
        for (size_t i = 0; i < nv; ++i)
            mesh.positions.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2]});
        if (auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end()) {
            const std::vector<double> v = m_reader.floats(n->second, 3, what + " NORMAL");
            if (v.size() != p.size()) m_reader.fail(what + ": NORMAL and POSITION counts differ");
            for (size_t i = 0; i < nv; ++i)
                mesh.normals.push_back({v[3 * i], v[3 * i + 1], v[3 * i + 2]});
        }
        if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
            const std::vector<double> v = m_reader.floats(t->second, 2, what + " TEXCOORD_0");
            if (v.size() / 2 != nv) m_reader.fail(what + ": TEXCOORD_0 and POSITION counts differ");
            for (size_t i = 0; i < nv; ++i)
                mesh.uvs.push_back({v[2 * i], v[2 * i + 1]});
        }
        std::vector<uint32_t> idx;
        if (prim.indices >= 0)
            idx = m_reader.indices(prim.indices, what + " indices");
        else
            for (uint32_t i = 0; i < nv; ++i)
                idx.push_back(i);
        if (idx.size() % 3)
            m_reader.fail(what + ": " + std::to_string(idx.size()) +
                          " indices is not a whole number of triangles");
        for (size_t i = 0; i < idx.size(); i += 3) {
            for (size_t k = 0; k < 3; ++k)
                if (idx[i + k] >= nv)
                    m_reader.fail(what + ": index " + std::to_string(idx[i + k]) + " at position " +
                                  std::to_string(i + k) + " is out of range (" + std::to_string(nv) +
                                  " vertices)");
            mesh.triangles.push_back({idx[i], idx[i + 1], idx[i + 2]});
        }
        return mesh;
    }

    static void to_world(MeshDesc& mesh, const Mat4& world) {
        for (Vec3& v : mesh.positions)
            v = transform_point(world, v);
        for (Vec3& n : mesh.normals) {
            const Vec3 t = transform_normal(world, n);
            const double len = length(t);
            n = len > 0 && std::isfinite(len) ? t / len : Vec3{0, 0, 0};
        }
    }

    /// Zero-area triangles have no normal and no surface: dropped and counted.
    void drop_degenerate_triangles(MeshDesc& mesh) {
        std::vector<std::array<uint32_t, 3>> kept;
        kept.reserve(mesh.triangles.size());
        for (const auto& t : mesh.triangles) {
            const Vec3 c = cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                                 mesh.positions[t[2]] - mesh.positions[t[0]]);
            if (length(c) > 0 && std::isfinite(length(c)))
                kept.push_back(t);
            else
                ++m_scene.degenerate_triangles;
        }
        mesh.triangles.swap(kept);
    }

    const tinygltf::Model& m_model;
    const Reader m_reader;
    const std::filesystem::path m_dir;
    std::vector<int> m_texture_srgb, m_texture_linear;  // scene texture per glTF texture, or -1
    std::vector<int> m_visiting;                        // the nodes on the path from the root
    SceneDesc m_scene;
};

}  // namespace

SceneDesc load_gltf(const std::string& path) {
    const tinygltf::Model model = read_model(path);
    return Importer(model, path).run();
}

void replace_material(SceneDesc& scene, const std::string& name, const std::string& path) {
    const int at = scene.find_material(name);
    if (at < 0) {
        std::string names;
        for (const MaterialDesc& m : scene.materials)
            names += (names.empty() ? "\"" : ", \"") + m.name + "\"";
        throw Error("--material " + name + "=" + path + ": no material of that name (the scene has " +
                    (names.empty() ? std::string("none") : names) + ")");
    }
    const SceneDesc other = load_gltf(path);
    if (other.materials.empty())
        throw Error(path + ": the file has no material to dress \"" + name + "\" in");
    MaterialDesc m = other.materials.front();
    if (m.base_color_texture >= 0 || m.metallic_roughness_texture >= 0)
        throw Error(path + ": material \"" + m.name +
                    "\" is textured; only untextured materials can be moved into "
                    "another scene");
    m.name = name;
    m.default_binding.clear();
    m.default_back_binding.clear();
    scene.materials[static_cast<size_t>(at)] = m;
}

}  // namespace folio::render
