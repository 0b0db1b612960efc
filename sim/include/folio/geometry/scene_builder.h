#pragma once
// Builds a SampleScene. Components (layers, formation, later spheres, fibres, coatings, ink and
// films) add surfaces through this interface only; the tracer never changes for a new one.
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "folio/geometry/sample_scene.h"
#include "folio/material/material.h"

namespace folio {

/// A geometry handed to Embree at commit: make(device) creates and commits an RTCGeometry
/// (returned as void*), surfaces resolves its hits.
struct GeometrySource {
    std::function<void*(void* device)> make;
    std::unique_ptr<SurfaceSet> surfaces;
    SurfaceOrientations orientations;
    size_t primitives = 0;
};

class SceneBuilder {
  public:
    /// materials: the model's table ("air" is built in); where: the model file, for errors.
    SceneBuilder(const std::map<std::string, Material>& materials, const std::vector<double>& wavelengths_nm,
                 double tile_x_um, double tile_y_um, Backing backing, std::string where);

    /// Index of a material's medium (evaluated at the wavelengths once). 0 is air.
    int32_t medium(const std::string& material_name);
    /// A medium a component makes of its own (a turbid slab's material), added under its name,
    /// which must not be a material's; `where` names it in errors. Returns its index; medium_at
    /// lets the component set what only it knows (a slab's bounds).
    int32_t add_medium(const Material& material, const std::string& where);
    Medium& medium_at(int32_t index) { return m_media[static_cast<size_t>(index)]; }
    static constexpr int32_t kAir = kAirMedium;

    double tile_x_um() const { return m_tile_x; }
    double tile_y_um() const { return m_tile_y; }
    Backing backing() const { return m_backing; }

    /// A horizontal interface over the whole tile at height z. Planes at the same z merge: a
    /// layer's top (wall below, air above) and the next component's bottom (air below, wall
    /// above) become one wall/wall interface, dropped when both sides are the same medium.
    /// `who` names the component in errors (overlapping media).
    void add_full_plane(double z_um, int32_t below, int32_t above, const std::string& who);

    /// A planar convex quad with corners counter-clockwise seen from its front side (the side
    /// its normal points to). Horizontal quads at z = 0 are the floor's and are skipped.
    void add_quad(const std::array<Vec3, 4>& corners, int32_t front, int32_t back);

    /// A triangle with corners counter-clockwise seen from its front side.
    void add_triangle(const std::array<Vec3, 3>& corners, int32_t front, int32_t back);

    /// A thin film (thickness in nanometres: no extent at the tile's scale) on the horizontal
    /// interface at height z, above the films already there. It needs a flat surface: a full
    /// plane at z, or the floor (z = 0). `who` names the component in errors.
    void add_film(double z_um, int32_t medium, double thickness_nm, bool coherent, const std::string& who);

    /// Whether a full plane was added at exactly z.
    bool has_full_plane(double z_um) const { return m_full_planes.count(z_um) > 0; }

    /// Any other geometry: spheres, fibres, planes with holes.
    void add_geometry(GeometrySource source);

    /// The medium below the floor (a halfspace's substrate). Default air.
    void set_floor_medium(int32_t medium);

    std::unique_ptr<SampleScene> commit(double z_top_um);

  private:
    struct Face {
        std::array<Vec3, 4> corners;
        int32_t front, back;
        bool triangle = false;
    };
    const std::map<std::string, Material>& m_materials;
    std::vector<double> m_wavelengths;
    double m_tile_x, m_tile_y;
    Backing m_backing;
    std::string m_where;
    std::vector<Medium> m_media;
    std::map<std::string, int32_t> m_medium_index;
    std::map<double, std::pair<int32_t, int32_t>> m_full_planes;  // z -> (below, above)
    std::map<double, FilmStackSpec> m_films;                      // z -> films, bottom up
    std::vector<Face> m_faces;
    std::vector<GeometrySource> m_sources;
    int32_t m_floor_medium = kAir;
};

}  // namespace folio
