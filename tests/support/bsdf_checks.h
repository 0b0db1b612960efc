#pragma once
// Checks of any Bsdf against itself: the chi-square test of its sampling against its own pdf, in
// the style of pbrt-v3's bsdfs_test.cpp (a (cos theta, phi) histogram of the directions wi drawn
// for a fixed wo against pdf(wi, wo) integrated over each cell, 8 x 8 midpoints per cell; every
// returned sample must also carry pdf(wi, wo) and f(wi, wo) of the drawn wi), and the
// importance-sampled albedo with its standard error.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "folio/bsdf.h"
#include "folio/conventions.h"
#include "folio/rng.h"
#include "support/chi2.h"

namespace folio::test {

/// A transmitting BSDF is binned over the whole sphere (cos theta from 1 down to -1, 24 bands).
inline Chi2Result bsdf_sampling_chi2(const Bsdf& bsdf, const Vec3& wo, int samples, uint64_t seed) {
    const bool sphere = bsdf.transmits();
    const int n_theta = sphere ? 24 : 12, n_phi = 24;
    const double span = sphere ? 2.0 : 1.0;  // of cos theta
    std::vector<double> observed(static_cast<size_t>(n_theta * n_phi), 0), expected(observed.size(), 0);
    Rng rng(7, seed);
    for (int s = 0; s < samples; ++s) {
        const double uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const std::optional<BsdfSample> out = bsdf.sample(wo, uc, u1, u2);
        if (!out) continue;
        EXPECT_NEAR(bsdf.pdf(out->wi, wo), out->pdf, 1e-9 * out->pdf);
        EXPECT_NEAR(bsdf.f(out->wi, wo)[0], out->f[0], 1e-9 * out->f[0]);
        const int it = std::min(n_theta - 1, static_cast<int>((1 - out->wi.z) / span * n_theta));
        const int ip = std::min(n_phi - 1, static_cast<int>(phi_of(out->wi) / (2 * kPi) * n_phi));
        observed[static_cast<size_t>(it * n_phi + ip)] += 1;
    }
    for (int it = 0; it < n_theta; ++it)
        for (int ip = 0; ip < n_phi; ++ip) {
            double sum = 0;
            for (int a = 0; a < 8; ++a)
                for (int b = 0; b < 8; ++b) {
                    const double cz = 1 - span * (it + (a + 0.5) / 8) / n_theta;
                    const double ph = (ip + (b + 0.5) / 8) / n_phi * 2 * kPi;
                    const double st = std::sqrt(std::max(0.0, 1 - cz * cz));
                    sum += bsdf.pdf({st * std::cos(ph), st * std::sin(ph), cz}, wo);
                }
            expected[static_cast<size_t>(it * n_phi + ip)] =
                sum / 64 * (span / n_theta) * (2 * kPi / n_phi) * samples;
        }
    return chi2_test(observed, expected);
}

struct SampledAlbedo {
    double mean = 0, stderr_ = 0;
};

/// E[f |cos(wi)| / pdf] over n samples drawn for wo: the albedo seen from wo (R + T for a
/// transmitting BSDF), with its error.
inline SampledAlbedo sampled_albedo(const Bsdf& bsdf, const Vec3& wo, int n, uint64_t seed, uint64_t stream) {
    Rng rng(seed, stream);
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
        const double uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const std::optional<BsdfSample> out = bsdf.sample(wo, uc, u1, u2);
        const double w = out ? out->f[0] * std::fabs(out->wi.z) / out->pdf : 0.0;
        s += w;
        s2 += w * w;
    }
    const double mean = s / n;
    return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean) / (n - 1))};
}

/// The albedo seen from wo by quadrature, int f cos over the hemisphere: midpoints in (theta,
/// phi), nt x np (d omega = sin theta d theta d phi, which resolves peaks at the pole that cells
/// in cos theta do not), channel 0.
inline double quadrature_albedo(const Bsdf& bsdf, const Vec3& wo, int nt, int np) {
    double sum = 0;
    for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
            const double t = kPi / 2 * (i + 0.5) / nt, ph = 2 * kPi * (j + 0.5) / np;
            sum += bsdf.f(spherical_direction(t, ph), wo)[0] * std::cos(t) * std::sin(t);
        }
    return sum * (kPi / 2 / nt) * (2 * kPi / np);
}

}  // namespace folio::test
