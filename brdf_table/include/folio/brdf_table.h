#pragma once
// Lookup and importance sampling of a .gbrdf table (docs/table-format.md).
//
// f(wi, wo) interpolates the sampled incidences around wi: across theta by monotone piecewise
// cubic Hermite interpolation (Fritsch & Carlson 1980, "Monotone piecewise cubic
// interpolation") in u = 1 - sqrt(cos theta_i) (below) through the sampled thetas of each
// bracketing phi, then linearly across phi (periodic, no seam at 0/360); exact at sampled
// incidences and continuous in wi. Each sampled incidence's dome is its reconstruction
// (dome_reconstruction.h: continuous, noise-aware).
//
// Where each sampled incidence k looks wo up. The mirror peak must stay aligned (the reason for
// the specular-aligned frame M, frame.h) while what is fixed to the surface -- diffuse light, the
// horizon fall-off -- must stay fixed to the surface. Turning every neighbour's dome rigidly into
// the query's frame (v = M_q wo) aligns the mirror but turns the horizon by theta_q - theta_k:
// up to half the incidence spacing, where the diffuse light falls fastest (a clear slab came out
// 13-28 % low beyond 60 deg between incidences 30 deg apart). So, in the query's frame, with rho
// the angle from the pole (the mirror) and alpha the azimuth about it:
//   rho_k = rho                                                  (rho <= c: the mirror cone)
//   rho_k = c + (rho - c) (D_k(alpha) - c) / (D_q(alpha) - c)    (beyond),
// D(alpha) the distance from the pole to the sheet's horizon along alpha (tan D = -n_z /
// (n_x cos alpha + n_y sin alpha), n the frame's normal), c = min(15 deg, half of either D): the
// cone about the mirror turns rigidly with it and the query's horizon lands on k's, continuously
// in between; the identity at a sampled theta. Across phi, each column is looked up with the
// query turned about the normal onto its azimuth (a turn of the frame about the pole by
// phi_k - phi_q), so that every neighbour sees the query's plane of incidence as its own, and
// its horizon where it has it, instead of the sheet's axes held still. The transmission dome is
// warped the same way about the straight-through direction.
//
// Why cubic: near grazing a sheet's BRDF changes with theta_i mostly through Fresnel terms,
// which are strongly convex there. A clear slab's diffuse share 1 - R(theta_i) is 0.911 at 60 deg
// and 0.612 at 80 deg; the linear blend gives 0.762 at 70 deg against the true 0.829 (-8 %).
// Fritsch-Carlson slopes keep the interpolant between its two bracketing values wherever the
// data are monotone and flat at their local extrema, so it overshoots nowhere and never turns
// negative.
// Why 1 - sqrt(cos theta): the cubic is taken in u = 1 - sqrt(cos theta_i), not in theta_i. Fresnel's
// R and 1 - R (n 1.5), cos theta and a constant plus R are all nearly cubic in u: sampled at
// 0/30/60/80 deg, the monotone cubic in theta misses 1 - R by up to 4.5 % (at 70-75 deg) and R by
// 15.6 %, in u by 0.9 % and 5.5 %; at 0/15/.../75 deg by 1.3 % and 6.2 % in theta, 0.3 % and 1.5 %
// in u. (1 - cos^p theta with p = 0.25 is as good on some grids and worse on others, -ln cos theta
// worse on most.) u is even in theta through normal incidence, ~theta^2 / 4, so the pole needs no
// zero-slope condition, and the interpolation stays exact at the sampled thetas. The linear
// (bilinear, in u and phi) weights of neighbours() remain what sampling mixes; f_stderr
// propagates the errors of the nodes the cubic uses, through its own derivatives.
//
// The table is indexed by the light's incidence and samples exits, as the capture made it:
// sample_exit(wi) picks neighbour k with probability P_k ~ w_k E_k (E_k the table's albedo of
// k, averaged over wavelengths), a leaf by its share of E_k, a direction inside the leaf by the
// reconstruction's own density g_kL (dome_reconstruction.h), and maps it back through the warp
// and M_q^-1. The density is the exact mixture
//   exit_pdf(wi, wo) = sum_k P_k (E_kL / E_k) g_kL(v_k) |d omega_k / d omega|,
// v_k the lookup of k and L its leaf, the warp's Jacobian stretch sin(rho_k) / sin(rho);
// directions that land below the sheet are returned as failures, so it integrates to <= 1.
//
// TableLookup::Reciprocal: Helmholtz reciprocity, f(wi, wo) = f(wo, wi) for a passive sheet under
// unpolarised light, gives every reflection value a second estimate from the same table: the
// lookup with the directions swapped, which reads other sampled incidences and other facets. The
// two err most in different places -- the direct one where wo is grazing (one facet spans the
// horizon fall-off, reconstructed piecewise linearly) or wi lies between sampled incidences, the
// reciprocal one where wi is grazing or wo lies between them -- so each is weighted by the cosine
// of its own exit. The reciprocal's share is scaled by how far its incidence wo lies inside the
// sampled thetas, s_o: 1 inside, falling linearly to 0 over the outer quarter of the last bracket
// (and the outer half of the first, when it does not start at normal incidence), 0 beyond, where
// a lookup only repeats the nearest sampled theta (up to 56 % off at 85 deg for a slab sampled to
// 80 deg). The direct one's share likewise by s_i, 1 up to the last sampled theta (where it is
// exact in theta) and 0 half-way from there to the horizon, what it takes away going to the
// reciprocal as far as s_o lets:
//   f = a f(wi, wo) + b f(wo, wi),  A = cos theta_o / (cos theta_i + cos theta_o),
//   b = s_o (1 - A s_i),  a = 1 - b.
// On a clear slab captured at 0/30/60/80 deg this takes the RMS error at random pairs below 80 deg
// from 4.2 % to 2.7 % at 30 000 rays per incidence, on Lambert + GGX captures from 10.0 % to 6.6 %
// (10 incidences, 30 000 rays) and from 3.5 % to 2.6 % (300 000; with the gains below) (folio_table_accuracy;
// a quarter rather than half the last bracket for the ramp was the better of the two on both; a twentieth
// lowers the slab's 3.4 % of the cubic in theta to 3.1 % but makes a 5.5 % step in the in-plane slice,
// against 3.2 %). The standard error is the blend's, the two lookups independent unless they read a common
// (incidence, leaf), as near the retro direction wo = wi, where they are taken as one (over 40
// seeds the spread is 1.11x the reported error). Sampling still draws from the direct
// reconstruction (sample_exit returns the blended f with the direct density), and each lookup
// costs two. Tables of s or p light are looked up directly: the reciprocal of a polarised
// channel is another channel.
// The blend moves energy between exits: the swapped lookup's values at incidences between the
// sampled ones carry that interpolation's error, which does not average out over the exits (on
// the demo's paper the albedo at normal incidence came out 2.6 % above the stored one). So the
// blend is scaled symmetrically, f = h(wi) h(wo) (a f(wi, wo) + b f(wo, wi)), h interpolated
// across incidences as f is (the query's neighbour weights) from one h_k per sampled incidence
// and wavelength; the product keeps the blend exactly reciprocal, and the h_k solve
//   h_k sum_s h(wo_s) F_R(s) = sum_s F_D(s),  F = f cos / pdf,
// over 4096 exits s drawn from incidence k's direct reconstruction -- both integrals from the
// same exits, so their ratio's noise largely cancels (f_R / f_D is near 1) -- by the symmetric
// fixed point h_k <- h_k sqrt(target / integral) (Sinkhorn's balancing, 1964), 30 rounds. Each
// sampled incidence then keeps the direct lookup's albedo, which is the stored one (the bubble
// keeps every leaf's average): within 0.1 % on the demo's paper, where the blend alone was 2.6 %
// above it at normal incidence. Solving them takes 0.2 s for that table (8 wavelengths, both
// sides, 7 incidences).
//
// TableBsdf (table_bsdf.h) presents a table in the convention of bsdf.h.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "folio/bsdf.h"
#include "folio/dome_reconstruction.h"
#include "folio/frame.h"
#include "folio/gbrdf_format.h"

namespace folio {

/// An exit direction drawn for a fixed incidence.
struct ExitSample {
    Spectrum f;      ///< f(wi, wo) per wavelength (1/sr)
    Vec3 wo;         ///< the drawn exit
    double pdf = 0;  ///< solid-angle density of wo given wi, > 0
};

class BrdfTable {
  public:
    explicit BrdfTable(TableData data, const std::string& where = "table",
                       TableLookup lookup = TableLookup::Smooth);
    static BrdfTable load(const std::string& path, TableLookup lookup = TableLookup::Smooth);

    const TableData& data() const { return m_data; }
    TableLookup lookup() const { return m_reflection.lookup(); }
    /// The reconstruction of each sampled incidence over the reflection dome.
    const DomeReconstruction& reflection() const { return m_reflection; }
    int wavelength_count() const { return static_cast<int>(m_data.wavelength_count()); }

    /// f(wi, wo) for light from wi: the blend of wi's neighbouring incidences (and, under
    /// TableLookup::Reciprocal, of wo's).
    Spectrum f(const Vec3& wi, const Vec3& wo) const;
    /// Draws an exit wo for the incidence wi with density exit_pdf(wi, wo).
    std::optional<ExitSample> sample_exit(const Vec3& wi, double uc, double u1, double u2) const;
    double exit_pdf(const Vec3& wi, const Vec3& wo) const;
    /// f(wi, wo) and exit_pdf(wi, wo) from one lookup of wi's neighbours and one location of wo.
    BsdfEval f_and_exit_pdf(const Vec3& wi, const Vec3& wo) const;

    /// f of one sampled incidence k in its own frame, no blending: what the capture stored for
    /// the exit wo (at theta_i = 0 this tells the azimuths apart, e.g. for s light on an
    /// anisotropic sheet, which f, blind to polarisation, does not).
    Spectrum f_at_incidence(uint16_t k, const Vec3& wo, Spectrum* stderr_out = nullptr) const;

    /// Standard error of f per wavelength (the same blend of the neighbours' errors, in
    /// quadrature; a leaf no ray of a neighbour reached counts with the resolution of one ray).
    Spectrum f_stderr(const Vec3& wi, const Vec3& wo) const;
    /// Transmission (BTDF, 1/sr, no cosine) for wo below the sheet; 0 without a transmission dome.
    Spectrum f_transmission(const Vec3& wi, const Vec3& wo) const;
    /// Its standard error per wavelength (as f_stderr).
    Spectrum f_transmission_stderr(const Vec3& wi, const Vec3& wo) const;
    /// The share of what leaves that is transmitted, T / (R + T), at the incidence wi (the
    /// neighbours' table energies, blended as sampling blends them); 0 without transmission.
    double transmitted_share(const Vec3& wi) const;
    /// The reciprocal lookup's gain h(w) at wavelength index l (1 under the other lookups): f is
    /// h(wi) h(wo) times the blend (above).
    double reciprocal_gain(const Vec3& w, int l) const;
    /// Reflection and transmission as one: f and the density of sample_scatter at an exit wo on
    /// either side (reflection's pdf times 1 - P_T, transmission's times P_T), one lookup.
    BsdfEval scatter_eval(const Vec3& wi, const Vec3& wo) const;
    /// Draws an exit on either side: transmission with probability P_T = transmitted_share(wi).
    std::optional<ExitSample> sample_scatter(const Vec3& wi, double uc, double u1, double u2,
                                             bool* transmitted = nullptr) const;

    /// A two-sided table's back (light arriving from below), a table in the frame of the sheet
    /// turned over (conventions.h, flip_side); null for a one-sided table.
    const BrdfTable* back() const { return m_back.get(); }
    /// The sheet's whole BSDF (1/sr, no cosine) in the front's frame, any wi and wo: front
    /// reflection (both above), front transmission (wi above, wo below), and the back's
    /// reflection and transmission for wi below -- 0 there for a one-sided table.
    Spectrum bsdf(const Vec3& wi, const Vec3& wo) const;
    /// Its standard error per wavelength.
    Spectrum bsdf_stderr(const Vec3& wi, const Vec3& wo) const;

    struct Neighbour {
        uint16_t incidence = 0;
        double weight = 0;
    };
    /// The (up to) four incidences blended for wi and their weights; returns how many.
    int neighbours(const Vec3& wi, Neighbour out[4]) const;

    /// The reflection-dome direction in which f(wi, wo) is looked up (M_q wo), and its leaf.
    Vec3 dome_direction(const Vec3& wi, const Vec3& wo) const { return to_frame(query(wi), wo); }
    /// The inverse: the sheet direction wo whose dome direction for wi is v.
    Vec3 sheet_direction(const Vec3& wi, const Vec3& v) const { return from_frame(query(wi), v); }
    /// The sheet normal in the dome frame of the query wi (the horizon of wo is n . v = 0).
    Vec3 dome_normal(const Vec3& wi) const { return query(wi).frame.normal(); }

    /// Integral of f cos over the hemisphere for a sampled incidence, from the table itself.
    double table_albedo(uint16_t incidence, int wavelength) const;
    /// Projected solid angle (sr) of a reflection leaf in the frame of an incidence.
    double projected_solid_angle(uint16_t incidence, int32_t leaf) const;

  private:
    struct Query {
        SpecularFrame frame;  // M_q
        double rot_cos = 1,
               rot_sin = 0;  // isotropic tables: turn the query's azimuth onto the stored one
        Neighbour n[4];      // the bilinear neighbours and weights (sampling, errors)
        int count = 0;
        // The theta bracket [i0, i1] (i0 == i1 at a sampled or clamped theta), the query's
        // position t in it, and the phi bracket with its weights.
        size_t i0 = 0, i1 = 0;
        double t = 0;
        size_t j[2] = {0, 0};
        double wphi[2] = {1, 0};
        double theta = 0;  // the query's theta (radians, clamped to [0, pi / 2])
        Vec3 normal;       // the sheet normal in the query's frame
        double turn_cos[2] = {1, 1}, turn_sin[2] = {0, 0};  // per phi column: the turn onto it
    };
    Query query(const Vec3& wi) const;
    /// Where the sampled incidences the interpolation uses look wo up: per phi column and slot
    /// (0 before the theta bracket, 1 and 2 its ends, 3 after it) the dome direction warped to
    /// that incidence, its point and (when asked for: sampling densities) the warp's Jacobian
    /// d omega_k / d omega.
    struct SlotPoints {
        DomeReconstruction::Point p[2][4];
        Vec3 v[2][4];
        double jacobian[2][4] = {{1, 1, 1, 1}, {1, 1, 1, 1}};
    };
    SlotPoints slot_points(const Query& q, const Vec3& wo, bool jacobians = false) const;
    /// The same for the frame direction v of reconstruction r whose frame has the given normal;
    /// flip: a transmission frame (its lobe at the south pole).
    SlotPoints slot_points(const Query& q, const Vec3& v, const Vec3& normal, bool flip,
                           const DomeReconstruction& r, bool jacobians) const;
    /// The phi column (0 or 1) and theta slot (1 or 2) of a bilinear neighbour.
    void slot_of(const Query& q, uint16_t incidence, int& column, int& slot) const;
    /// What the warp of one dome direction v shares between the sampled thetas: its distance
    /// rho from the pole, its azimuth (ca, sa), the cosine c of that azimuth to the normal's
    /// and the distance d_q from the pole to the query's horizon along it.
    struct WarpFrom {
        Vec3 v;
        double rho = 0, sin_rho = 0, ca = 1, sa = 0, c = 0, d_q = 0;
    };
    WarpFrom warp_from(const Vec3& normal, const Vec3& v) const;
    /// The dome direction of the query as looked up at the sampled theta m_thetas[theta_index]
    /// (or, inverse, back), and d omega_k / d omega.
    Vec3 warp(const Query& q, const WarpFrom& w, size_t theta_index, double* jacobian,
              bool inverse = false) const;
    /// The transmission frame of the query wi (its straight-through direction the south pole)
    /// and that frame's normal.
    struct TransmissionFrame {
        SpecularFrame frame;
        Vec3 normal;
        Vec3 to_sheet(const Vec3& v, const Query& q, bool isotropic) const;
    };
    TransmissionFrame transmission_frame(const Query& q, const Vec3& wi) const;
    /// The transmission dome's slot points of the exit wo (below the sheet).
    SlotPoints transmission_points(const Query& q, const Vec3& wi, const Vec3& wo,
                                   bool jacobians = false) const;
    /// f and the mixture density of part 0 (reflection) or 1 (transmission) at the exit wo.
    BsdfEval eval_part(const Query& q, const Vec3& wi, const Vec3& wo, int part) const;
    /// T / (R + T) of the query's neighbours (0 without transmission).
    double share_of(const Query& q) const;
    /// Draws an exit of part 0 (reflection) or 1 (transmission).
    std::optional<ExitSample> sample_part(const Query& q, const Vec3& wi, int part, double uc, double u1,
                                          double u2) const;
    /// The standard error of the interpolated value at the points p of reconstruction r.
    Spectrum stderr_at(const Query& q, const DomeReconstruction& r, const SlotPoints& p) const;
    /// The reflection value at the query q's points `at` for the pair (wi, wo), into out (zero):
    /// the interpolation, blended with the reciprocal pair's under TableLookup::Reciprocal.
    void reflection_value(const Query& q, const Vec3& wi, const Vec3& wo, const SlotPoints& at,
                          Spectrum& out) const;
    /// The weights a (of the pair wi, wo) and b (of the reciprocal wo, wi) of that blend.
    void reciprocal_weights(const Vec3& wi, const Vec3& wo, double& a, double& b) const;
    /// Whether two lookups read a common (incidence, leaf) of the reflection dome.
    bool share_a_leaf(const Query& q, const SlotPoints& p, const Query& r, const SlotPoints& s) const;
    /// Adds the interpolated value at the points p of reconstruction r (reflection or
    /// transmission) into out.
    void interpolate(const Query& q, const DomeReconstruction& r, const SlotPoints& p, Spectrum& out) const;
    /// sum_k w_k E_k of part 0 (reflection) or 1 (transmission): the normalisation of its
    /// sampling mixture (0 when nothing was captured).
    double mixture_total(const Query& q, int part) const;
    /// The mixture density of a part at the slot points p; total = sum_k w_k E_k.
    double density(const Query& q, const SlotPoints& p, double total, int part) const;
    Vec3 to_frame(const Query& q, const Vec3& wo) const;
    Vec3 from_frame(const Query& q, const Vec3& v) const;

    TableData m_data;
    std::vector<double> m_thetas, m_phis;            // distinct sampled values (radians), sorted
    std::vector<double> m_theta_sin, m_theta_cos;    // of m_thetas
    std::vector<double> m_theta_knot;                // theta_knot of m_thetas: where the cubic interpolates
    std::vector<double> m_phi_sin, m_phi_cos;        // of m_phis
    double m_phi0_cos = 1, m_phi0_sin = 0;           // the stored azimuth of an isotropic table
    std::vector<int32_t> m_grid;                     // incidence index of (theta i, phi j): i * phis + j
    std::vector<size_t> m_theta_index, m_phi_index;  // per incidence: its i and j
    std::vector<SpecularFrame> m_frames;             // reflection frame per incidence
    DomeReconstruction m_reflection, m_transmission;
    /// What sampling one dome needs, per incidence: the sum of its leaf energies, its lit
    /// leaves in order and their cumulative energies.
    struct Sampling {
        Sampling() = default;
        Sampling(const DomeReconstruction& r, size_t incidences, int32_t leaf_count);
        std::vector<double> energy;
        std::vector<std::vector<int32_t>> leaves;
        std::vector<std::vector<double>> cdf;
    };
    Sampling m_sampling[2];                   // reflection, transmission
    std::shared_ptr<const BrdfTable> m_back;  // the back side, or null
    bool m_reciprocal = false;                // TableLookup::Reciprocal on an unpolarised table
    double m_recip_lo = 0, m_recip_lo_in = 0, m_recip_hi_in = 0, m_recip_hi = 0;  // its ramps (radians)
    std::vector<double> m_recip_gain;  // (incidence, wavelength): h_k, the blend's symmetric gain
    void build_reciprocal_gains();
    /// h at wavelength index l of the neighbours n[0, count): their gains, blended.
    double gain_at(const Neighbour* n, int count, size_t l) const;
    /// out *= h(q) h(r) per wavelength.
    void apply_reciprocal_gains(const Query& q, const Query& r, Spectrum& out) const;
};

}  // namespace folio
