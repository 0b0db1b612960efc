#pragma once
// The BRDF of each sampled incidence over its dome, reconstructed from the leaf averages the
// capture stored: continuous across leaf edges, with each leaf's average kept, and smoothed
// where the standard errors say neighbouring leaves differ by noise only.
//
// 1. Noise-aware smoothing (TableLookup::Smooth). A leaf's value becomes a local linear fit over
//    itself and the leaves sharing a corner with it (its ring), weighted by a range kernel
//    measured in standard errors (a bilateral filter, Tomasi & Manduchi 1998, "Bilateral
//    filtering for gray and color images", with the plane fit of local regression):
//      w_M = Op_M exp(-(y_M - y_L)^2 / (2 kappa^2 (s_M^2 + s_L^2))),  kappa = 2,
//      y'_L = the plane a + g . u fitted to the ring's (centre, value) by least squares with
//             weights w_M, evaluated at L's centre,
//    Op the projected solid angle (a leaf's share of the rays), y and s the wavelength means of
//    value and standard error, centres those of the part of each leaf above the horizon. The
//    bandwidth thus follows the refinement (one ring, small where the dome refined on a peak) and
//    the noise: a neighbour several standard errors away -- a mirror spike, the retro peak, a
//    resolved horizon fall-off -- barely counts, and the plane keeps a gradient from shifting
//    the value (the plain mean would raise a leaf at the horizon by its higher neighbours). A
//    leaf no ray reached (value 0, error 1 / (N Op), the resolution of one ray) joins its
//    neighbours where they are as small as that. One scale per wavelength over the leaves the
//    smoothing changed keeps each incidence's albedo; a leaf no neighbour joined keeps its value.
//    The standard error propagates the stored, independent errors through the fit, the range
//    kernel's own dependence on the data included (the delta method, see smooth()): on a Lambert
//    + GGX capture the reported error is 0.93x the spread over 40 independent captures.
// 2. Continuity (TableLookup::Smooth and ::Continuous). Within leaf L with corners v_i,
//      f(w) = (sum_i b_i(w) x_i + c_L b_1 b_2 b_3) / (sum_i b_i(w) u_i),
//    b_i the homogeneous spherical barycentric coordinates (dome_mesh.h), x_i a value per dome
//    vertex shared by every leaf at it, and u the same interpolation of the constant 1 (u_i = 1,
//    or the value a hanging vertex's coarse edge gives it). Numerator and denominator are both
//    continuous across every edge, hanging vertices included, so f is; and f reproduces a
//    constant exactly (sum_i b_i alone exceeds 1 inside a leaf by up to 1/cos of its circumradius:
//    1.2 % on a leaf of depth 2). The bubble b_1 b_2 b_3, zero on the leaf's edges, restores the
//    leaf's average: c_L makes the cosine-weighted mean of f over L (Radon's degree-5 rule on
//    sub-triangles, the horizon's cut integrated exactly) equal to y'_L; where the horizon leaves
//    only a sliver, c_L is held to the range it has on a whole leaf.
//    x_v is the value at v of a plane fitted to the leaves at v (weighted least squares over
//    their centres; exact for linear data), kept between 0 and the largest of them and at most
//    1.5 times the smallest; the limit keeps f >= 0 (the bubble, 60 (y - xbar) at most below the
//    corner mean, stays smaller than the linear part) and a peak's leaf from lifting the corners
//    of its neighbours, so a peak stays in its leaf.
//
// Importance sampling inside a leaf (continuous lookups): the leaf is the central projection of
// the flat triangle through its corners, point p = sum_i beta_i v_i, direction w = p / |p|,
// dw = dA h / |p|^3 (h the plane's distance from the centre). A direction is drawn with area
// density 0.9 (sum_i beta_i s_i + c beta_0 beta_1 beta_2) / (A M) + 0.1 / A, s_i the wavelength
// means of x_i, c that of c_L where positive, M = sbar + c / 60 (the linear part and the bubble's
// Dirichlet(2, 2, 2) drawn as a mixture; the uniform part keeps every direction drawable), so the
// solid-angle density is
//   g(w) = [0.9 (sum_i beta_i s_i + c beta_0 beta_1 beta_2) / M + 0.1] |p|^3 / (A h),
// exact and cheap to evaluate, and close to f itself; the leaf is chosen by its share of the
// reconstruction's energy.
#include <array>
#include <cstdint>
#include <vector>

#include "folio/dome_locator.h"
#include "folio/dome_mesh.h"
#include "folio/gbrdf_format.h"

namespace folio {

/// How a table reconstructs f between the directions its leaves average over.
enum class TableLookup {
    Smooth,      ///< noise-aware smoothing, then continuous (the default)
    Continuous,  ///< continuous over the stored leaf averages
    Facets,      ///< the stored leaf averages, constant over each leaf (what the capture stored)
    Reciprocal,  ///< Smooth, each reflection value blended with its reciprocal (brdf_table.h)
};

class DomeReconstruction {
  public:
    DomeReconstruction() = default;
    /// up[k]: the sheet normal (reflection) or its opposite (transmission) in the dome frame of
    /// incidence k, the side whose projected solid angle the stored values average over;
    /// rays[k]: the rays traced for incidence k.
    DomeReconstruction(const TaggedDome& d, const std::vector<Vec3>& up, const std::vector<uint64_t>& rays,
                       size_t wavelengths, TableLookup lookup);

    TableLookup lookup() const { return m_lookup; }

    /// The leaf holding the dome direction v (the dome's own answer), trying `hint` first.
    int32_t locate(const Vec3& v, int32_t hint = -1) const { return m_locator.locate(v, hint); }
    /// Where inside leaf `leaf` the dome direction v lies: its spherical barycentric coordinates.
    struct Point {
        int32_t leaf = 0;
        std::array<double, 3> b{1, 0, 0};  ///< b_i / sum_j b_j u_j
        double bubble = 0;                 ///< b_1 b_2 b_3 / sum_j b_j u_j
        double norm = 1;                   ///< sum_j b_j u_j
    };
    Point point(int32_t leaf, const Vec3& v) const;

    /// The reconstructed f of incidence k at p, wavelength l (>= 0).
    double value(uint16_t k, const Point& p, size_t l) const;
    /// The same for every wavelength into out[0 .. W).
    void values(uint16_t k, const Point& p, double* out) const;
    /// Its standard error (the errors of the corner values and the leaf, propagated).
    double value_stderr(uint16_t k, const Point& p, size_t l) const;
    /// The average over the leaf (smoothed under TableLookup::Smooth).
    double leaf_value(uint16_t k, int32_t leaf, size_t l) const { return m_value[index(k, leaf) * m_W + l]; }
    /// The leaf's energy for incidence k: the wavelength mean of its value times Op.
    double leaf_energy(uint16_t k, int32_t leaf) const { return m_energy[index(k, leaf)]; }
    /// The leaf's projected solid angle (sr) for incidence k, exact.
    double leaf_projected_solid_angle(uint16_t k, int32_t leaf) const { return m_omega_p[index(k, leaf)]; }

    /// Solid-angle density, integrating to 1 over the leaf, of sample_in_leaf for incidence k.
    double density_in_leaf(uint16_t k, const Point& p, const Vec3& v) const;
    /// A dome direction inside the leaf with density density_in_leaf.
    Vec3 sample_in_leaf(uint16_t k, int32_t leaf, double u1, double u2) const;

  private:
    size_t index(uint16_t k, int32_t leaf) const {
        return static_cast<size_t>(k) * m_leaves + static_cast<size_t>(leaf);
    }
    size_t vertex_index(uint16_t k, int32_t v) const {
        return static_cast<size_t>(k) * m_vertices + static_cast<size_t>(v);
    }
    void smooth();
    void build_vertices();
    /// lambda: the weights of `leaves` (all at vertex v) whose sum with their values estimates f(v).
    void vertex_weights(size_t k, int32_t v, const std::vector<int32_t>& leaves,
                        std::vector<double>& lambda) const;
    void build_bubbles(const std::vector<Vec3>& up);

    TableLookup m_lookup = TableLookup::Facets;
    size_t m_W = 0, m_leaves = 0, m_vertices = 0, m_incidences = 0;
    DomeMesh m_mesh{GeodesicDome(0)};
    std::vector<double> m_solid_angle;          // per leaf
    std::vector<std::array<Vec3, 3>> m_corner;  // per leaf
    std::vector<std::array<Vec3, 3>> m_dual;    // per leaf: b_i = dual_i . v
    DomeLocator m_locator;
    std::vector<Vec3> m_centre;                        // per leaf
    std::vector<Vec3> m_visible_centre;                // (k, leaf): of the part above the horizon
    std::vector<Vec3> m_plane_normal;                  // per leaf: unit normal of the flat triangle
    std::vector<double> m_plane_distance, m_area;      // per leaf: h and A of the flat triangle
    std::vector<double> m_value, m_stderr;             // (k, leaf, l)
    std::vector<double> m_energy, m_omega_p;           // (k, leaf)
    std::vector<double> m_bubble;                      // (k, leaf, l): c_L
    std::vector<double> m_bubble_gain;                 // (k, leaf): Op / m_B (the leaf value's gain)
    std::vector<std::array<double, 3>> m_bubble_drop;  // (k, leaf): m_i / m_B
    std::vector<double> m_vertex;                      // (k, vertex, l)
    std::vector<double> m_unit;                        // per vertex: u
    // What value_stderr propagates under smoothing: the stored errors, the smoothing's rings (the leaves
    // sharing a corner with each leaf, flat: leaf l's at [m_ring_begin[l], m_ring_begin[l + 1])) and their
    // shares per incidence, its albedo scale per (k, l), the corner
    // weights per incidence over each vertex's leaves_at (flat likewise), the hanging vertices.
    std::vector<double> m_raw_stderr;
    std::vector<int32_t> m_ring;
    std::vector<size_t> m_ring_begin;
    std::vector<double> m_share, m_scale;
    std::vector<char> m_smoothed;  // (k, leaf): a neighbour joined it (and m_scale applies)
    std::vector<size_t> m_lambda_begin;
    std::vector<double> m_lambda;
    std::vector<int32_t> m_hanging_of;
    std::vector<std::array<double, 4>> m_sampling;  // (k, leaf): s_i and the bubble's weight
};

}  // namespace folio
