#include "folio/table_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "folio/conventions.h"

namespace folio {

namespace {

/// One side's incidences: the albedo, the table's own integral of it and, with transmission,
/// R + T, each at most 1 within 4 sigma.
void check_energy_of_side(const BrdfTable& table, const char* side, EnergyCheck& c) {
    const TableData& d = table.data();
    char line[240];
    for (size_t k = 0; k < d.incidences.size(); ++k) {
        const TableIncidence& inc = d.incidences[k];
        for (size_t l = 0; l < d.wavelength_count(); ++l) {
            const double a = inc.albedo[l], s = inc.albedo_stderr[l];
            const double integral = table.table_albedo(static_cast<uint16_t>(k), static_cast<int>(l));
            c.largest_albedo = std::max(c.largest_albedo, a);
            if (a - 4 * s > 1.0) {
                std::snprintf(line, sizeof line, "%sincidence %zu (theta %.1f) albedo %.5f +- %.5f above 1",
                              side, k, inc.theta_deg, a, s);
                c.failures.push_back(line);
            }
            if (integral - 4 * s > 1.0 + 1e-3) {
                std::snprintf(line, sizeof line, "%sincidence %zu the table integrates to %.5f", side, k,
                              integral);
                c.failures.push_back(line);
            }
            if (!d.has_transmission) continue;
            const double rt = a + inc.transmittance[l];
            const double s_rt = std::hypot(s, inc.transmittance_stderr[l]);
            c.largest_reflected_and_transmitted = std::max(c.largest_reflected_and_transmitted, rt);
            if (rt - 4 * s_rt > 1.0) {
                std::snprintf(line, sizeof line,
                              "%sincidence %zu (theta %.1f) R + T = %.5f + %.5f above 1 (+- %.5f)", side, k,
                              inc.theta_deg, a, inc.transmittance[l], s_rt);
                c.failures.push_back(line);
            }
        }
    }
}

}  // namespace

EnergyCheck check_energy(const BrdfTable& table) {
    EnergyCheck c;
    check_energy_of_side(table, "", c);
    if (table.back()) check_energy_of_side(*table.back(), "back: ", c);
    return c;
}

double binomial_upper_tail(size_t k, size_t n, double p) {
    if (k == 0) return 1.0;
    if (k > n || !(p > 0)) return 0.0;
    if (!(p < 1)) return 1.0;
    const double nd = static_cast<double>(n), lp = std::log(p), lq = std::log1p(-p);
    double tail = 0;
    for (size_t i = k; i <= n; ++i) {
        const double id = static_cast<double>(i);
        const double log_term =
            std::lgamma(nd + 1) - std::lgamma(id + 1) - std::lgamma(nd - id + 1) + id * lp + (nd - id) * lq;
        const double term = std::exp(log_term);
        tail += term;
        if (term < tail * 1e-17 && id > nd * p) break;  // the rest cannot change the sum
    }
    return std::min(1.0, tail);
}

namespace {

/// The BRDF at the point (wi, wo) estimated from the table, with its uncertainty. A facet of the
/// piecewise-constant table holds the average of f over the facet, not f at wo: comparing two
/// facet averages at mirrored positions (as reciprocity does) compares different points. Along
/// a tangent axis e at the facet's centroid c, with x the tangent coordinate from c and
/// f = f_c + g x + k x^2 / 2, the facet holds f_0 = f_c + k <x^2> / 2 and the facets on either
/// side (sampled at x = +-h, h the facet's circumradius) f_+- = f_c +- g h + k (h^2 + <x^2>) / 2.
/// So the slope g = (f_+ - f_-) / 2h, the curvature term S = f_+ + f_- - 2 f_0 = k h^2, and
///   f(wo) = f_0 + g o + (k / 2) (o^2 - <x^2>),  o = (v - c) . e  (v the dome direction of wo).
/// The first-order term is applied; the second, with <x^2> unknown, is bounded by
/// |S| (o^2 / h^2 + 1/4) / 2 and counted as an uncertainty, less the part of |S| that noise
/// explains (var S = s_+^2 + s_-^2 + 4 s_0^2). The Monte Carlo errors propagate:
///   var = s_0^2 + (o / 2h)^2 (s_+^2 + s_-^2) + max(0, S^2 - var S) ((o^2 / h^2 + 1/4) / 2)^2.
struct PointEstimate {
    Spectrum value, sigma;

    void at(const BrdfTable& table, const Vec3& wi, const Vec3& wo) {
        value = table.f(wi, wo);
        sigma = table.f_stderr(wi, wo);
        const Spectrum f0 = value, s0 = sigma;
        sigma *= s0;
        const GeodesicDome& dome = table.data().reflection.dome;
        const Vec3 v = table.dome_direction(wi, wo);
        const auto& corners = dome.leaf(dome.locate(v)).v;
        const Vec3 c = normalize(corners[0] + corners[1] + corners[2]);
        double h = 0;
        for (const Vec3& corner : corners)
            h = std::max(h, std::acos(std::clamp(dot(corner, c), -1.0, 1.0)));
        if (!(h > 0)) return;
        const Basis basis(c);
        for (const Vec3& e : {basis.s, basis.t}) {
            const Vec3 wp = table.sheet_direction(wi, normalize(c * std::cos(h) + e * std::sin(h)));
            const Vec3 wm = table.sheet_direction(wi, normalize(c * std::cos(h) - e * std::sin(h)));
            if (!(wp.z > 0) || !(wm.z > 0)) continue;
            const Spectrum plus = table.f(wi, wp), minus = table.f(wi, wm);
            const Spectrum s_plus = table.f_stderr(wi, wp), s_minus = table.f_stderr(wi, wm);
            const double o = dot(v - c, e) / std::sin(h);  // offset in units of h
            const double second = (o * o + 0.25) / 2;
            for (int l = 0; l < value.n; ++l) {
                const double noise_pm = s_plus[l] * s_plus[l] + s_minus[l] * s_minus[l];
                value[l] += 0.5 * o * (plus[l] - minus[l]);
                const double S = plus[l] + minus[l] - 2 * f0[l];
                const double bias2 = std::max(0.0, S * S - (noise_pm + 4 * s0[l] * s0[l]));
                sigma[l] += 0.25 * o * o * noise_pm + bias2 * second * second;
            }
        }
        for (int l = 0; l < value.n; ++l) {
            value[l] = std::max(0.0, value[l]);
            sigma[l] = std::sqrt(sigma[l]);
        }
    }
};

/// The reciprocity statistics over direction pairs: one z per pair. The wavelengths share their
/// rays, so their errors are strongly correlated and would count one deviation W times: the mean
/// over wavelengths, with the mean of the errors (exact for fully correlated errors).
struct ZTally {
    ReciprocityCheck c;
    std::vector<double> relative;
    double signed_z = 0;

    void add(const Spectrum& a, const Spectrum& b, const Spectrum& sigma_a, const Spectrum& sigma_b) {
        const double W = a.n;
        double fa = 0, fb = 0, sa = 0, sb = 0;
        for (int l = 0; l < a.n; ++l) {
            fa += a[l] / W;
            fb += b[l] / W;
            sa += sigma_a[l] / W;
            sb += sigma_b[l] / W;
        }
        const double mean = 0.5 * (fa + fb);
        if (!(mean > 0)) return;
        ++c.pairs;
        const double diff = std::fabs(fa - fb);
        relative.push_back(diff / mean);
        const double sigma = std::hypot(sa, sb);
        const double z = sigma > 0 ? diff / sigma : (diff > 0 ? HUGE_VAL : 0.0);
        if (sigma > 0) signed_z += (fa - fb) / sigma;
        c.largest_z = std::max(c.largest_z, z);
        if (z > 4) ++c.beyond_4_sigma;
        if (z > kReciprocityHardLimitSigma) ++c.beyond_8_sigma;
    }
    ReciprocityCheck finish() {
        if (!relative.empty()) {
            std::nth_element(relative.begin(), relative.begin() + static_cast<long>(relative.size() / 2),
                             relative.end());
            c.median_relative_deviation = relative[relative.size() / 2];
        }
        c.p_value = binomial_upper_tail(c.beyond_4_sigma, c.pairs, kReciprocityTailProbability);
        if (c.pairs > 0) c.pooled_z = signed_z / std::sqrt(static_cast<double>(c.pairs));
        return c;
    }
};

}  // namespace

ReciprocityCheck check_reciprocity(const BrdfTable& smooth_or_stored) {
    // Reciprocity is a property of what the capture stored: the check reads the leaf averages as
    // stored (no smoothing, whose bias would correlate the two sides), with the point estimate
    // above.
    const BrdfTable table = smooth_or_stored.lookup() == TableLookup::Facets
                                ? smooth_or_stored
                                : BrdfTable(smooth_or_stored.data(), "table", TableLookup::Facets);
    const TableData& d = table.data();
    PointEstimate ea, eb;
    // The pairs to compare: every two sampled incidence directions, and each with the other's
    // mirror side. An isotropic table is the same at every azimuth, so a pair turned about the
    // normal is the same pair: there only the first direction's stored azimuth is taken.
    struct Pair {
        Vec3 a, b;
    };
    std::vector<Pair> pairs;
    std::vector<Vec3> dirs;  // each incidence direction, then its mirror side
    for (const TableIncidence& inc : d.incidences) {
        if (inc.theta_deg <= 0) continue;
        dirs.push_back(direction_deg(inc.theta_deg, inc.phi_deg));
        dirs.push_back(direction_deg(inc.theta_deg, inc.phi_deg + 180.0));
    }
    for (size_t i = 0; i < dirs.size(); i += d.isotropic ? 2 : 1)
        for (size_t j = d.isotropic ? i + 2 : i + 1; j < dirs.size(); ++j)
            pairs.push_back({dirs[i], dirs[j]});
    ZTally z;
    for (const Pair& p : pairs) {
        ea.at(table, p.a, p.b);
        eb.at(table, p.b, p.a);
        z.add(ea.value, eb.value, ea.sigma, eb.sigma);
    }
    ReciprocityCheck c = z.finish();
    return c;
}

ReciprocityCheck check_transmission_reciprocity(const BrdfTable& table) {
    const BrdfTable* back = table.back();
    if (!back || !table.data().has_transmission || !back->data().has_transmission) return {};
    // Light from a above, leaving towards w below, runs backwards from w to a: in the back's frame
    // the incidence flip_side(w) and the exit flip_side(a). The pairs: every front incidence a
    // with every back incidence b (w = flip_side(b)) and its mirror side, so both lookups sit on
    // sampled incidences. Each side's value is what the capture stored for the facet holding the
    // direction (no smoothing, whose bias would correlate neighbouring pairs). A facet average
    // stands for the point only up to the BSDF's variation inside the facet, and the two sides'
    // facets are different cells: that variation, estimated by how far the continuous
    // reconstruction departs from the facet's average at the point, joins the standard error.
    const auto with = [](const BrdfTable& t, TableLookup lookup) {
        return t.lookup() == lookup ? t : BrdfTable(t.data(), "table", lookup);
    };
    const BrdfTable front_f = with(table, TableLookup::Facets), back_f = with(*back, TableLookup::Facets);
    const BrdfTable front_c = with(table, TableLookup::Continuous),
                    back_c = with(*back, TableLookup::Continuous);
    const auto estimate = [](const BrdfTable& facets, const BrdfTable& continuous, const Vec3& wi,
                             const Vec3& wo, Spectrum& value, Spectrum& sigma) {
        value = facets.f_transmission(wi, wo);
        sigma = facets.f_transmission_stderr(wi, wo);
        const Spectrum c = continuous.f_transmission(wi, wo);
        for (int l = 0; l < value.n; ++l)
            sigma[l] = std::hypot(sigma[l], c[l] - value[l]);
    };
    ZTally z;
    Spectrum fa, fb, sa, sb;
    for (const TableIncidence& fi : table.data().incidences) {
        const Vec3 a = direction_deg(fi.theta_deg, fi.phi_deg);
        for (const TableIncidence& bi : back->data().incidences)
            for (double turn : {0.0, 180.0}) {
                if (turn > 0 && bi.theta_deg <= 0) continue;
                const Vec3 b = direction_deg(bi.theta_deg, bi.phi_deg + turn);
                estimate(front_f, front_c, a, flip_side(b), fa, sa);
                estimate(back_f, back_c, b, flip_side(a), fb, sb);
                z.add(fa, fb, sa, sb);
            }
    }
    ReciprocityCheck c = z.finish();
    c.judge_pooled = true;
    return c;
}

}  // namespace folio
