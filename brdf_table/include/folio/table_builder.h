#pragma once
// Builds a tagged-incidence table from Monte Carlo exits (Schramm & Meyer, "Computer Graphics
// Reflection Modeling"): a pilot pass decides where the one shared dome subdivides, the main
// pass tallies every exit into the leaf holding its direction in the specular-aligned frame of
// its incidence, and finish() turns tallies into BRDF values with standard errors.
//
// Refinement: from a uniform base depth, a leaf splits when, for some incidence k,
//  - its four children differ by more than noise: chi^2 = sum_c (E_c - E Op_c/Op)^2 / (Q Op_c/Op)
//    exceeds 3 + 3 sqrt(6) (3 sigma above chi^2 with 3 degrees of freedom), with E, Q the sums of
//    pilot weights and squared weights and Op the projected solid angles in k's frame,
//  - the children's BRDF differs from the leaf's by more than capture.target_rel_error, and
//  - the main pass will put at least 4 / target_rel_error^2 rays into it (so each child can be
//    known to the target),
// until capture.max_depth. And next to each incidence's horizon, where every sheet's BRDF
// changes fastest (Fresnel transmission at a smooth interface and shadowing at a rough one both
// fall to zero there), a leaf of the base depth with a corner within kHorizonBandDeg of k's
// horizon and one above it splits once more when the main pass puts that many rays into it,
// whatever the pilot's chi^2: the fall-off is a curvature the continuous reconstruction, linear
// over a leaf, cannot follow across a base leaf (16-18 deg), and the pilot, a tenth of the rays,
// sees it as noise. Measured on the clear slab at 10^6 rays per incidence (folio_table_accuracy):
// the leaves go from 362 to 755, and exits at 80-85 deg beyond 4 sigma + 3 % of the closed form
// from 1-10 per lookup to none. A quick capture is unchanged: its horizon leaves are not resolved.
#include <cstdint>
#include <string>
#include <vector>

#include "folio/batch_means.h"
#include "folio/frame.h"
#include "folio/gbrdf_format.h"
#include "folio/running_stats.h"

namespace folio {

/// The band next to each incidence's horizon that refines a level beyond the base (degrees).
constexpr double kHorizonBandDeg = 20;

struct CaptureSettings {
    int max_depth = 5;
    int base_depth = 2;
    double target_rel_error = 0.05;
    bool transmission = false;
};

/// Tallies of one incidence on one dome: the running statistics of the non-zero exit weights
/// per leaf and wavelength (the rays that missed a leaf contribute zeros to it), and -- when
/// the rays came in batches that are not independent inside -- the batch sums the standard
/// errors then come from (batch_means.h; the incidence's batch counts beside them).
struct DomeTally {
    std::vector<RunningStats> stats;    ///< leaf * W + wavelength
    std::vector<BatchSums> batch_sums;  ///< as stats, or empty: errors from single rays
    bool batched() const { return !batch_sums.empty(); }
};

class TableBuilder {
  public:
    TableBuilder(std::vector<double> wavelengths_nm, std::vector<std::pair<double, double>> incidences_deg,
                 CaptureSettings settings);

    size_t incidence_count() const { return m_incidences.size(); }
    const SpecularFrame& frame(size_t incidence, bool transmitted) const {
        return transmitted ? m_transmission_frames[incidence] : m_reflection_frames[incidence];
    }

    /// A pilot exit: sheet-frame direction and its weight (mean over wavelengths).
    void add_pilot(size_t incidence, bool transmitted, const Vec3& w_sheet, double weight);
    /// Rays traced per incidence in the pilot and to come in the main pass.
    void set_ray_counts(uint64_t pilot_rays, uint64_t main_rays);
    /// Builds the subdivision trees from the pilot exits (deterministic).
    void refine();
    /// The trees of a refinement made elsewhere (the same pilot refined in another process, the
    /// domes rebuilt from their split bits), in place of refine().
    void set_domes(GeodesicDome reflection, GeodesicDome transmission);

    const GeodesicDome& dome(bool transmitted) const {
        return transmitted ? m_transmission_dome : m_reflection_dome;
    }

    /// The main pass's tallies of one incidence and its albedo / transmittance estimates.
    /// `rays_per_wavelength`: the rays that carried each wavelength (a dispersive capture gives
    /// each ray one); empty when every ray carried all of them. `batch_counts`: per wavelength,
    /// the batches of tallies that are batched (DomeTally::batched), empty otherwise.
    void set_result(size_t incidence, uint64_t rays, const DomeTally& reflection,
                    const DomeTally* transmission, const std::vector<double>& albedo,
                    const std::vector<double>& albedo_stderr, const std::vector<double>& transmittance,
                    const std::vector<double>& transmittance_stderr,
                    const std::vector<int64_t>& rays_per_wavelength = {},
                    const std::vector<BatchCount>& batch_counts = {});

    /// The table. Energy in leaves the frame gives no projected solid angle is dropped and
    /// counted in dropped_energy().
    TableData finish(const std::string& name, uint64_t seed, Polarization polarization, bool isotropic,
                     bool isotropy_assumed = false) const;
    double dropped_energy() const { return m_dropped; }

  private:
    struct Pilot {
        Vec3 v;  // direction in the incidence's frame
        double weight;
        uint32_t incidence;
    };
    void refine_dome(GeodesicDome& dome, std::vector<Pilot>& pilots, bool transmitted);
    TaggedDome make_dome(bool transmitted) const;

    std::vector<double> m_wavelengths;
    std::vector<std::pair<double, double>> m_incidences;
    CaptureSettings m_settings;
    std::vector<SpecularFrame> m_reflection_frames, m_transmission_frames;
    std::vector<Pilot> m_pilot_reflection, m_pilot_transmission;
    uint64_t m_pilot_rays = 1, m_main_rays = 1;
    GeodesicDome m_reflection_dome{0}, m_transmission_dome{0};
    std::vector<TableIncidence> m_results;
    std::vector<std::vector<int64_t>> m_rays_per_wavelength;  // per incidence; empty: rays
    std::vector<std::vector<BatchCount>> m_batch_counts;      // per incidence (batched tallies)
    std::vector<DomeTally> m_reflection_tallies, m_transmission_tallies;
    mutable double m_dropped = 0;
};

}  // namespace folio
