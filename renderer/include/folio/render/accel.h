#pragma once
// The scene's triangles in an Embree BVH, and what a ray hits: the point (re-evaluated from the
// double-precision vertices), geometric and shading normals, texture coordinates and dp/du
// (the surface's u direction, the sheet's machine direction for table materials).
#include <embree3/rtcore.h>

#include "folio/render/scene_desc.h"

namespace folio::render {

struct SurfaceHit {
    double t = 0;
    int mesh = -1, prim = -1;
    Vec3 p, ng, ns, dpdu;  ///< ng from the winding, ns interpolated (= ng without normals)
    double u = 0, v = 0;   ///< texture coordinates (0 without TEXCOORD_0)
};

class Accel {
  public:
    explicit Accel(const SceneDesc& scene);
    ~Accel();
    Accel(const Accel&) = delete;
    Accel& operator=(const Accel&) = delete;

    /// Closest hit along o + t d, t in (0, tmax).
    bool intersect(const Vec3& o, const Vec3& d, double tmax, SurfaceHit& hit) const;
    /// Whether anything lies along o + t d, t in (0, tmax).
    bool occluded(const Vec3& o, const Vec3& d, double tmax) const;

    Vec3 bounds_min() const { return m_min; }
    Vec3 bounds_max() const { return m_max; }
    /// The offset that lifts a ray's origin off the surface at p: relative to the scene's scale,
    /// above Embree's single-precision error.
    double offset(const Vec3& p) const;
    /// Embree's closest hit alone, without resolving the surface (bare traversal, for measuring
    /// the renderer against it).
    bool closest_hit(const Vec3& o, const Vec3& d, double tmax, RTCRayHit& hit) const;

  private:
    const SceneDesc& m_scene;
    RTCDevice m_device = nullptr;
    RTCScene m_rtc = nullptr;
    Vec3 m_min, m_max;
};

}  // namespace folio::render
