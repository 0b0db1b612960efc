#pragma once
// A table's lookup baked onto a regular grid, for renderers: f and sampling at a few tens of
// nanoseconds where BrdfTable's own lookup (8 warped locations in the adaptive domes, each a
// continuous reconstruction, blended by a cubic across theta) takes several hundred.
//
// What is tabulated. BrdfTable::f(wi, wo) (and f_transmission) at grid nodes in
//   theta_i: knots x = (sin theta + 1 - sqrt(cos theta)) / 2, the table's sampled thetas among
//            the nodes (there the bake is exact in theta, as the table is) and between them
//            enough for intervals of at most 1 / (N_theta - 1) of x's range, up to 89.5 deg
//            (clamped beyond); x ~ theta / 2 near normal incidence, and near grazing
//            1 - sqrt(cos theta) places the nodes closest where Fresnel's terms change fastest;
//   phi_i:   the table's sampled azimuths (one for an isotropic table);
//   the exit: its dome direction v' about the mirror (reflection) or the straight-through
//            direction (transmission), in a frame turned with phi_i:
//              v' = R_y(theta_i) R_z(-phi_i) wo            (reflection: the mirror is the pole)
//              v' = mirror_z(R_y(-theta_i) R_z(-phi_i) wo) (transmission: -wi is the pole),
//            on N_rings rings from the pole to the antipode at angles rho_i (ring_angle) quadratic
//            in i up to 18 deg and linear beyond (at 96 rings: the ring next to the mirror is
//            0.06 deg wide, one 2.3 deg from it 0.75 deg, and 2.1 deg beyond 18 deg, out to the
//            antipode, which grazing light reaches on its own side), and N_azimuths azimuths
//            uniform in the pseudo-angle p of (v'_x, v'_y) (p = y / (|x| + |y|) in the first
//            quadrant, likewise in the others, [0, 4), periodic). Neither needs trigonometry: a
//            lookup takes h = sin(rho / 2) = sqrt((1 - v'_z) / 2) from one square root, its ring
//            from bins of h, p from one division, and interpolates linearly in x, phi, h and p.
// Why these coordinates. At a fixed v' the lookup BrdfTable makes at one sampled azimuth does not
// depend on the query's azimuth (every column sees the query turned onto its own azimuth,
// brdf_table.h), so interpolating linearly in phi between the sampled azimuths is the table's own
// interpolation; the mirror peak sits at the pole for every theta_i, so interpolating across
// theta at a fixed v' keeps it aligned, as the table does. f is multilinear between nodes:
// continuous, exact at the nodes, non-negative.
// Below the sheet (reflection) or above it (transmission) a node takes the value at the horizon
// point closest to it, so that cells cut by the horizon blend values of the sheet's own side.
// Where the grid cannot follow the table -- a cell whose corners differ by more than twice and
// whose bilinear value at one of 4 x 4 points inside it misses the table's there by more than
// the table's value itself and 1 % of the node's Lambertian level E / pi, as across the edge of
// the leaf that holds a smooth sheet's mirror spike -- the lookup is the table's own: a query
// whose cell is marked in any of its node grids is answered by BrdfTable (1 % of the cells of a
// clear slab's table, BakedTable.AnswersSpikesFromTheTable).
//
// Sampling. Each node grid (a sampled azimuth j at a node theta_n) has a cell distribution over
// the (ring, azimuth) cells, an alias table (Walker 1977, "An efficient method for generating discrete
// random variables with general distributions"; Vose 1991) of
//   q_c = 0.9 E_c / E + 0.1 Omega_c / (4 pi),   E_c = fbar_c cos+_c Omega_c,  E = sum_c E_c,
// fbar_c the wavelength mean of the cell's corner values, cos+ the mean of its corners' cosines
// to the sheet's normal at theta_n (clamped at 0), Omega_c its solid angle; the uniform share
// keeps every direction drawable. A query mixes its (up to four) node grids g with probabilities
// P_g ~ w_g E_g (w_g the multilinear weights), draws a cell from g, and inside it z = cos rho
// uniformly (uniform in solid angle across the ring) and p uniformly, so the density is
//   pdf(wo) = sum_g P_g q_{g,c(v')} / (dz_c dp_c) * dp/dalpha,   dp/dalpha = 1 / (|a_x| + |a_y|)^2
// ((a_x, a_y) the unit azimuth of v'), exact and cheap: every grid shares the cell of v'.
// Draws that land on the wrong side of the sheet are failures, so the density integrates to at
// most 1. Transmission is chosen with P_T = sum_g w_g E^T_g / sum_g w_g (E^R_g + E^T_g).
//
// The bake's error is measured against the closed forms (BakedTable.IsAsCloseToTheTruthAsTheTable;
// ValidationTable.BakedLookupMatchesTheClosedForm, QuickCaptureAtRandomPairs and
// InPlaneSliceHasNoStepsBeyondTheClosedForms; folio_table_accuracy) and its cost against GGX
// (folio_table_bench, BM_BakedF), docs/table-format.md.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "folio/brdf_table.h"

namespace folio {

/// The lookup a renderer bakes: the reciprocal one (brdf_table.h), the closer to the truth, whose
/// second lookup costs only at the bake. Of an anisotropic table the bake keeps less of what the
/// blend gains: its swapped lookup f(wo, wi) reads wo's azimuth, which at a fixed exit in the
/// frame turned with phi_i does not follow the bake's linear weights between the sampled
/// azimuths (Lambert + GGX, 6 thetas x 4 azimuths: the reciprocal lookup 28.2 % RMS against the
/// analytic BRDF, its bake 31.0 %, the smooth lookup's bake 31.1 %; BakedTable.BakesTheReciprocalLookup).
constexpr TableLookup kBakedLookup = TableLookup::Reciprocal;

/// The grid a BakedTable tabulates on.
struct BakeResolution {
    int thetas = 32;     ///< nodes in theta_i at the finest spacing (plus the sampled thetas), >= 2
    int rings = 96;      ///< nodes from the pole to the antipode (BakedTable::ring_angle), >= 3
    int azimuths = 128;  ///< nodes in the pseudo-angle p, >= 8, periodic
};

class BakedTable {
  public:
    /// Bakes `table` (and its back side) with `threads` threads (0: the hardware's).
    explicit BakedTable(std::shared_ptr<const BrdfTable> table, BakeResolution resolution = {},
                        int threads = 0);

    const BrdfTable& table() const { return *m_table; }
    int wavelength_count() const { return m_W; }
    const BakeResolution& resolution() const { return m_res; }

    /// Reflection f(wi, wo) (1/sr; 0 unless both lie above the sheet).
    Spectrum f(const Vec3& wi, const Vec3& wo) const;
    /// Transmission f(wi, wo) for wo below the sheet; 0 without a transmission dome.
    Spectrum f_transmission(const Vec3& wi, const Vec3& wo) const;
    /// T / (R + T) at the incidence wi, as sampling uses it.
    double transmitted_share(const Vec3& wi) const;
    /// f and the density of sample_scatter at an exit on either side.
    BsdfEval scatter_eval(const Vec3& wi, const Vec3& wo) const;
    /// Draws an exit on either side (transmission with probability transmitted_share(wi)).
    std::optional<ExitSample> sample_scatter(const Vec3& wi, double uc, double u1, double u2,
                                             bool* transmitted = nullptr) const;

    /// The sheet's whole BSDF (1/sr, no cosine) in the front's frame, as BrdfTable::bsdf: front
    /// reflection and transmission for wi above, the back's for wi below (0 without a back).
    Spectrum bsdf(const Vec3& wi, const Vec3& wo) const;
    /// The back side's bake (light from below, in the frame of the sheet turned over), or null.
    const BakedTable* back() const { return m_back.get(); }
    /// The angle (rad) from the pole of ring node i of `rings`: quadratic in i near the pole,
    /// linear beyond (baked_table.h).
    static double ring_angle(int i, int rings);
    /// Bytes the grids take (values, cell distributions), this side and the back.
    size_t bytes() const;
    /// The share of this side's grid cells (reflection and transmission) answered by the table.
    double table_share() const;
    /// Seconds the bake took, this side and the back.
    double bake_seconds() const { return m_seconds; }

  private:
    BakedTable(const BrdfTable* table, BakeResolution resolution, int threads);
    void bake(int threads);

    /// Where a query (wi, wo) falls: its node grids and weights, and its cell and position in it.
    struct Lookup {
        int grids = 0;
        size_t grid[4] = {0, 0, 0, 0};  // node grid index: column * thetas + theta node
        double weight[4] = {0, 0, 0, 0};
        Vec3 v;           // the exit's dome direction v'
        size_t ring = 0;  // cell (ring, azimuth) and the position (a, b) in [0, 1]^2 within it
        size_t azimuth = 0;
        double a = 0, b = 0;
    };
    /// The incidence's frame: cos and sin of theta_i and of phi_i (phi_i 0 at normal incidence
    /// for a query; a node grid at theta 0 keeps its column's azimuth).
    struct Frame {
        double c = 1, s = 0, cp = 1, sp = 0;
    };
    static Frame frame_of(const Vec3& wi);
    /// v' of the exit wo in the frame and part (0 reflection, 1 transmission), and back.
    static Vec3 dome_direction(const Frame& f, const Vec3& wo, int part);
    static Vec3 sheet_direction(const Frame& f, const Vec3& v, int part);
    /// The node grids of the incidence wi (frame f) and their weights.
    void incidence(const Vec3& wi, const Frame& f, Lookup& l) const;
    /// The azimuth (rad, [0, 2 pi]) of the pseudo-angle p.
    double azimuth_of_pseudo_angle(double p) const;
    /// The cell of v' and the position within it.
    void locate(Lookup& l) const;
    /// The interpolated value of part at the lookup, into out (W wavelengths); false where a
    /// node grid of the lookup cannot follow the table in its cell.
    bool value(const Lookup& l, int part, Spectrum& out) const;
    /// f of part at (wi, wo): the grid's, or the table's own where the grid cannot follow it.
    void part_value(const Vec3& wi, const Vec3& wo, const Lookup& l, int part, Spectrum& out) const;
    /// sum_g P_g q_{g, c} / (dz dp) dp/dalpha of part at the lookup (energies mix the grids).
    double density(const Lookup& l, int part) const;
    /// sum_g w_g E_g of part.
    double mixture_energy(const Lookup& l, int part) const;
    /// f and density of part at the exit wo, for the incidence wi already in l (frame, grids).
    BsdfEval eval_at(const Vec3& wi, const Frame& frame, Lookup l, const Vec3& wo, int part) const;
    /// f of part at (wi, wo), both on their sides.
    Spectrum part_f(const Vec3& wi, const Vec3& wo, int part) const;
    /// T / (R + T) of the incidence in l.
    double share_of(const Lookup& l) const;
    /// Draws an exit of part for the incidence in l.
    std::optional<ExitSample> sample_part(const Vec3& wi, const Frame& frame, const Lookup& l, int part,
                                          double uc, double u1, double u2) const;

    size_t node(size_t grid, size_t ring, size_t azimuth) const {
        return ((grid * static_cast<size_t>(m_res.rings) + ring) * static_cast<size_t>(m_res.azimuths) +
                azimuth) *
               static_cast<size_t>(m_W);
    }
    size_t cell_count() const {
        return static_cast<size_t>(m_res.rings - 1) * static_cast<size_t>(m_res.azimuths);
    }

    std::shared_ptr<const BrdfTable> m_owner;  // holds m_table when this is the front
    const BrdfTable* m_table = nullptr;
    BakeResolution m_res;
    int m_W = 0;
    size_t m_grid_stride = 0;  // floats per node grid
    bool m_isotropic = true, m_transmits = false;
    std::vector<double> m_phis;               // the sampled azimuths (radians), sorted
    std::vector<double> m_node_theta;         // the theta nodes (radians)
    std::vector<double> m_node_knot;          // their knots (baked_table.cpp, theta_knot)
    std::vector<uint16_t> m_knot_bin;         // per bin of the knot range: the node interval it starts in
    std::vector<double> m_knot_inverse_span;  // per theta interval: 1 / its width in the knot
    double m_knot_scale = 1;                  // bins per unit knot
    std::vector<double> m_phi_ext;            // phi_{P-1} - 2 pi, the sampled azimuths, phi_0 + 2 pi
    std::vector<double> m_phi_inverse_span;   // per interval of m_phi_ext: 1 / its width
    std::vector<uint16_t> m_phi_bin;          // per bin of [0, 2 pi): the interval it starts in
    double m_phi_scale = 1;                   // bins per radian
    std::vector<double> m_azimuth_of_bin;     // the azimuth at each bin edge of the pseudo-angle
    std::vector<double> m_ring_z;             // per ring node: z = cos rho_i
    std::vector<double> m_ring_h;             // per ring node: h = sin(rho_i / 2)
    std::vector<double> m_ring_inverse_span;  // per ring: 1 / (h_{i+1} - h_i)
    std::vector<uint16_t> m_ring_bin;         // per bin of h in [0, 1]: the ring it starts in
    std::vector<double> m_ring_sin;           // per ring node: sqrt(1 - z^2)
    std::vector<double> m_azimuth_x, m_azimuth_y;  // per azimuth node: its unit direction
    /// Per part: values (grid, ring, azimuth, wavelength), per grid its energy E_g, per grid and
    /// cell q_c / (dz dp) (the density in (z, p)) and its alias table.
    struct Part {
        std::vector<float> value;
        size_t marked = 0;  // cells the grid cannot follow (the sign of their first corner)
        std::vector<double> energy;
        std::vector<float> density;
        std::vector<float> alias_probability;
        std::vector<uint32_t> alias;
    };
    Part m_part[2];
    std::unique_ptr<const BakedTable> m_back;
    double m_seconds = 0;
};

}  // namespace folio
