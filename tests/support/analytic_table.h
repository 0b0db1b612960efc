#pragma once
// A table captured from an analytic BRDF instead of a simulation: "rays" leave in directions
// drawn from a Lambert/GGX mixture with weight f cos / pdf, and go through the same
// TableBuilder (pilot, refinement, tallies) as the simulator's exits.
#include <cmath>
#include <vector>

#include "folio/blend_bsdf.h"
#include "folio/bsdf.h"
#include "folio/conventions.h"
#include "folio/lobes/ggx.h"
#include "folio/rng.h"
#include "folio/sampling.h"
#include "folio/table_builder.h"

namespace folio::test {

/// Lambert (albedo kd) + GGX (alpha_x, alpha_y, amplitude ks), one wavelength.
struct AnalyticBrdf {
    double kd = 0.3, ks = 0.4, alpha_x = 0.25, alpha_y = 0.25;
    double f(const Vec3& wi, const Vec3& wo) const {
        if (!(wi.z > 0) || !(wo.z > 0)) return 0;
        return kd * kInvPi + ks * GgxLobe(alpha_x, alpha_y, {1.0}).shape(wi, wo);
    }
};

/// A thin diffuse sheet: Lambertian reflection of albedo r above, Lambertian transmission of
/// transmittance t below (f = r / pi, t / pi), sampled by the cosine on the side chosen with
/// probability r / (r + t). Reciprocal; from the back it reflects r_back and transmits t.
class TranslucentLambert final : public Bsdf {
  public:
    TranslucentLambert(double r, double t) : m_r(r), m_t(t) {}
    int wavelength_count() const override { return 1; }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override {
        if (!(wo.z > 0)) return Spectrum(1);
        return Spectrum(1, wi.z > 0 ? m_r * kInvPi : wi.z < 0 ? m_t * kInvPi : 0.0);
    }
    double pdf(const Vec3& wi, const Vec3& wo) const override {
        if (!(wo.z > 0) || !(m_r + m_t > 0)) return 0;
        return (wi.z > 0 ? m_r : m_t) / (m_r + m_t) * std::fabs(wi.z) * kInvPi;
    }
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override {
        Vec3 wi = sample_cosine_hemisphere(u1, u2);
        if (uc * (m_r + m_t) >= m_r) wi.z = -wi.z;
        return make_sample(wi, {f(wi, wo), pdf(wi, wo)});
    }
    bool transmits() const override { return true; }

  private:
    double m_r, m_t;
};

/// The Lambert + GGX BRDF as a Bsdf: the blend, at weight 1/2, of Lambert (2 kd) and GGX
/// (2 ks), so that f is the sum and sampling the 50/50 mixture of the two lobes.
class AnalyticBsdf final : public Bsdf {
  public:
    explicit AnalyticBsdf(const AnalyticBrdf& b)
        : m_lambert({2 * b.kd}), m_ggx(b.alpha_x, b.alpha_y, {2 * b.ks}), m_blend(m_lambert, m_ggx, 0.5) {}
    int wavelength_count() const override { return 1; }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override { return m_blend.f(wi, wo); }
    double pdf(const Vec3& wi, const Vec3& wo) const override { return m_blend.pdf(wi, wo); }
    BsdfEval eval(const Vec3& wi, const Vec3& wo) const override { return m_blend.eval(wi, wo); }
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override {
        return m_blend.sample(wo, uc, u1, u2);
    }

  private:
    LambertLobe m_lambert;
    GgxLobe m_ggx;
    BlendBsdf m_blend;
};

/// A table captured by Monte Carlo from any reciprocal Bsdf, as the simulator captures a sheet:
/// each "ray" of incidence k leaves in the direction the Bsdf draws with the incidence as its
/// fixed direction (for a reciprocal BRDF the density of the other direction is the same
/// whichever is fixed), with weight f cos / pdf per wavelength, and goes through the same
/// TableBuilder (pilot, refinement, tallies). The facet values are then facet averages with
/// Monte Carlo noise, like a simulated table's.
inline TableData capture_bsdf(const Bsdf& bsdf, const std::vector<double>& wavelengths_nm,
                              const std::vector<double>& thetas, const std::vector<double>& phis,
                              int64_t rays, uint64_t seed, CaptureSettings settings = {}) {
    std::vector<std::pair<double, double>> incs;
    for (double p : phis)
        for (double t : thetas)
            incs.emplace_back(t, p);
    TableBuilder builder(wavelengths_nm, incs, settings);
    const size_t W = wavelengths_nm.size();
    // One exit of incidence k: its direction and weights; false when it carries no energy
    // (transmitted exits, below the sheet, only with settings.transmission).
    const auto exit = [&](size_t k, Rng& rng, Vec3& wo, double* w) {
        const Vec3 wi = direction_deg(incs[k].first, incs[k].second);
        const double uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const std::optional<BsdfSample> s = bsdf.sample(wi, uc, u1, u2);
        if (!s || !(s->wi.z > 0 || (settings.transmission && s->wi.z < 0))) return false;
        wo = s->wi;
        bool any = false;
        for (size_t l = 0; l < W; ++l) {
            w[l] = s->f[static_cast<int>(l)] * std::fabs(wo.z) / s->pdf;
            any = any || w[l] > 0;
        }
        return any;
    };
    std::vector<double> w(W);
    const int64_t pilot = std::max<int64_t>(rays / 10, 2000);
    for (size_t k = 0; k < incs.size(); ++k) {
        Rng rng(seed, 1000 + k);
        for (int64_t r = 0; r < pilot; ++r) {
            Vec3 wo;
            if (!exit(k, rng, wo, w.data())) continue;
            double mean = 0;
            for (double x : w)
                mean += x / static_cast<double>(W);
            builder.add_pilot(k, wo.z < 0, wo, mean);
        }
    }
    builder.set_ray_counts(static_cast<uint64_t>(pilot), static_cast<uint64_t>(rays));
    builder.refine();
    for (size_t k = 0; k < incs.size(); ++k) {
        Rng rng(seed, 2000 + k);
        DomeTally tally[2];
        for (int side = 0; side < (settings.transmission ? 2 : 1); ++side)
            tally[side].stats.assign(static_cast<size_t>(builder.dome(side == 1).leaf_count()) * W,
                                     RunningStats{});
        std::vector<RunningStats> albedo(W), transmittance(W);
        for (int64_t r = 0; r < rays; ++r) {
            Vec3 wo;
            if (!exit(k, rng, wo, w.data())) continue;
            const bool below = wo.z < 0;
            const size_t leaf =
                static_cast<size_t>(builder.dome(below).locate(builder.frame(k, below).to_frame(wo)));
            for (size_t l = 0; l < W; ++l) {
                if (!(w[l] > 0)) continue;
                tally[below ? 1 : 0].stats[leaf * W + l].add(w[l]);
                (below ? transmittance : albedo)[l].add(w[l]);
            }
        }
        std::vector<double> mean(W), err(W), t_mean(W, 0.0), t_err(W, 0.0);
        for (size_t l = 0; l < W; ++l) {
            const Estimate a = estimate(albedo[l], rays, rays);
            mean[l] = a.mean;
            err[l] = a.stderr_;
            if (!settings.transmission) continue;
            const Estimate t = estimate(transmittance[l], rays, rays);
            t_mean[l] = t.mean;
            t_err[l] = t.stderr_;
        }
        builder.set_result(k, static_cast<uint64_t>(rays), tally[0],
                           settings.transmission ? &tally[1] : nullptr, mean, err, t_mean, t_err);
    }
    return builder.finish("captured", seed, Polarization::Unpolarized, phis.size() == 1);
}

/// A one-wavelength (670 nm) capture of the Lambert + GGX BRDF.
inline TableData capture_analytic(const AnalyticBrdf& brdf, const std::vector<double>& thetas,
                                  const std::vector<double>& phis, int64_t rays, uint64_t seed,
                                  CaptureSettings settings = {}) {
    return capture_bsdf(AnalyticBsdf(brdf), {670.0}, thetas, phis, rays, seed, settings);
}

}  // namespace folio::test

namespace folio::test {

/// A capture of TranslucentLambert (r, t) at 550 nm with its transmission dome; with r_back >= 0
/// also its back (reflecting r_back, transmitting the same t: reciprocity), a two-sided table.
inline TableData capture_translucent(double r, double t, double r_back, const std::vector<double>& thetas,
                                     int64_t rays, uint64_t seed) {
    CaptureSettings settings;
    settings.transmission = true;
    TableData d = capture_bsdf(TranslucentLambert(r, t), {550.0}, thetas, {0}, rays, seed, settings);
    if (r_back >= 0)
        d.back = std::make_shared<const TableData>(
            capture_bsdf(TranslucentLambert(r_back, t), {550.0}, thetas, {0}, rays, seed + 1, settings));
    return d;
}

}  // namespace folio::test
