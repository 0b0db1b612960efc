#pragma once
// The sample's full horizontal interfaces -- cell-wall layers, a turbid slab's faces, a binder's
// or a flat ink's bottom and top -- as planes over the whole periodic tile, sorted by height. A
// ray meets the next plane above or below it in closed form, in double precision: a sheet made
// of planes only (layered sheets, turbid slabs, films on them) needs no BVH query at all, and in
// a scene with other surfaces the plane found bounds the BVH query from above.
#include <cstdint>
#include <vector>

#include "folio/geometry/surface_hit.h"
#include "folio/vec3.h"

namespace folio {

/// A full plane at height z_um: the medium below and above it, and its thin-film stack (or -1).
struct HorizontalPlane {
    double z_um = 0;
    int32_t below = 0, above = 0;
    int32_t film = -1;
};

class PlaneStack {
  public:
    /// tolerance_um: how far a ray's origin may lie past a plane in its direction of travel and
    /// still meet it (at t = 0). Rounding of a hit point p + t d leaves the point a few double
    /// ulps on either side of the plane; the tracer moves a ray a whole offset off a surface
    /// after every event, so a tolerance far above the rounding and far below that offset
    /// catches the first without ever meeting a plane just left.
    explicit PlaneStack(double tolerance_um = 0) : m_tolerance_um(tolerance_um) {}

    /// Planes in any order, at distinct heights.
    void add(const HorizontalPlane& plane);
    bool empty() const { return m_planes.empty(); }
    size_t size() const { return m_planes.size(); }
    const std::vector<HorizontalPlane>& planes() const { return m_planes; }

    /// The first plane the ray o + t d meets for t in [0, t_max]: its distance, the normal +z
    /// (front: the medium above). False for a horizontal ray or none within t_max.
    bool next_hit(const Vec3& o, const Vec3& d, double t_max, SurfaceHit& hit) const;

  private:
    std::vector<HorizontalPlane> m_planes;  // ascending z
    std::vector<double> m_z;                // the same heights, for the search
    double m_tolerance_um;
};

}  // namespace folio
