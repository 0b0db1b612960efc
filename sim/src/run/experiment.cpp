#include "folio/run/experiment.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "folio/conventions.h"

namespace folio {

double InPlaneCurve::at(double exit) const {
    size_t best = 0;
    for (size_t i = 1; i < exit_deg.size(); ++i)
        if (std::fabs(exit_deg[i] - exit) < std::fabs(exit_deg[best] - exit)) best = i;
    return brdf.empty() ? 0.0 : brdf[best];
}

std::vector<InPlaneCurve> in_plane_curves(const BrdfTable& table, double step_deg, double min_exit,
                                          double max_exit) {
    std::vector<InPlaneCurve> out;
    for (size_t k = 0; k < table.data().incidences.size(); ++k) {
        const TableIncidence& inc = table.data().incidences[k];
        InPlaneCurve c;
        c.theta_deg = inc.theta_deg;
        c.phi_deg = inc.phi_deg;
        const int n = static_cast<int>(std::floor((max_exit - min_exit) / step_deg + 1e-9));
        for (int i = 0; i <= n; ++i) {
            const double e = min_exit + i * step_deg;
            const Vec3 wo = in_plane_exit_direction(inc.phi_deg, std::clamp(e, -89.9999, 89.9999));
            Spectrum s;
            const Spectrum f = table.f_at_incidence(static_cast<uint16_t>(k), wo, &s);
            c.exit_deg.push_back(e);
            c.brdf.push_back(f[0]);
            c.brdf_stderr.push_back(s[0]);
        }
        out.push_back(std::move(c));
    }
    return out;
}

std::string curves_csv(const std::vector<InPlaneCurve>& curves) {
    std::ostringstream os;
    os << "exit_deg";
    for (const InPlaneCurve& c : curves)
        os << ",t" << c.theta_deg << "_p" << c.phi_deg << ",t" << c.theta_deg << "_p" << c.phi_deg
           << "_stderr";
    os << "\n";
    if (curves.empty()) return os.str();
    for (size_t i = 0; i < curves[0].exit_deg.size(); ++i) {
        os << curves[0].exit_deg[i];
        for (const InPlaneCurve& c : curves)
            os << "," << c.brdf[i] << "," << c.brdf_stderr[i];
        os << "\n";
    }
    return os.str();
}

const InPlaneCurve* find_curve(const std::vector<InPlaneCurve>& curves, double theta_deg, double phi_deg) {
    for (const InPlaneCurve& c : curves)
        if (c.theta_deg == theta_deg && c.phi_deg == phi_deg) return &c;
    return nullptr;
}

}  // namespace folio
