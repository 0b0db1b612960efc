#include "folio/geometry/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <embree3/rtcore.h>

#include "folio/error.h"

namespace folio {

namespace {

/// Planar triangles with their exact plane in double precision and the media on each side.
class PlanarTriangles final : public SurfaceSet {
  public:
    struct Prim {
        Vec3 normal;
        double offset;  // plane: dot(normal, x) == offset
        int32_t front, back;
    };
    std::vector<Prim> prims;

    SurfaceHit resolve(uint32_t prim_id, const Vec3& o, const Vec3& d, double t_float) const override {
        const Prim& p = prims[prim_id];
        SurfaceHit h;
        const double denom = dot(p.normal, d);
        // Re-intersect with the exact plane: t = (offset - n.o) / (n.d).
        h.t = denom != 0 ? (p.offset - dot(p.normal, o)) / denom : t_float;
        if (!std::isfinite(h.t)) h.t = t_float;
        h.normal = p.normal;
        h.front = p.front;
        h.back = p.back;
        return h;
    }
};

// Embree reports errors through a C callback; keep the message and throw after the call.
thread_local std::string t_embree_message;
void embree_error(void*, RTCError, const char* message) {
    t_embree_message = message ? message : "(no message)";
}

void check_embree(RTCDevice device, const std::string& where) {
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw Error(where + ": Embree: " + t_embree_message);
}

}  // namespace

SceneBuilder::SceneBuilder(const std::map<std::string, Material>& materials,
                           const std::vector<double>& wavelengths_nm, double tile_x_um, double tile_y_um,
                           Backing backing, std::string where)
    : m_materials(materials), m_wavelengths(wavelengths_nm), m_tile_x(tile_x_um), m_tile_y(tile_y_um),
      m_backing(backing), m_where(std::move(where)) {
    m_media.push_back(evaluate_material(air_material(), m_wavelengths, m_where + ": air"));
    m_medium_index["air"] = kAir;
}

int32_t SceneBuilder::medium(const std::string& name) {
    const auto found = m_medium_index.find(name);
    if (found != m_medium_index.end()) return found->second;
    const auto it = m_materials.find(name);
    if (it == m_materials.end()) throw Error(m_where + ": materials: no material named '" + name + "'");
    m_media.push_back(evaluate_material(it->second, m_wavelengths, m_where + ": materials." + name));
    const int32_t index = static_cast<int32_t>(m_media.size() - 1);
    m_medium_index[name] = index;
    return index;
}

int32_t SceneBuilder::add_medium(const Material& material, const std::string& where) {
    if (m_medium_index.count(material.name) || m_materials.count(material.name))
        throw Error(where + ": a medium named '" + material.name + "' exists already");
    m_media.push_back(evaluate_material(material, m_wavelengths, where));
    const int32_t index = static_cast<int32_t>(m_media.size() - 1);
    m_medium_index[material.name] = index;
    return index;
}

void SceneBuilder::add_full_plane(double z_um, int32_t below, int32_t above, const std::string& who) {
    auto it = m_full_planes.find(z_um);
    if (it == m_full_planes.end()) {
        m_full_planes[z_um] = {below, above};
        return;
    }
    auto& [old_below, old_above] = it->second;
    // Merge: one of the two must have air where the other has its material.
    if (old_above == kAir && below == kAir) {
        old_above = above;
    } else if (old_below == kAir && above == kAir) {
        old_below = below;
    } else {
        std::ostringstream os;
        os << m_where << ": " << who << ": overlaps another component at z = " << z_um << " um";
        throw Error(os.str());
    }
}

void SceneBuilder::add_film(double z_um, int32_t medium, double thickness_nm, bool coherent,
                            const std::string& who) {
    if (z_um != 0 && !m_full_planes.count(z_um)) {
        std::ostringstream os;
        os << m_where << ": " << who
           << ": a film needs a flat surface below it (layers, a halfspace or nothing), "
           << "not the top of the component at z = " << z_um << " um";
        throw Error(os.str());
    }
    FilmStackSpec& f = m_films[z_um];
    f.media.push_back(medium);
    f.thickness_nm.push_back(thickness_nm);
    f.coherent.push_back(coherent);
}

void SceneBuilder::add_quad(const std::array<Vec3, 4>& c, int32_t front, int32_t back) {
    const Vec3 n = cross(c[1] - c[0], c[2] - c[0]);
    if (!(length(n) > 0)) return;  // degenerate
    const Vec3 u = normalize(n);
    if (std::fabs(u.z) > 1 - 1e-12 && c[0].z == 0 && c[1].z == 0 && c[2].z == 0) return;  // the floor's
    if (front == back) return;
    m_faces.push_back({c, front, back});
}

void SceneBuilder::add_triangle(const std::array<Vec3, 3>& c, int32_t front, int32_t back) {
    const Vec3 n = cross(c[1] - c[0], c[2] - c[0]);
    if (!(length(n) > 0) || front == back) return;
    m_faces.push_back({{c[0], c[1], c[2], c[2]}, front, back, true});
}

void SceneBuilder::set_floor_medium(int32_t medium) {
    m_floor_medium = medium;
}

void SceneBuilder::add_geometry(GeometrySource source) {
    m_sources.push_back(std::move(source));
}

std::unique_ptr<SampleScene> SceneBuilder::commit(double z_top_um) {
    std::unique_ptr<SampleScene> scene(new SampleScene());
    scene->m_tile_x = m_tile_x;
    scene->m_tile_y = m_tile_y;
    scene->m_z_top = z_top_um;
    scene->m_backing = m_backing;
    scene->m_floor_medium = m_floor_medium;
    const double extent = std::max({m_tile_x, m_tile_y, z_top_um, 1.0});
    scene->m_offset = 8.0 * std::ldexp(extent, -23);  // eight float ulps of the extent

    // A ray may lie a few double ulps past a plane it has just reached; every event moves it a
    // whole offset off (PlaneStack).
    scene->m_planes = PlaneStack(scene->m_offset / 64);
    scene->m_wavelengths_nm = m_wavelengths;
    std::map<double, int32_t> film_of_plane;
    for (const auto& [z, f] : m_films) {
        film_of_plane[z] = static_cast<int32_t>(scene->m_films.size());
        scene->m_films.push_back(f);
    }
    if (film_of_plane.count(0.0)) scene->m_floor_film = film_of_plane[0.0];
    for (const auto& [z, media] : m_full_planes) {
        if (z == 0) continue;  // the floor is analytic
        const bool film = film_of_plane.count(z) > 0;
        if (media.first == media.second && !film) continue;  // index- and material-matched: no interface
        scene->m_planes.add({z, media.first, media.second, film ? film_of_plane[z] : -1});
    }
    if (!scene->m_planes.empty()) scene->m_orientations.horizontal = true;

    scene->m_media = m_media;
    const size_t media = m_media.size();
    scene->m_index_matched.resize(media * media);
    for (size_t a = 0; a < media; ++a)
        for (size_t b = 0; b < media; ++b)
            scene->m_index_matched[a * media + b] = Medium::index_matched(m_media[a], m_media[b]) ? 1 : 0;
    auto triangles = std::make_unique<PlanarTriangles>();
    std::vector<float> vertices;
    std::vector<uint32_t> indices;
    for (const Face& f : m_faces) {
        const Vec3 n = normalize(cross(f.corners[1] - f.corners[0], f.corners[2] - f.corners[0]));
        const uint32_t base = static_cast<uint32_t>(vertices.size() / 3);
        for (const Vec3& v : f.corners) {
            vertices.push_back(static_cast<float>(v.x));
            vertices.push_back(static_cast<float>(v.y));
            vertices.push_back(static_cast<float>(v.z));
        }
        const uint32_t tris[2][3] = {{base, base + 1, base + 2}, {base, base + 2, base + 3}};
        for (int k = 0; k < (f.triangle ? 1 : 2); ++k) {
            const auto& t = tris[k];
            indices.insert(indices.end(), {t[0], t[1], t[2]});
            triangles->prims.push_back({n, dot(n, f.corners[0]), f.front, f.back});
        }
        if (std::fabs(n.z) > 1 - 1e-9)
            scene->m_orientations.horizontal = true;
        else if (std::fabs(n.z) < 1e-9)
            scene->m_orientations.vertical = true;
        else
            scene->m_orientations.oblique = true;
    }
    scene->m_primitives = triangles->prims.size() + scene->m_planes.size();
    scene->m_bvh_geometry = !indices.empty() || !m_sources.empty();

    RTCDevice device = rtcNewDevice("verbose=0");
    if (!device) throw Error(m_where + ": cannot create the Embree device");
    rtcSetDeviceErrorFunction(device, embree_error, nullptr);
    scene->m_device = device;
    RTCScene rtc_scene = rtcNewScene(device);
    scene->m_scene = rtc_scene;
    rtcSetSceneFlags(rtc_scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(rtc_scene, RTC_BUILD_QUALITY_HIGH);
    if (!indices.empty()) {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size() / 3));
        std::copy(vertices.begin(), vertices.end(), vb);
        uint32_t* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), indices.size() / 3));
        std::copy(indices.begin(), indices.end(), ib);
        rtcCommitGeometry(geom);
        const unsigned id = rtcAttachGeometry(rtc_scene, geom);
        rtcReleaseGeometry(geom);
        scene->m_sets.resize(id + 1);
        scene->m_sets[id] = std::move(triangles);
    }
    for (GeometrySource& src : m_sources) {
        RTCGeometry geom = static_cast<RTCGeometry>(src.make(device));
        check_embree(device, m_where);
        const unsigned id = rtcAttachGeometry(rtc_scene, geom);
        rtcReleaseGeometry(geom);
        if (scene->m_sets.size() <= id) scene->m_sets.resize(id + 1);
        scene->m_sets[id] = std::move(src.surfaces);
        scene->m_primitives += src.primitives;
        scene->m_orientations.horizontal |= src.orientations.horizontal;
        scene->m_orientations.vertical |= src.orientations.vertical;
        scene->m_orientations.oblique |= src.orientations.oblique;
    }
    m_sources.clear();
    rtcCommitScene(rtc_scene);
    check_embree(device, m_where);
    return scene;
}

}  // namespace folio
