#include "folio/render/lights.h"

#include <algorithm>
#include <cmath>

#include <limits>

#include "folio/conventions.h"

namespace folio::render {

LightSet::LightSet(const SceneDesc& scene, const ColorSystem& colour, const Accel& accel,
                   const Environment* environment)
    : m_scene(scene), m_environment(environment), m_area_of_mesh(scene.meshes.size(), -1),
      m_channels(colour.channels()) {
    // Power estimates: directional lights and the environment light the scene's bounding disk.
    const double radius = std::max(1e-6, 0.5 * length(accel.bounds_max() - accel.bounds_min()));
    std::vector<double> power;
    const double disk = kPi * radius * radius;
    for (const PunctualLightDesc& l : scene.lights) {
        Rgb c = l.color;
        for (double& x : c)
            x *= l.intensity;
        const Channels radiance = colour.from_rgb_emission(c);
        const double lum = colour.luminance(radiance);
        double p = 0;
        switch (l.kind) {
        case PunctualLightDesc::Kind::Point:
            p = 4 * kPi * lum;
            break;
        case PunctualLightDesc::Kind::Spot:
            p = 2 * kPi * (1 - std::cos(l.outer_cone_rad)) * lum;
            break;
        case PunctualLightDesc::Kind::Directional:
            p = disk * lum;
            break;
        }
        if (!(p > 0)) continue;
        m_entries.push_back({Kind::Punctual, static_cast<int>(m_punctual.size())});
        m_punctual.push_back(l);
        m_punctual_radiance.push_back(radiance);
        power.push_back(p);
    }
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        const MeshDesc& mesh = scene.meshes[m];
        if (mesh.material < 0) continue;
        const MaterialDesc& mat = scene.materials[static_cast<size_t>(mesh.material)];
        const Channels radiance = colour.from_rgb_emission(mat.emissive);
        const double lum = colour.luminance(radiance);
        if (!(lum > 0)) continue;
        std::vector<double> areas;
        double total = 0;
        for (const auto& t : mesh.triangles) {
            const double a = 0.5 * length(cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                                                mesh.positions[t[2]] - mesh.positions[t[0]]));
            areas.push_back(a);
            total += a;
        }
        if (!(total > 0)) continue;
        m_area_of_mesh[m] = static_cast<int>(m_area.size());
        m_entries.push_back({Kind::Area, static_cast<int>(m_area.size())});
        m_area.push_back({static_cast<int>(m), static_cast<int>(m_entries.size()) - 1, radiance,
                          mat.double_sided, Distribution1D(areas), total});
        power.push_back(kPi * lum * total * (mat.double_sided ? 2 : 1));
    }
    if (environment && environment->mean_luminance() > 0) {
        m_environment_entry = static_cast<int>(m_entries.size());
        m_entries.push_back({Kind::Environment, 0});
        power.push_back(kPi * environment->mean_luminance() * disk);
    }
    m_select = Distribution1D(power);
}

bool LightSet::is_emissive(int mesh) const {
    return mesh >= 0 && static_cast<size_t>(mesh) < m_area_of_mesh.size() &&
           m_area_of_mesh[static_cast<size_t>(mesh)] >= 0;
}

Channels LightSet::emitted(int mesh, const Vec3& ng, const Vec3& w) const {
    if (!is_emissive(mesh)) return Channels(m_channels);
    const AreaLight& a = m_area[static_cast<size_t>(m_area_of_mesh[static_cast<size_t>(mesh)])];
    if (!a.two_sided && !(dot(ng, w) > 0)) return Channels(a.radiance.n);
    return a.radiance;
}

bool LightSet::sample(const Vec3& p, double u_light, double u1, double u2, LightSample& out) const {
    if (m_entries.empty()) return false;
    double p_select = 0;
    const int e = m_select.sample_discrete(u_light, p_select);
    if (e < 0 || !(p_select > 0)) return false;
    const Entry& entry = m_entries[static_cast<size_t>(e)];
    out.delta = false;
    switch (entry.kind) {
    case Kind::Punctual: {
        const PunctualLightDesc& l = m_punctual[static_cast<size_t>(entry.index)];
        out.delta = true;
        out.pdf = p_select;
        out.radiance = m_punctual_radiance[static_cast<size_t>(entry.index)];
        if (l.kind == PunctualLightDesc::Kind::Directional) {
            out.wi = -l.direction;
            out.distance = std::numeric_limits<double>::infinity();
            return true;
        }
        const Vec3 d = l.position - p;
        const double d2 = dot(d, d);
        if (!(d2 > 0)) return false;
        out.distance = std::sqrt(d2);
        out.wi = d / out.distance;
        double falloff = 1;
        if (l.kind == PunctualLightDesc::Kind::Spot) {
            // glTF's recommended smooth cone: t = clamp((cos - cos_outer) / (cos_inner - cos_outer)), t^2.
            const double cos_outer = std::cos(l.outer_cone_rad), cos_inner = std::cos(l.inner_cone_rad);
            const double cd = dot(l.direction, -out.wi);
            const double t = std::clamp((cd - cos_outer) / std::max(1e-3, cos_inner - cos_outer), 0.0, 1.0);
            falloff = t * t;
        }
        out.radiance *= falloff / d2;
        return falloff > 0;
    }
    case Kind::Area: {
        const AreaLight& a = m_area[static_cast<size_t>(entry.index)];
        const MeshDesc& mesh = m_scene.meshes[static_cast<size_t>(a.mesh)];
        double pdf_tri = 0;
        int t = -1;
        const double x = a.triangles.sample(u1, pdf_tri, t);
        if (t < 0) return false;
        const double u1r = std::clamp(x * a.triangles.size() - t, 0.0, 1.0);  // u1 reused inside the triangle
        // Uniform point on the triangle: b0 = 1 - sqrt(u), b1 = v sqrt(u).
        const auto& tri = mesh.triangles[static_cast<size_t>(t)];
        const double su = std::sqrt(u1r);
        const double b0 = 1 - su, b1 = u2 * su;
        const Vec3 &p0 = mesh.positions[tri[0]], &p1 = mesh.positions[tri[1]], &p2 = mesh.positions[tri[2]];
        const Vec3 pl = p0 * b0 + p1 * b1 + p2 * (1 - b0 - b1);
        Vec3 ng = normalize(cross(p1 - p0, p2 - p0));
        if (!mesh.normals.empty() &&
            dot(mesh.normals[tri[0]] + mesh.normals[tri[1]] + mesh.normals[tri[2]], ng) < 0)
            ng = -ng;
        const Vec3 d = pl - p;
        const double d2 = dot(d, d);
        if (!(d2 > 0)) return false;
        out.distance = std::sqrt(d2);
        out.wi = d / out.distance;
        const double cos_l = std::fabs(dot(ng, out.wi));
        if (!(cos_l > 1e-12)) return false;
        out.radiance = emitted(a.mesh, ng, -out.wi);
        out.pdf = p_select * d2 / (cos_l * a.area);
        return std::isfinite(out.pdf) && !out.radiance.is_black();
    }
    case Kind::Environment: {
        double pdf = 0;
        if (!m_environment->sample(u1, u2, out.wi, out.radiance, pdf)) return false;
        out.distance = std::numeric_limits<double>::infinity();
        out.pdf = p_select * pdf;
        return out.pdf > 0;
    }
    }
    return false;
}

double LightSet::pdf_emitter(int mesh, const Vec3& p, const Vec3& p_light, const Vec3& ng) const {
    if (!is_emissive(mesh)) return 0;
    const int ai = m_area_of_mesh[static_cast<size_t>(mesh)];
    const int entry = m_area[static_cast<size_t>(ai)].entry;
    const Vec3 d = p_light - p;
    const double d2 = dot(d, d);
    const double cos_l = std::fabs(dot(ng, d)) / std::sqrt(d2);
    if (!(cos_l > 1e-12)) return 0;
    return m_select.probability(entry) * d2 / (cos_l * m_area[static_cast<size_t>(ai)].area);
}

double LightSet::pdf_environment(const Vec3& dir) const {
    if (m_environment_entry < 0) return 0;
    return m_select.probability(m_environment_entry) * m_environment->pdf(dir);
}

}  // namespace folio::render
