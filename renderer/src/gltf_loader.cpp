#include "folio/render/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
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

}  // namespace

int SceneDesc::find_material(const std::string& name) const {
    for (size_t i = 0; i < materials.size(); ++i)
        if (materials[i].name == name) return static_cast<int>(i);
    return -1;
}

SceneDesc load_gltf(const std::string& path) {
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
    const Reader reader(model, path);
    SceneDesc scene;
    scene.source = path;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();

    // Textures: decoded by tinygltf; colour textures are sRGB, data textures linear.
    std::vector<int> texture_of_image_srgb(model.textures.size(), -1),
        texture_of_image_linear(model.textures.size(), -1);
    const auto texture = [&](int tex_index, bool srgb) -> int {
        if (tex_index < 0) return -1;
        if (static_cast<size_t>(tex_index) >= model.textures.size())
            reader.fail("texture " + std::to_string(tex_index) + " does not exist");
        std::vector<int>& cache = srgb ? texture_of_image_srgb : texture_of_image_linear;
        int& slot = cache[static_cast<size_t>(tex_index)];
        if (slot >= 0) return slot;
        const int src = model.textures[static_cast<size_t>(tex_index)].source;
        if (src < 0 || static_cast<size_t>(src) >= model.images.size())
            reader.fail("texture " + std::to_string(tex_index) + " names a missing image");
        const tinygltf::Image& im = model.images[static_cast<size_t>(src)];
        if (im.width <= 0 || im.height <= 0 || im.component < 1 || im.component > 4 || im.bits != 8 ||
            im.image.size() != static_cast<size_t>(im.width) * static_cast<size_t>(im.height) *
                                   static_cast<size_t>(im.component))
            reader.fail("image " + std::to_string(src) + " (" + im.uri + ") is not a decoded 8-bit image");
        std::vector<float> rgba(static_cast<size_t>(im.width) * static_cast<size_t>(im.height) * 4, 1.0f);
        for (size_t p = 0, n = rgba.size() / 4; p < n; ++p)
            for (int c = 0; c < 4; ++c) {
                const int from = im.component >= 3 ? c : (c < 3 ? 0 : 1);
                if (c == 3 && im.component != 4 && im.component != 2) continue;
                rgba[p * 4 + static_cast<size_t>(c)] =
                    im.image[p * static_cast<size_t>(im.component) + static_cast<size_t>(from)] / 255.0f;
            }
        scene.textures.emplace_back(im.width, im.height, std::move(rgba), srgb);
        slot = static_cast<int>(scene.textures.size()) - 1;
        return slot;
    };

    for (const tinygltf::Material& m : model.materials) {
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
        if (auto it = m.extensions.find("KHR_materials_specular"); it != m.extensions.end())
            d.specular = number(it->second, "specularFactor", 1.0);
        d.double_sided = m.doubleSided;
        if (m.extras.IsObject() && m.extras.Has("folio_bind")) {
            const tinygltf::Value& b = m.extras.Get("folio_bind");
            if (!b.IsString())
                reader.fail("material \"" + m.name + "\": extras.folio_bind must be a string of file names");
            std::stringstream files(b.Get<std::string>());
            for (std::string f; std::getline(files, f, ',');)
                d.default_binding.push_back((dir / f).string());
            if (d.default_binding.empty() || d.default_binding.size() > 3)
                reader.fail("material \"" + m.name +
                            "\": extras.folio_bind names 1 to 3 files (TABLE[,INKED,COVERAGE])");
        }
        scene.materials.push_back(d);
    }

    const int scene_index = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (model.scenes.empty()) reader.fail("no scene");
    if (static_cast<size_t>(scene_index) >= model.scenes.size())
        reader.fail("the default scene does not exist");
    const tinygltf::Scene& gscene = model.scenes[static_cast<size_t>(scene_index)];
    if (gscene.extras.IsObject()) {
        const tinygltf::Value& x = gscene.extras;
        if (x.Has("environment_exr") && x.Get("environment_exr").IsString())
            scene.environment.exr_path = (dir / x.Get("environment_exr").Get<std::string>()).string();
        if (x.Has("environment_color") && x.Get("environment_color").IsArray() &&
            x.Get("environment_color").ArrayLen() == 3)
            for (int c = 0; c < 3; ++c)
                scene.environment.color[static_cast<size_t>(c)] =
                    x.Get("environment_color").Get(c).GetNumberAsDouble();
        scene.environment.strength = number(x, "environment_strength", 1.0);
    }

    std::vector<int> visiting;
    std::function<void(int, const Mat4&)> visit = [&](int node_index, const Mat4& parent) {
        if (node_index < 0 || static_cast<size_t>(node_index) >= model.nodes.size())
            reader.fail("node " + std::to_string(node_index) + " does not exist");
        if (std::find(visiting.begin(), visiting.end(), node_index) != visiting.end())
            reader.fail("node " + std::to_string(node_index) + " is its own ancestor");
        visiting.push_back(node_index);
        const tinygltf::Node& node = model.nodes[static_cast<size_t>(node_index)];
        const Mat4 world = multiply(parent, local_transform(node));

        if (node.camera >= 0 && !scene.camera.present) {
            if (static_cast<size_t>(node.camera) >= model.cameras.size())
                reader.fail("node " + std::to_string(node_index) + " names missing camera " +
                            std::to_string(node.camera));
            const tinygltf::Camera& c = model.cameras[static_cast<size_t>(node.camera)];
            CameraDesc& cam = scene.camera;
            cam.present = true;
            cam.perspective = c.type != "orthographic";
            if (cam.perspective) {
                cam.yfov_rad = c.perspective.yfov;
                cam.aspect = c.perspective.aspectRatio;
                if (!(cam.yfov_rad > 0 && cam.yfov_rad < 3.1))
                    reader.fail("camera " + std::to_string(node.camera) + ": yfov must be in (0, pi)");
            } else {
                cam.xmag = c.orthographic.xmag;
                cam.ymag = c.orthographic.ymag;
                if (!(cam.xmag > 0 && cam.ymag > 0))
                    reader.fail("camera " + std::to_string(node.camera) + ": xmag and ymag must be > 0");
            }
            cam.position = transform_point(world, {0, 0, 0});
            cam.forward = normalize(transform_vector(world, {0, 0, -1}));
            cam.up = normalize(transform_vector(world, {0, 1, 0}));
        }

        if (auto it = node.extensions.find("KHR_lights_punctual"); it != node.extensions.end()) {
            const int li = static_cast<int>(number(it->second, "light", -1));
            if (li < 0 || static_cast<size_t>(li) >= model.lights.size())
                reader.fail("node " + std::to_string(node_index) + " names missing light " +
                            std::to_string(li));
            const tinygltf::Light& l = model.lights[static_cast<size_t>(li)];
            PunctualLightDesc d;
            if (l.type == "point")
                d.kind = PunctualLightDesc::Kind::Point;
            else if (l.type == "spot")
                d.kind = PunctualLightDesc::Kind::Spot;
            else if (l.type == "directional")
                d.kind = PunctualLightDesc::Kind::Directional;
            else
                reader.fail("light " + std::to_string(li) + ": unknown type \"" + l.type + "\"");
            d.color = rgb_of(l.color, {1, 1, 1});
            d.intensity = l.intensity;
            d.inner_cone_rad = l.spot.innerConeAngle;
            d.outer_cone_rad = l.spot.outerConeAngle;
            d.position = transform_point(world, {0, 0, 0});
            d.direction = normalize(transform_vector(world, {0, 0, -1}));
            if (!(d.intensity >= 0) || !std::isfinite(d.intensity))
                reader.fail("light " + std::to_string(li) + ": intensity must be >= 0");
            scene.lights.push_back(d);
        }

        if (node.mesh >= 0) {
            if (static_cast<size_t>(node.mesh) >= model.meshes.size())
                reader.fail("node " + std::to_string(node_index) + " names missing mesh " +
                            std::to_string(node.mesh));
            const tinygltf::Mesh& gm = model.meshes[static_cast<size_t>(node.mesh)];
            const int levels = static_cast<int>(number(gm.extras, "subdivide", 0));
            if (levels < 0 || levels > 6)
                reader.fail("mesh \"" + gm.name + "\": extras.subdivide must be 0..6");
            for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
                const tinygltf::Primitive& prim = gm.primitives[pi];
                const std::string what = "mesh \"" + gm.name + "\" primitive " + std::to_string(pi);
                if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
                    continue;  // points and lines carry no surface
                const auto pos = prim.attributes.find("POSITION");
                if (pos == prim.attributes.end()) reader.fail(what + ": no POSITION");
                MeshDesc mesh;
                mesh.name = gm.name;
                mesh.material = prim.material;
                if (mesh.material >= static_cast<int>(scene.materials.size()))
                    reader.fail(what + ": material " + std::to_string(prim.material) + " does not exist");
                const std::vector<double> p = reader.floats(pos->second, 3, what + " POSITION");
                const size_t nv = p.size() / 3;
                for (size_t i = 0; i < nv; ++i)
                    mesh.positions.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2]});
                if (auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end()) {
                    const std::vector<double> v = reader.floats(n->second, 3, what + " NORMAL");
                    if (v.size() != p.size()) reader.fail(what + ": NORMAL and POSITION counts differ");
                    for (size_t i = 0; i < nv; ++i)
                        mesh.normals.push_back({v[3 * i], v[3 * i + 1], v[3 * i + 2]});
                }
                if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
                    const std::vector<double> v = reader.floats(t->second, 2, what + " TEXCOORD_0");
                    if (v.size() / 2 != nv) reader.fail(what + ": TEXCOORD_0 and POSITION counts differ");
                    for (size_t i = 0; i < nv; ++i)
                        mesh.uvs.push_back({v[2 * i], v[2 * i + 1]});
                }
                std::vector<uint32_t> idx;
                if (prim.indices >= 0)
                    idx = reader.indices(prim.indices, what + " indices");
                else
                    for (uint32_t i = 0; i < nv; ++i)
                        idx.push_back(i);
                if (idx.size() % 3)
                    reader.fail(what + ": " + std::to_string(idx.size()) +
                                " indices is not a whole number of triangles");
                for (size_t i = 0; i < idx.size(); i += 3) {
                    for (int k = 0; k < 3; ++k)
                        if (idx[i + static_cast<size_t>(k)] >= nv)
                            reader.fail(what + ": index " + std::to_string(idx[i + static_cast<size_t>(k)]) +
                                        " at position " + std::to_string(i + static_cast<size_t>(k)) +
                                        " is out of range (" + std::to_string(nv) + " vertices)");
                    mesh.triangles.push_back({idx[i], idx[i + 1], idx[i + 2]});
                }
                if (levels > 0) {
                    subdivide_catmull_clark(mesh, levels);
                    ++scene.subdivided_meshes;
                }
                for (Vec3& v : mesh.positions)
                    v = transform_point(world, v);
                for (Vec3& n : mesh.normals) {
                    const Vec3 t = transform_normal(world, n);
                    const double len = length(t);
                    n = len > 0 && std::isfinite(len) ? t / len : Vec3{0, 0, 0};
                }
                // Drop zero-area triangles: they have no normal and no surface.
                std::vector<std::array<uint32_t, 3>> kept;
                kept.reserve(mesh.triangles.size());
                for (const auto& t : mesh.triangles) {
                    const Vec3 c = cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                                         mesh.positions[t[2]] - mesh.positions[t[0]]);
                    if (length(c) > 0 && std::isfinite(length(c)))
                        kept.push_back(t);
                    else
                        ++scene.degenerate_triangles;
                }
                mesh.triangles.swap(kept);
                if (!mesh.triangles.empty()) scene.meshes.push_back(std::move(mesh));
            }
        }
        for (int child : node.children)
            visit(child, world);
        visiting.pop_back();
    };
    for (int n : gscene.nodes)
        visit(n, kIdentity);
    if (scene.meshes.empty()) reader.fail("the scene has no triangles");
    return scene;
}

}  // namespace folio::render
