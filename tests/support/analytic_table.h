#pragma once
// A table captured from an analytic BRDF instead of a simulation: "rays" leave in directions
// drawn from a Lambert/GGX mixture with weight f cos / pdf, and go through the same
// TableBuilder (pilot, refinement, tallies) as the simulator's exits.
#include <cmath>
#include <vector>

#include "folio/conventions.h"
#include "folio/lobes/ggx.h"
#include "folio/table_builder.h"
#include "folio/rng.h"

namespace folio::test {

/// Lambert (albedo kd) + GGX (alpha_x, alpha_y, amplitude ks), one wavelength.
struct AnalyticBrdf {
    double kd = 0.3, ks = 0.4, alpha_x = 0.25, alpha_y = 0.25;
    double f(const Vec3& wi, const Vec3& wo) const {
        if (!(wi.z > 0) || !(wo.z > 0)) return 0;
        return kd * kInvPi + ks * GgxLobe(alpha_x, alpha_y, {1.0}).shape(wi, wo);
    }
};

inline TableData capture_analytic(const AnalyticBrdf& brdf, const std::vector<double>& thetas,
                                  const std::vector<double>& phis, int64_t rays, uint64_t seed,
                                  CaptureSettings settings = {}) {
    std::vector<std::pair<double, double>> incs;
    for (double p : phis)
        for (double t : thetas) incs.emplace_back(t, p);
    TableBuilder builder({670.0}, incs, settings);
    const GgxLobe ggx(brdf.alpha_x, brdf.alpha_y, {1.0});
    const LambertLobe lambert({1.0});
    // One exit of incidence k: a direction from the 50/50 mixture, weight f cos / pdf.
    const auto exit = [&](size_t k, Rng& rng, Vec3& wo) {
        const Vec3 wi = direction_deg(incs[k].first, incs[k].second);
        BxdfSample s;
        const bool ok = rng.uniform() < 0.5 ? lambert.sample_f(wi, 0, rng.uniform(), rng.uniform(), s)
                                            : ggx.sample_f(wi, 0, rng.uniform(), rng.uniform(), s);
        if (!ok) return 0.0;
        wo = s.wo;
        const double pdf = 0.5 * lambert.pdf(wi, wo) + 0.5 * ggx.pdf(wi, wo);
        return pdf > 0 ? brdf.f(wi, wo) * wo.z / pdf : 0.0;
    };
    const int64_t pilot = std::max<int64_t>(rays / 10, 2000);
    for (size_t k = 0; k < incs.size(); ++k) {
        Rng rng(seed, 1000 + k);
        for (int64_t r = 0; r < pilot; ++r) {
            Vec3 wo;
            const double w = exit(k, rng, wo);
            if (w > 0) builder.add_pilot(k, false, wo, w);
        }
    }
    builder.set_ray_counts(static_cast<uint64_t>(pilot), static_cast<uint64_t>(rays));
    builder.refine();
    const GeodesicDome& dome = builder.dome(false);
    for (size_t k = 0; k < incs.size(); ++k) {
        Rng rng(seed, 2000 + k);
        DomeTally t;
        t.stats.assign(static_cast<size_t>(dome.leaf_count()), RunningStats{});
        RunningStats albedo;
        for (int64_t r = 0; r < rays; ++r) {
            Vec3 wo;
            const double w = exit(k, rng, wo);
            if (!(w > 0)) continue;
            const int32_t leaf = dome.locate(builder.frame(k, false).to_frame(wo));
            t.stats[static_cast<size_t>(leaf)].add(w);
            albedo.add(w);
        }
        const Estimate a = estimate(albedo, rays, rays);
        const double mean = a.mean, err = a.stderr_;
        builder.set_result(k, static_cast<uint64_t>(rays), t, nullptr, {mean}, {err}, {0.0}, {0.0});
    }
    return builder.finish("analytic", seed, 0, phis.size() == 1);
}

}  // namespace folio::test
