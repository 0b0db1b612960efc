#pragma once
// The glTF camera (perspective pinhole or orthographic; it looks along its node's -z with +y
// up), or, when the scene has none, a perspective camera looking down at the scene's bounds.
#include "folio/render/scene_desc.h"

namespace folio::render {

class Camera {
  public:
    Camera(const CameraDesc& desc, int width, int height, const Vec3& bounds_min, const Vec3& bounds_max);
    /// The ray through film position (x, y) in pixels (x right, y down, (0, 0) the top left).
    void generate(double x, double y, Vec3& origin, Vec3& direction) const;

  private:
    bool m_perspective = true;
    Vec3 m_position, m_forward, m_right, m_up;
    double m_half_w = 1, m_half_h = 1;  // tan(fov/2) extents, or orthographic half-sizes
    int m_width, m_height;
};

}  // namespace folio::render
