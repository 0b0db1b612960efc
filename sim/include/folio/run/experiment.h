#pragma once
// The paper's measurement set-up applied to a captured table: in-plane sweeps for each sampled
// incidence (signed exit angle, + on the mirror side), and the figures of merit the paper
// discusses -- the mirror and retro values, their ratio, and the MD/CD ratio of the mirror peak.
#include <string>
#include <vector>

#include "folio/brdf_table.h"

namespace folio {

struct InPlaneCurve {
    double theta_deg = 0, phi_deg = 0;
    std::vector<double> exit_deg, brdf, brdf_stderr;  ///< first wavelength
    double at(double exit) const;                     ///< nearest sample
    double mirror() const { return at(theta_deg); }
    double retro() const { return at(-theta_deg); }
};

/// Sweeps every sampled incidence of the table, each in its own frame (f_at_incidence), from
/// min_exit to max_exit degrees (the lab's
/// sweep is -90 ... +80).
std::vector<InPlaneCurve> in_plane_curves(const BrdfTable& table, double step_deg = 1.0,
                                          double min_exit = -90, double max_exit = 80);

/// CSV: exit_deg, then per curve brdf and stderr columns named t<theta>_p<phi>.
std::string curves_csv(const std::vector<InPlaneCurve>& curves);

/// The MD (phi 0) and CD (phi 90) curves of one incidence angle, if both exist.
const InPlaneCurve* find_curve(const std::vector<InPlaneCurve>& curves, double theta_deg, double phi_deg);

}  // namespace folio
