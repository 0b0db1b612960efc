#pragma once
// Builds small glTF 2.0 documents: meshes with embedded base64 buffers, materials, a look-at
// camera, punctual lights, scene extras (environment). The tests build their scenes with it;
// folio-fit writes its exported material with it.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "folio/vec3.h"

namespace folio {

inline std::string base64(const std::vector<unsigned char>& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const unsigned v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += t[v & 63];
    }
    if (i + 1 == in.size()) {
        const unsigned v = in[i] << 16;
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == in.size()) {
        const unsigned v = (in[i] << 16) | (in[i + 1] << 8);
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

struct MeshData {
    std::vector<Vec3> positions, normals;
    std::vector<std::array<double, 2>> uvs;
    std::vector<uint32_t> indices;
};

/// A w x h quad in the plane y = 0 centred at the origin, normal +y, u along +x, v along +z.
inline MeshData quad_xz(double w, double h) {
    MeshData m;
    m.positions = {{-w / 2, 0, -h / 2}, {w / 2, 0, -h / 2}, {w / 2, 0, h / 2}, {-w / 2, 0, h / 2}};
    m.normals.assign(4, Vec3{0, 1, 0});
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.indices = {0, 2, 1, 0, 3, 2};
    return m;
}

/// A UV sphere of radius r at the origin with exact normals.
inline MeshData uv_sphere(double r, int rings, int segments) {
    MeshData m;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            const double th = 3.141592653589793 * i / rings, ph = 2 * 3.141592653589793 * j / segments;
            const Vec3 n{std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
            m.positions.push_back(n * r);
            m.normals.push_back(n);
            m.uvs.push_back({static_cast<double>(j) / segments, static_cast<double>(i) / rings});
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const uint32_t a = static_cast<uint32_t>(i * (segments + 1) + j), b = a + 1;
            const uint32_t c = a + static_cast<uint32_t>(segments + 1), d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
        }
    return m;
}

class GltfBuilder {
  public:
    GltfBuilder() {
        m_j["asset"] = {{"version", "2.0"}};
        m_j["scene"] = 0;
        m_j["scenes"] = {{{"nodes", nlohmann::json::array()}}};
    }

    int material(const std::string& name, std::array<double, 3> base, double metallic, double roughness,
                 std::array<double, 3> emissive = {0, 0, 0}, double specular = 1.0,
                 bool double_sided = false) {
        nlohmann::json m = {{"name", name},
                            {"pbrMetallicRoughness",
                             {{"baseColorFactor", {base[0], base[1], base[2], 1.0}},
                              {"metallicFactor", metallic},
                              {"roughnessFactor", roughness}}},
                            {"doubleSided", double_sided}};
        const double emax = std::max({emissive[0], emissive[1], emissive[2]});
        if (emax > 0) {
            if (emax > 1) {
                m["emissiveFactor"] = {emissive[0] / emax, emissive[1] / emax, emissive[2] / emax};
                m["extensions"]["KHR_materials_emissive_strength"] = {{"emissiveStrength", emax}};
            } else {
                m["emissiveFactor"] = {emissive[0], emissive[1], emissive[2]};
            }
        }
        if (specular != 1.0) m["extensions"]["KHR_materials_specular"] = {{"specularFactor", specular}};
        return material(m);
    }
    /// A material given whole; the extensions it uses are declared.
    int material(const nlohmann::json& m) {
        if (m.contains("extensions"))
            for (const auto& e : m["extensions"].items())
                use_extension(e.key());
        m_j["materials"].push_back(m);
        return static_cast<int>(m_j["materials"].size()) - 1;
    }
    /// Declares an extension in extensionsUsed (once).
    void use_extension(const std::string& name) {
        nlohmann::json& used = m_j["extensionsUsed"];
        if (!used.is_array()) used = nlohmann::json::array();
        for (const auto& u : used)
            if (u == name) return;
        used.push_back(name);
    }

    /// Adds a mesh and a node for it (with an optional node matrix, column-major).
    int mesh(const std::string& name, const MeshData& d, int material, const nlohmann::json& extras = nullptr,
             const std::vector<double>& matrix = {}) {
        nlohmann::json attrs;
        attrs["POSITION"] = accessor_vec3(d.positions, true);
        if (!d.normals.empty()) attrs["NORMAL"] = accessor_vec3(d.normals, false);
        if (!d.uvs.empty()) attrs["TEXCOORD_0"] = accessor_vec2(d.uvs);
        nlohmann::json prim = {{"attributes", attrs}, {"indices", accessor_u32(d.indices)}, {"mode", 4}};
        if (material >= 0) prim["material"] = material;
        nlohmann::json mesh = {{"name", name}, {"primitives", {prim}}};
        if (!extras.is_null()) mesh["extras"] = extras;
        m_j["meshes"].push_back(mesh);
        nlohmann::json node = {{"mesh", static_cast<int>(m_j["meshes"].size()) - 1}};
        if (!matrix.empty()) node["matrix"] = matrix;
        return node_(node);
    }

    /// A perspective camera at eye looking at target.
    void camera(double yfov_rad, const Vec3& eye, const Vec3& target, const Vec3& up = {0, 1, 0}) {
        m_j["cameras"].push_back(
            {{"type", "perspective"}, {"perspective", {{"yfov", yfov_rad}, {"znear", 0.001}}}});
        node_(
            {{"camera", static_cast<int>(m_j["cameras"].size()) - 1}, {"matrix", look_at(eye, target, up)}});
    }

    void light(const std::string& type, std::array<double, 3> color, double intensity, const Vec3& position,
               const Vec3& target) {
        use_extension("KHR_lights_punctual");
        nlohmann::json l = {{"type", type}, {"color", color}, {"intensity", intensity}};
        if (type == "spot") l["spot"] = {{"innerConeAngle", 0.3}, {"outerConeAngle", 0.6}};
        m_j["extensions"]["KHR_lights_punctual"]["lights"].push_back(l);
        const int li = static_cast<int>(m_j["extensions"]["KHR_lights_punctual"]["lights"].size()) - 1;
        node_({{"extensions", {{"KHR_lights_punctual", {{"light", li}}}}},
               {"matrix", look_at(position, target, {0, 1, 0.001})}});
    }

    void environment_color(std::array<double, 3> c) { m_j["scenes"][0]["extras"]["environment_color"] = c; }

    nlohmann::json& json() { return m_j; }

    /// The document as text, its buffer embedded.
    std::string text(int indent = -1) {
        m_j["buffers"] = {
            {{"byteLength", m_bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(m_bin)}}};
        return m_j.dump(indent);
    }
    void write(const std::string& path) { std::ofstream(path) << text(); }

  private:
    static std::vector<double> look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
        const Vec3 f = normalize(target - eye);
        Vec3 r = cross(f, up);
        if (length(r) < 1e-9) r = cross(f, Vec3{1, 0, 0});
        r = normalize(r);
        const Vec3 u = cross(r, f);
        return {r.x, r.y, r.z, 0, u.x, u.y, u.z, 0, -f.x, -f.y, -f.z, 0, eye.x, eye.y, eye.z, 1};
    }
    int node_(const nlohmann::json& node) {
        m_j["nodes"].push_back(node);
        const int n = static_cast<int>(m_j["nodes"].size()) - 1;
        m_j["scenes"][0]["nodes"].push_back(n);
        return n;
    }
    int view(size_t offset, size_t length) {
        m_j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
        return static_cast<int>(m_j["bufferViews"].size()) - 1;
    }
    template <class T> size_t append(const std::vector<T>& values) {
        while (m_bin.size() % 4)
            m_bin.push_back(0);
        const size_t at = m_bin.size();
        const auto* p = reinterpret_cast<const unsigned char*>(values.data());
        m_bin.insert(m_bin.end(), p, p + values.size() * sizeof(T));
        return at;
    }
    int accessor_vec3(const std::vector<Vec3>& v, bool bounds) {
        std::vector<float> f;
        std::array<double, 3> lo{1e30, 1e30, 1e30}, hi{-1e30, -1e30, -1e30};
        for (const Vec3& p : v) {
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], p[k]);
                hi[k] = std::max(hi[k], p[k]);
            }
            f.insert(f.end(), {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        }
        const size_t at = append(f);
        nlohmann::json a = {{"bufferView", view(at, f.size() * 4)},
                            {"componentType", 5126},
                            {"count", v.size()},
                            {"type", "VEC3"}};
        if (bounds) {
            a["min"] = lo;
            a["max"] = hi;
        }
        m_j["accessors"].push_back(a);
        return static_cast<int>(m_j["accessors"].size()) - 1;
    }
    int accessor_vec2(const std::vector<std::array<double, 2>>& v) {
        std::vector<float> f;
        for (const auto& p : v)
            f.insert(f.end(), {static_cast<float>(p[0]), static_cast<float>(p[1])});
        const size_t at = append(f);
        m_j["accessors"].push_back({{"bufferView", view(at, f.size() * 4)},
                                    {"componentType", 5126},
                                    {"count", v.size()},
                                    {"type", "VEC2"}});
        return static_cast<int>(m_j["accessors"].size()) - 1;
    }
    int accessor_u32(const std::vector<uint32_t>& v) {
        const size_t at = append(v);
        m_j["accessors"].push_back({{"bufferView", view(at, v.size() * 4)},
                                    {"componentType", 5125},
                                    {"count", v.size()},
                                    {"type", "SCALAR"}});
        return static_cast<int>(m_j["accessors"].size()) - 1;
    }

    nlohmann::json m_j;
    std::vector<unsigned char> m_bin;
};

}  // namespace folio
