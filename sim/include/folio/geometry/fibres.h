#pragma once
// Hollow wood fibres (Schramm & Meyer, "Anisotropic Reflection Functions due to Fiber
// Orientation"): concentric capped elliptic cylinders -- the outer wall and the lumen -- lying
// horizontally at any azimuth, flattened vertically (semi-axes a across, b = a * flatten up).
// Exact primitives: Embree user geometry, intersected in double precision.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "folio/geometry/scene_builder.h"

namespace folio {

/// A closed capped elliptic cylinder with a horizontal axis: points x with
/// |(x - c).u| <= half_length and ((x - c).v / a)^2 + ((x - c).z / b)^2 <= 1, where
/// u = (cos angle, sin angle, 0) and v = (-sin angle, cos angle, 0).
struct EllipticCylinder {
    Vec3 centre;
    double angle_rad = 0;
    double half_length = 1, a = 1, b = 1;

    Vec3 axis() const;
    /// Half-extents in x and y of the footprint's bounding box: |u_x| h + |u_y| a, |u_y| h + |u_x| a.
    std::pair<double, double> footprint_half_extent() const;
    /// Smallest t in (t_min, t_max) where the ray o + t d crosses the surface; false if none.
    /// normal: the outward unit normal there.
    bool intersect(const Vec3& o, const Vec3& d, double t_min, double t_max, double& t, Vec3& normal) const;
    /// The hit nearest to t_guess (both surfaces crossings considered).
    bool nearest_hit(const Vec3& o, const Vec3& d, double t_guess, double& t, Vec3& normal) const;
    bool contains(const Vec3& p) const;
    /// Vertical half-thickness of the solid above the horizontal point (x, y), or -1 outside
    /// its footprint: b sqrt(1 - (lateral / a)^2).
    double half_thickness_at(double x, double y) const;
    /// The same with the axis() given (no trigonometry: a web's placement asks it millions of times).
    double half_thickness_at(double x, double y, const Vec3& axis) const;
};

inline double EllipticCylinder::half_thickness_at(double x, double y, const Vec3& u) const {
    const double cu = u.x, su = u.y;
    const double px = x - centre.x, py = y - centre.y;
    const double along = cu * px + su * py, across = (-su * px + cu * py) / a;
    if (std::fabs(along) > half_length || std::fabs(across) > 1) return -1;
    return b * std::sqrt(1 - across * across);
}

struct Fibre {
    EllipticCylinder wall;
    EllipticCylinder lumen;  ///< a == 0: no lumen
};

enum class FibreOrientation { Aligned, Spread, Random };

struct FibreWebSpec {
    int64_t per_layer = 100, layers = 1;
    double length_um = 2000, outer_d = 20, lumen_d = 10, flatten = 1;
    FibreOrientation orientation = FibreOrientation::Aligned;
    double mean_deg = 0, spread_deg = 0;  ///< Spread: Gaussian azimuths, standard deviation spread_deg
    std::string material, lumen_material = "air";
};

/// How far above G's axis F's axis must rest so that F clears G: max over the horizontal
/// points under both of the sum of their half-thicknesses; -1 when their footprints miss.
double fibre_contact_height(const EllipticCylinder& F, const EllipticCylinder& G);

/// Places the web's fibre walls layer by layer on z_base (fibre_web.cpp explains the drop);
/// `where` names the component in errors.
std::vector<EllipticCylinder> place_fibre_web(const FibreWebSpec& spec, double tile_x, double tile_y,
                                              double z_base, uint64_t seed, const std::string& where);

/// The Embree geometry of fibres: per fibre its wall (wall medium inside, `outside` outside)
/// and, if it has one, its lumen (lumen medium inside, wall outside).
GeometrySource fibre_geometry(std::vector<Fibre> fibres, int32_t wall, int32_t lumen, int32_t outside);

}  // namespace folio
