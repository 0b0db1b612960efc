#include "folio/geometry/plane_stack.h"

#include <algorithm>
#include <cmath>

#include "folio/error.h"

namespace folio {

void PlaneStack::add(const HorizontalPlane& plane) {
    const auto at = std::lower_bound(m_z.begin(), m_z.end(), plane.z_um);
    if (at != m_z.end() && *at == plane.z_um) throw Error("two full planes at the same height (internal)");
    const auto k = at - m_z.begin();
    m_z.insert(at, plane.z_um);
    m_planes.insert(m_planes.begin() + k, plane);
}

bool PlaneStack::next_hit(const Vec3& o, const Vec3& d, double t_max, SurfaceHit& hit) const {
    if (m_planes.empty() || !(d.z != 0)) return false;
    size_t k;
    if (d.z > 0) {  // the lowest plane above o.z - tolerance
        k = static_cast<size_t>(std::upper_bound(m_z.begin(), m_z.end(), o.z - m_tolerance_um) - m_z.begin());
        if (k == m_z.size()) return false;
    } else {  // the highest plane below o.z + tolerance
        const size_t above =
            static_cast<size_t>(std::lower_bound(m_z.begin(), m_z.end(), o.z + m_tolerance_um) - m_z.begin());
        if (above == 0) return false;
        k = above - 1;
    }
    // Plane z = z_k: t = (z_k - o.z) / d.z, at least 0 for an origin within the tolerance past it.
    const double t = std::max(0.0, (m_z[k] - o.z) / d.z);
    if (!(t <= t_max) || !std::isfinite(t)) return false;  // beyond t_max, or a ray all but level

    const HorizontalPlane& p = m_planes[k];
    hit.t = t;
    hit.normal = {0, 0, 1};
    hit.front = p.above;
    hit.back = p.below;
    hit.film = p.film;
    return true;
}

}  // namespace folio
