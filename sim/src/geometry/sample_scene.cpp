#include "folio/geometry/sample_scene.h"

#include <cmath>
#include <limits>

#include <embree3/rtcore.h>

namespace folio {

SampleScene::~SampleScene() {
    if (m_scene) rtcReleaseScene(static_cast<RTCScene>(m_scene));
    if (m_device) rtcReleaseDevice(static_cast<RTCDevice>(m_device));
}

bool SampleScene::intersect(const Vec3& o, const Vec3& d, double t_max, SurfaceHit& hit) const {
    const bool on_plane = m_planes.next_hit(o, d, t_max, hit);
    if (!m_scene || !m_bvh_geometry) return on_plane;
    if (on_plane) t_max = hit.t;  // another surface must come before the plane
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x);
    rh.ray.org_y = static_cast<float>(o.y);
    rh.ray.org_z = static_cast<float>(o.z);
    rh.ray.dir_x = static_cast<float>(d.x);
    rh.ray.dir_y = static_cast<float>(d.y);
    rh.ray.dir_z = static_cast<float>(d.z);
    rh.ray.tnear = 0.0f;
    const float far = static_cast<float>(t_max);
    rh.ray.tfar = std::isfinite(far) ? std::nextafter(far, std::numeric_limits<float>::infinity())
                                     : std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0.0f;
    rh.ray.id = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(static_cast<RTCScene>(m_scene), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return on_plane;
    const SurfaceHit other = m_sets[rh.hit.geomID]->resolve(rh.hit.primID, o, d, rh.ray.tfar);
    if (!(other.t <= t_max)) return on_plane;  // the plane, the wall or the floor comes first
    hit = other;
    if (hit.t < 0) hit.t = 0;
    return true;
}

}  // namespace folio
