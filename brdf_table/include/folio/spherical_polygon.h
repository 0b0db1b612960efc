#pragma once
// Spherical polygons: clipping to a hemisphere, exact projected solid angle, uniform sampling
// of spherical triangles.
#include <vector>

#include "folio/vec3.h"

namespace folio {

/// Clips the spherical polygon (unit vertices, counter-clockwise seen from outside, edges great
/// arcs shorter than pi) to the hemisphere n.w >= 0. The horizon is a great circle, so the
/// result is again a spherical polygon (possibly empty).
std::vector<Vec3> clip_to_hemisphere(const std::vector<Vec3>& polygon, const Vec3& n);

/// Projected solid angle  integral of (n.w) dw  over a spherical polygon lying in n.w >= 0,
/// by Lambert's formula: (1/2) sum over edges of Theta_e (n . u_e), Theta_e the arc's angle and
/// u_e = normalize(v_i x v_i+1) (Arvo 1995, "Applications of irradiance tensors").
double projected_solid_angle(const std::vector<Vec3>& polygon, const Vec3& n);

/// The cosine-weighted solid angle of the spherical triangle (a, b, c) within the hemisphere
/// around n: clip, then Lambert's formula. Exact for triangles straddling the horizon.
double projected_solid_angle_above(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n);

/// A uniformly distributed direction in the spherical triangle (a, b, c) of solid angle `area`
/// from two uniform numbers (Arvo 1995, "Stratified sampling of spherical triangles").
Vec3 sample_spherical_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double area, double u1,
                               double u2);

}  // namespace folio
