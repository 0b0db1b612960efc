#pragma once
// Lookup and importance sampling of a .gbrdf table (docs/table-format.md).
//
// f(wi, wo) interpolates the sampled incidences around wi: across theta by monotone piecewise
// cubic Hermite interpolation (Fritsch & Carlson 1980, "Monotone piecewise cubic
// interpolation") through the sampled thetas of each bracketing phi, then linearly across phi
// (periodic, no seam at 0/360); exact at sampled incidences and continuous in wi. Each
// incidence is looked up in the leaf holding M_q(wo), M_q the specular-aligned frame of the
// query's own incidence (frame.h), so specular peaks line up instead of smearing.
//
// Why cubic in theta: near grazing a sheet's BRDF changes with theta_i mostly through Fresnel
// terms, which are strongly convex there. A clear slab's diffuse share 1 - R(theta_i) is 0.911
// at 60 deg and 0.612 at 80 deg; the linear blend gives 0.762 at 70 deg against the true 0.825
// (-7.7 %), the monotone cubic -2.5 %. Fritsch-Carlson slopes keep the interpolant between its
// two bracketing values wherever the data are monotone and flat at their local extrema, so it
// overshoots nowhere and never turns negative. The linear (bilinear) weights of neighbours()
// remain what sampling mixes; f_stderr propagates the errors of the nodes the cubic uses, through
// its own derivatives.
//
// The table is indexed by the light's incidence and samples exits, as the capture made it:
// sample_exit(wi) picks neighbour k with probability P_k ~ w_k E_k (E_k the table's albedo of
// k, averaged over wavelengths), a leaf by its share of E_k, and a direction uniformly inside
// the leaf's spherical triangle, mapped back by M_q^-1. The density is the exact mixture
//   exit_pdf(wi, wo) = sum_k P_k (E_kL / E_k) / Omega(L),  L the leaf of M_q(wo);
// directions that land below the sheet are returned as failures, so it integrates to <= 1.
// TableBsdf (table_bsdf.h) presents a table in the convention of bsdf.h.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "folio/bsdf.h"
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
    explicit BrdfTable(TableData data, const std::string& where = "table");
    static BrdfTable load(const std::string& path);

    const TableData& data() const { return m_data; }
    int wavelength_count() const { return static_cast<int>(m_data.wavelength_count()); }

    /// f(wi, wo) for light from wi: the blend of wi's neighbouring incidences.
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
    };
    Query query(const Vec3& wi) const;
    /// Adds the interpolated value of `leaf` of dome d (reflection or transmission) into out.
    void interpolate(const Query& q, const TaggedDome& d, int32_t leaf, Spectrum& out) const;
    /// sum_k w_k E_k: the normalisation of the sampling mixture (0 when nothing was captured).
    double mixture_total(const Query& q) const;
    /// The mixture density on `leaf`; total = sum_k w_k E_k.
    double density(const Query& q, int32_t leaf, double total) const;
    Vec3 to_frame(const Query& q, const Vec3& wo) const;
    Vec3 from_frame(const Query& q, const Vec3& v) const;

    TableData m_data;
    std::vector<double> m_thetas, m_phis;              // distinct sampled values (radians), sorted
    double m_phi0_cos = 1, m_phi0_sin = 0;             // the stored azimuth of an isotropic table
    std::vector<int32_t> m_grid;                       // incidence index of (theta i, phi j): i * phis + j
    std::vector<SpecularFrame> m_frames;               // reflection frame per incidence
    std::vector<double> m_entry_energy;                // per reflection entry: mean_l f * Omega_p
    std::vector<double> m_entry_omega_p;               // per reflection entry: projected solid angle
    std::vector<double> m_incidence_energy;            // per incidence: sum of entry energies
    std::vector<std::vector<uint32_t>> m_cdf_entries;  // per incidence: its entries, leaf order
    std::vector<std::vector<double>> m_cdf;            // per incidence: cumulative energies
    std::vector<double> m_leaf_solid_angle;
};

}  // namespace folio
