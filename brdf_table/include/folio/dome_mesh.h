#pragma once
// The vertices of a dome's leaves, shared by the leaves that meet there, and the vertices that
// hang: a vertex inside an edge of a leaf whose neighbour across that edge is split finer (a
// T-junction of the adaptive refinement). A reconstruction that is continuous over the dome
// keeps one value per vertex, and at a hanging vertex the value its coarse edge dictates.
//
// Interpolation inside a leaf uses homogeneous spherical barycentric coordinates (Alfeld,
// Neamtu & Schumaker 1996, "Bernstein-Bezier polynomials on spheres and sphere-like surfaces"):
//   b_i(w) = det(w, v_j, v_k) / det(v_i, v_j, v_k),   (i, j, k) cyclic,
// linear in w, so on the edge (a, b) at arc angle t from a they are the slerp weights
// sin(g - t) / sin(g) and sin(t) / sin(g), g the edge's arc. The value that continues an edge
// exactly into its two halves, at the arc midpoint m = (a + b) / |a + b|, is therefore
//   f(m) = (f_a + f_b) sin(g / 2) / sin(g) = (f_a + f_b) / |a + b|
// (slerp weights at t = g / 2, and |a + b| = 2 cos(g / 2)); with the halves' own slerp weights
// the two sides then agree at every point of the edge, not only at its ends and middle.
#include <array>
#include <cstdint>
#include <vector>

#include "folio/geodesic_dome.h"

namespace folio {

/// b_i(w) of the spherical triangle v (unit corners, counter-clockwise seen from outside).
std::array<double, 3> spherical_barycentric(const Vec3& w, const std::array<Vec3, 3>& v);

class DomeMesh {
  public:
    explicit DomeMesh(const GeodesicDome& dome);

    int32_t vertex_count() const { return static_cast<int32_t>(m_vertices.size()); }
    const Vec3& vertex(int32_t i) const { return m_vertices[static_cast<size_t>(i)]; }
    /// The vertex ids of leaf l's corners, in the order of the leaf's v.
    const std::array<int32_t, 3>& corners(int32_t leaf) const { return m_corners[static_cast<size_t>(leaf)]; }

    /// A vertex at the arc midpoint of the coarse edge (a, b) of some leaf.
    struct Hanging {
        int32_t vertex, a, b;
    };
    /// Every hanging vertex, ordered so that a and b of each are free vertices or hanging ones
    /// listed before it (coarse edges first).
    const std::vector<Hanging>& hanging() const { return m_hanging; }
    bool is_hanging(int32_t vertex) const { return m_is_hanging[static_cast<size_t>(vertex)]; }

    /// The leaves with `vertex` as a corner.
    const std::vector<int32_t>& leaves_at(int32_t vertex) const {
        return m_leaves_at[static_cast<size_t>(vertex)];
    }

    /// Fills in the values of the hanging vertices from their coarse edges (values[a], values[b]),
    /// `stride` numbers per vertex, so that interpolation is continuous across every edge.
    void constrain_hanging(std::vector<double>& values, size_t stride) const;

  private:
    std::vector<Vec3> m_vertices;
    std::vector<std::array<int32_t, 3>> m_corners;
    std::vector<Hanging> m_hanging;
    std::vector<bool> m_is_hanging;
    std::vector<std::vector<int32_t>> m_leaves_at;
};

}  // namespace folio
