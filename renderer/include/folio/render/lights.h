#pragma once
// Every light of a scene behind one sampling interface for next-event estimation: punctual
// lights (KHR_lights_punctual), emissive meshes as area lights (uniform by area over their
// triangles), and the environment. One light is chosen in proportion to an estimate of its
// power, then a point or direction on it.
#include <vector>

#include "folio/render/accel.h"
#include "folio/render/distribution.h"
#include "folio/render/environment.h"

namespace folio::render {

struct LightSample {
    Vec3 wi;              ///< unit direction from the shaded point towards the light
    double distance = 0;  ///< to the light's point (infinite for directional and environment)
    Channels radiance;    ///< arriving radiance (punctual: intensity / d^2, irradiance)
    double pdf =
        0;  ///< solid-angle density including the light's selection; delta lights: the selection probability
    bool delta = false;  ///< a punctual light: no BSDF sample can hit it
};

class LightSet {
  public:
    LightSet(const SceneDesc& scene, const ColorSystem& colour, const Accel& accel,
             const Environment* environment);

    bool empty() const { return m_entries.empty(); }
    bool sample(const Vec3& p, double u_light, double u1, double u2, LightSample& out) const;
    /// Radiance that emissive mesh `mesh` sends from a point with geometric normal ng towards
    /// the unit direction w (black for non-emissive meshes and the back of one-sided emitters).
    Channels emitted(int mesh, const Vec3& ng, const Vec3& w) const;
    bool is_emissive(int mesh) const;
    /// Density with which sample() from p picks the point p_light (normal ng) of mesh `mesh`.
    double pdf_emitter(int mesh, const Vec3& p, const Vec3& p_light, const Vec3& ng) const;
    /// Density with which sample() picks the environment direction dir.
    double pdf_environment(const Vec3& dir) const;
    const Environment* environment() const { return m_environment; }

  private:
    enum class Kind { Punctual, Area, Environment };
    struct Entry {
        Kind kind;
        int index;
    };
    struct AreaLight {
        int mesh;
        int entry;
        Channels radiance;
        bool two_sided;
        Distribution1D triangles;
        double area;
    };
    const SceneDesc& m_scene;
    const Environment* m_environment;
    std::vector<PunctualLightDesc> m_punctual;
    std::vector<Channels> m_punctual_radiance;
    std::vector<AreaLight> m_area;
    std::vector<int> m_area_of_mesh;
    std::vector<Entry> m_entries;
    Distribution1D m_select;
    int m_environment_entry = -1;
    int m_channels = 3;
};

}  // namespace folio::render
