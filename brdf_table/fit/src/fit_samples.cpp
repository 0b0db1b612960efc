#include "folio/fit/fit_samples.h"

#include <cmath>

namespace folio::fit {

std::vector<FitSample> collect_samples(const BrdfTable& table) {
    const TableData& d = table.data();
    const GeodesicDome& dome = d.reflection.dome;
    const double min_cos = std::cos(radians(88.0));
    std::vector<FitSample> out;
    for (size_t k = 0; k < d.incidences.size(); ++k) {
        const Vec3 wi = direction_deg(d.incidences[k].theta_deg, d.incidences[k].phi_deg);
        for (int32_t leaf = 0; leaf < dome.leaf_count(); ++leaf) {
            const Vec3 wo = table.sheet_direction(wi, dome.centre(leaf));
            if (!(wo.z > min_cos)) continue;
            Spectrum s;
            const Spectrum v = table.f_at_incidence(static_cast<uint16_t>(k), wo, &s);
            FitSample fs;
            fs.incidence = static_cast<int>(k);
            fs.wi = wi;
            fs.wo = wo;
            fs.solid_angle_sr = dome.solid_angle(leaf);
            fs.value = v.to_vector();
            fs.stderr_ = s.to_vector();
            out.push_back(std::move(fs));
        }
    }
    return out;
}

FitErrors evaluate_errors(const Bsdf& model, const std::vector<FitSample>& samples, int incidence) {
    double l2_num = 0, l2_den = 0, log_sum = 0, log_w = 0, log80_sum = 0, log80_w = 0;
    const double cos80 = std::cos(radians(80.0));
    for (const FitSample& s : samples) {
        if (incidence >= 0 && s.incidence != incidence) continue;
        const Spectrum f = model.f(s.wi, s.wo);
        const bool below80 = s.wi.z > cos80 && s.wo.z > cos80;
        for (size_t l = 0; l < s.value.size() && l < static_cast<size_t>(f.n); ++l) {
            const double c = s.wo.z, m = f.v[l], t = s.value[l];
            l2_num += s.solid_angle_sr * (c * (m - t)) * (c * (m - t));
            l2_den += s.solid_angle_sr * (c * t) * (c * t);
            const double dl = std::log1p(c * m) - std::log1p(c * t);
            log_sum += s.solid_angle_sr * dl * dl;
            log_w += s.solid_angle_sr;
            if (below80) {
                log80_sum += s.solid_angle_sr * dl * dl;
                log80_w += s.solid_angle_sr;
            }
        }
    }
    FitErrors e;
    e.l2_cos = l2_den > 0 ? std::sqrt(l2_num / l2_den) : 0.0;
    e.log_rmse = log_w > 0 ? std::sqrt(log_sum / log_w) : 0.0;
    e.log_rmse_below_80 = log80_w > 0 ? std::sqrt(log80_sum / log80_w) : 0.0;
    return e;
}

}  // namespace folio::fit
