#pragma once
// The sample tile as a scene: periodic in x and y over [0, tile_x] x [0, tile_y] (um),
// stacked from the floor z = 0 up to z_top. Every surface knows the medium on each side, so a
// ray always knows which medium it is in. The floor is analytic (not in the BVH): backing
// "black" absorbs, "white" is an ideal Lambertian reflector in optical contact with what lies
// on it, and otherwise the floor is the interface to `floor_medium` (air, or a halfspace's
// substrate) below. Full horizontal planes are a PlaneStack, met in closed form; every other
// surface is in an Embree BVH.
#include <cstdint>
#include <memory>
#include <vector>

#include "folio/geometry/plane_stack.h"
#include "folio/geometry/surface_hit.h"
#include "folio/material/material.h"
#include "folio/vec3.h"

namespace folio {

enum class Backing { None, Black, White };

/// Thin films on a horizontal interface, listed from the bottom up (film_stack.h).
struct FilmStackSpec {
    std::vector<int32_t> media;  ///< each film's medium
    std::vector<double> thickness_nm;
    std::vector<bool> coherent;
};

/// A set of surfaces registered as one Embree geometry. Resolves Embree's single-precision hit
/// into an exact double-precision one (primitives re-intersect analytically).
class SurfaceSet {
  public:
    virtual ~SurfaceSet() = default;
    /// Refines the hit of primitive prim_id at Embree distance t_float on the ray (o, d).
    virtual SurfaceHit resolve(uint32_t prim_id, const Vec3& o, const Vec3& d, double t_float) const = 0;
};

/// The medium index of air in every scene: the medium a ray starts and leaves in.
inline constexpr int32_t kAirMedium = 0;

/// Which surface orientations a scene holds (drives what transport can leave out).
struct SurfaceOrientations {
    bool horizontal = false;  ///< normals along +-z
    bool vertical = false;    ///< normals in the x-y plane
    bool oblique = false;     ///< anything else (curved surfaces included)
};

class SampleScene {
  public:
    SampleScene(const SampleScene&) = delete;
    SampleScene& operator=(const SampleScene&) = delete;
    ~SampleScene();

    /// Closest hit on the ray o + t d with t in [0, t_max]; false when nothing is hit. The full
    /// planes are met in closed form (PlaneStack); Embree is asked only for the other surfaces,
    /// and only up to the plane found.
    bool intersect(const Vec3& o, const Vec3& d, double t_max, SurfaceHit& hit) const;

    double tile_x_um() const { return m_tile_x; }
    double tile_y_um() const { return m_tile_y; }
    double z_top_um() const { return m_z_top; }
    Backing backing() const { return m_backing; }
    int32_t floor_medium() const { return m_floor_medium; }
    const std::vector<Medium>& media() const { return m_media; }
    const Medium& medium(int32_t index) const { return m_media[index]; }
    /// Medium::index_matched(medium(a), medium(b)), looked up (the tracer asks at every surface).
    bool index_matched(int32_t a, int32_t b) const {
        return m_index_matched[static_cast<size_t>(a) * m_media.size() + static_cast<size_t>(b)] != 0;
    }
    /// Scale-aware self-intersection offset (um): a few float ulps of the scene's extent.
    double offset_um() const { return m_offset; }
    const SurfaceOrientations& orientations() const { return m_orientations; }
    size_t primitive_count() const { return m_primitives; }
    const std::vector<FilmStackSpec>& films() const { return m_films; }
    /// The film stack on the floor (z = 0), or -1.
    int32_t floor_film() const { return m_floor_film; }
    const std::vector<double>& wavelengths_nm() const { return m_wavelengths_nm; }
    /// The Embree scene (RTCScene) itself, for measurements against bare traversal: every
    /// surface but the full planes.
    void* embree_scene() const { return m_scene; }
    /// The full horizontal planes, bottom up (the floor is not one).
    const PlaneStack& planes() const { return m_planes; }

  private:
    friend class SceneBuilder;
    SampleScene() = default;

    void* m_device = nullptr;                         // RTCDevice
    void* m_scene = nullptr;                          // RTCScene
    std::vector<std::unique_ptr<SurfaceSet>> m_sets;  // indexed by Embree geometry id
    bool m_bvh_geometry = false;                      // anything but full planes
    PlaneStack m_planes;
    std::vector<Medium> m_media;
    std::vector<uint8_t> m_index_matched;  // media x media
    double m_tile_x = 0, m_tile_y = 0, m_z_top = 0, m_offset = 0;
    Backing m_backing = Backing::None;
    int32_t m_floor_medium = 0;
    SurfaceOrientations m_orientations;
    size_t m_primitives = 0;
    std::vector<FilmStackSpec> m_films;
    int32_t m_floor_film = -1;
    std::vector<double> m_wavelengths_nm;
};

}  // namespace folio
