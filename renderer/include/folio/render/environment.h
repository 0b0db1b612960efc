#pragma once
// Light from infinitely far away: a constant colour, or a latitude-longitude OpenEXR map
// sampled in proportion to luminance x sin(theta) (pbrt-v3 14.2.4). World is glTF's y up:
//   theta = acos(d.y), phi = atan2(d.x, -d.z);  u = phi / 2pi + 1/2,  v = theta / pi
// (v = 0 is the image's top row: the zenith). Solid-angle density p(d) = p(u, v) / (2 pi^2 sin theta).
#include <memory>

#include "folio/render/color_system.h"
#include "folio/render/distribution.h"
#include "folio/render/image.h"
#include "folio/render/scene_desc.h"

namespace folio::render {

class Environment {
  public:
    /// Null when the scene has no environment (nothing is built for it).
    static std::unique_ptr<Environment> create(const EnvironmentDesc& desc, const ColorSystem& colour);

    Channels radiance(const Vec3& dir) const;
    /// A direction towards the environment with its radiance and solid-angle density.
    bool sample(double u1, double u2, Vec3& dir, Channels& radiance, double& pdf) const;
    double pdf(const Vec3& dir) const;
    /// Mean luminance over the sphere (for choosing between lights).
    double mean_luminance() const { return m_mean_luminance; }

  private:
    Environment() = default;
    const ColorSystem* m_colour = nullptr;
    bool m_constant = true;
    Channels m_constant_radiance;
    Image m_image;
    Distribution2D m_distribution;
    double m_mean_luminance = 0;
};

}  // namespace folio::render
