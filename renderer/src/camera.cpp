#include "folio/render/camera.h"

#include <cmath>

namespace folio::render {

Camera::Camera(const CameraDesc& desc, int width, int height, const Vec3& bmin, const Vec3& bmax)
    : m_width(width), m_height(height) {
    CameraDesc d = desc;
    if (!d.present) {
        const Vec3 centre = (bmin + bmax) * 0.5;
        const double radius = 0.5 * length(bmax - bmin);
        d.perspective = true;
        d.yfov_rad = 0.7;
        d.forward = normalize(Vec3{0, -1, -1.2});
        d.position = centre - d.forward * (radius / std::tan(0.35) * 1.1);
        d.up = {0, 1, 0};
    }
    m_perspective = d.perspective;
    m_position = d.position;
    m_forward = normalize(d.forward);
    Vec3 right = cross(m_forward, d.up);
    if (!(length(right) > 1e-9))
        right = cross(m_forward, std::fabs(m_forward.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 0, 1});
    m_right = normalize(right);
    m_up = cross(m_right, m_forward);
    const double aspect = static_cast<double>(width) / height;
    if (m_perspective) {
        m_half_h = std::tan(0.5 * d.yfov_rad);
        m_half_w = m_half_h * aspect;
    } else {
        m_half_h = d.ymag;
        m_half_w = d.ymag * aspect;
    }
}

void Camera::generate(double x, double y, Vec3& origin, Vec3& direction) const {
    const double sx = (2 * x / m_width - 1) * m_half_w, sy = (1 - 2 * y / m_height) * m_half_h;
    if (m_perspective) {
        origin = m_position;
        direction = normalize(m_forward + m_right * sx + m_up * sy);
    } else {
        origin = m_position + m_right * sx + m_up * sy;
        direction = m_forward;
    }
}

}  // namespace folio::render
