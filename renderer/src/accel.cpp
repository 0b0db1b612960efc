#include "folio/render/accel.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "folio/error.h"

namespace folio::render {
namespace {

// An Embree ray o + t d, t in (0, tmax], in single precision.
RTCRay embree_ray(const Vec3& o, const Vec3& d, double tmax) {
    RTCRay ray;
    ray.org_x = static_cast<float>(o.x);
    ray.org_y = static_cast<float>(o.y);
    ray.org_z = static_cast<float>(o.z);
    ray.dir_x = static_cast<float>(d.x);
    ray.dir_y = static_cast<float>(d.y);
    ray.dir_z = static_cast<float>(d.z);
    ray.tnear = 0.0f;
    ray.tfar = static_cast<float>(std::min(tmax, 3.0e38));
    ray.mask = 0xFFFFFFFFu;
    ray.flags = 0;
    ray.time = 0;
    ray.id = 0;
    return ray;
}

void embree_error(void*, RTCError code, const char* message) {
    if (code != RTC_ERROR_NONE) throw Error(std::string("Embree: ") + (message ? message : "unknown error"));
}

}  // namespace

Accel::Accel(const SceneDesc& scene) : m_scene(scene) {
    m_device = rtcNewDevice("verbose=0");
    if (!m_device) throw Error("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(m_device, embree_error, nullptr);
    m_rtc = rtcNewScene(m_device);
    rtcSetSceneBuildQuality(m_rtc, RTC_BUILD_QUALITY_HIGH);
    const double inf = std::numeric_limits<double>::infinity();
    m_min = {inf, inf, inf};
    m_max = {-inf, -inf, -inf};
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        const MeshDesc& mesh = scene.meshes[m];
        RTCGeometry g = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
        float* v = static_cast<float*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            const Vec3& p = mesh.positions[i];
            v[3 * i] = static_cast<float>(p.x);
            v[3 * i + 1] = static_cast<float>(p.y);
            v[3 * i + 2] = static_cast<float>(p.z);
            m_min = {std::min(m_min.x, p.x), std::min(m_min.y, p.y), std::min(m_min.z, p.z)};
            m_max = {std::max(m_max.x, p.x), std::max(m_max.y, p.y), std::max(m_max.z, p.z)};
        }
        unsigned* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
        for (size_t t = 0; t < mesh.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k)
                idx[3 * t + static_cast<size_t>(k)] = mesh.triangles[t][static_cast<size_t>(k)];
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(m_rtc, g, static_cast<unsigned>(m));
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(m_rtc);
}

Accel::~Accel() {
    if (m_rtc) rtcReleaseScene(m_rtc);
    if (m_device) rtcReleaseDevice(m_device);
}

double Accel::offset(const Vec3& p) const {
    const double scale =
        std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), 1e-3 * length(m_max - m_min)});
    return 1e-5 * scale;
}

bool Accel::closest_hit(const Vec3& o, const Vec3& d, double tmax, RTCRayHit& rh) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rh.ray = embree_ray(o, d, tmax);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m_rtc, &ctx, &rh);
    return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool Accel::intersect(const Vec3& o, const Vec3& d, double tmax, SurfaceHit& hit) const {
    RTCRayHit rh;
    if (!closest_hit(o, d, tmax, rh)) return false;
    const MeshDesc& mesh = m_scene.meshes[rh.hit.geomID];
    const auto& tri = mesh.triangles[rh.hit.primID];
    const double b1 = rh.hit.u, b2 = rh.hit.v, b0 = 1 - b1 - b2;
    hit.t = rh.ray.tfar;
    hit.mesh = static_cast<int>(rh.hit.geomID);
    hit.prim = static_cast<int>(rh.hit.primID);
    const Vec3 &p0 = mesh.positions[tri[0]], &p1 = mesh.positions[tri[1]], &p2 = mesh.positions[tri[2]];
    hit.p = p0 * b0 + p1 * b1 + p2 * b2;
    const Vec3 c = cross(p1 - p0, p2 - p0);
    const double cl = length(c);
    hit.ng = cl > 0 ? c / cl : Vec3{0, 0, 1};
    hit.ns = hit.ng;
    if (!mesh.normals.empty()) {
        const Vec3 n = mesh.normals[tri[0]] * b0 + mesh.normals[tri[1]] * b1 + mesh.normals[tri[2]] * b2;
        const double nl = length(n);
        if (nl > 1e-12 && std::isfinite(nl)) {
            hit.ns = n / nl;
            if (dot(hit.ns, hit.ng) < 0) hit.ng = -hit.ng;  // authored normals decide the front
        }
    }
    hit.dpdu = {0, 0, 0};
    hit.u = hit.v = 0;
    if (!mesh.uvs.empty()) {
        const auto &t0 = mesh.uvs[tri[0]], &t1 = mesh.uvs[tri[1]], &t2 = mesh.uvs[tri[2]];
        hit.u = t0[0] * b0 + t1[0] * b1 + t2[0] * b2;
        hit.v = t0[1] * b0 + t1[1] * b1 + t2[1] * b2;
        // dp/du from the triangle's uv parameterisation (pbrt-v3 3.6.2).
        const double du02 = t0[0] - t2[0], dv02 = t0[1] - t2[1], du12 = t1[0] - t2[0], dv12 = t1[1] - t2[1];
        const double det = du02 * dv12 - dv02 * du12;
        if (std::fabs(det) > 1e-20) {
            const Vec3 dp = ((p0 - p2) * dv12 - (p1 - p2) * dv02) / det;
            if (is_finite(dp)) hit.dpdu = dp;
        }
    }
    return true;
}

bool Accel::occluded(const Vec3& o, const Vec3& d, double tmax) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay ray = embree_ray(o, d, tmax);
    rtcOccluded1(m_rtc, &ctx, &ray);
    return ray.tfar < 0;
}

}  // namespace folio::render
