#pragma once
// A table of the clear slab (n 1.5) on the white backing against its closed form at the query
// itself: on a grid of exits at one incidence (exit_grid), and along an in-plane slice: the largest step of f
// between exits 0.5 deg apart beyond the closed form's own change there (a reconstruction constant over each
// facet jumps at every facet edge; a continuous one changes only as the truth does). The facet holding the
// mirror spike (a delta in the closed form) is left out.
#include <algorithm>
#include <cmath>
#include <functional>

#include "folio/baked_table.h"
#include "folio/brdf_table.h"
#include "folio/conventions.h"
#include "folio/theory/clear_slab.h"

namespace folio::test {

/// Whether the table looks wo up in the facet of the query's mirror direction (for the reciprocal
/// lookup, that of either pair): there it holds the spike.
inline bool in_mirror_facet(const BrdfTable& t, const Vec3& wi, const Vec3& wo) {
    const GeodesicDome& dome = t.data().reflection.dome;
    const int32_t mirror = dome.locate({0, 0, 1});
    if (dome.locate(t.dome_direction(wi, wo)) == mirror) return true;
    return t.lookup() == TableLookup::Reciprocal && dome.locate(t.dome_direction(wo, wi)) == mirror;
}

struct SliceStep {
    double step = 0;    ///< the largest |f(b) - f(a)| / c(a) - |c(b) - c(a)| / c(a)
    double at_deg = 0;  ///< its exit a (deg; + mirror side), b = a + the spacing
};

/// The largest step of the slice at theta_i (deg, phi_i 0) over exits -85 ... 85 deg, between
/// exits spacing_deg apart, of the table's lookup or (baked not null) of its bake. Of a continuous
/// reconstruction it shrinks with the spacing; a jump stays.
inline SliceStep largest_slice_step(const BrdfTable& t, double theta_i_deg,
                                    const theory::ClearSlabOnWhite& slab, const BakedTable* baked = nullptr,
                                    double spacing_deg = 0.5) {
    const Vec3 wi = direction_deg(theta_i_deg, 0);
    const auto truth = [&](const Vec3& wo) {
        return slab.diffuse_brdf(theta_of(wi), theta_of(wo), Polarization::Unpolarized);
    };
    SliceStep worst;
    const int steps = static_cast<int>(std::lround(170 / spacing_deg));
    for (int i = 0; i < steps; ++i) {
        const double e = -85 + 170.0 * i / steps;
        const Vec3 a = in_plane_exit_direction(0, e), b = in_plane_exit_direction(0, e + spacing_deg);
        if (in_mirror_facet(t, wi, a) || in_mirror_facet(t, wi, b)) continue;
        const double fa = baked ? baked->f(wi, a)[0] : t.f(wi, a)[0];
        const double fb = baked ? baked->f(wi, b)[0] : t.f(wi, b)[0], ca = truth(a), cb = truth(b);
        const double step = std::fabs(fb - fa) / ca - std::fabs(cb - ca) / ca;
        if (step > worst.step) worst = {step, e};
    }
    return worst;
}

/// Values against the closed form: the relative errors, and how many lie outside 4 sigma + 3 %
/// of it, sigma the table's own standard error there.
struct ClosedFormErrors {
    int n = 0, outside = 0;
    double max_rel = 0, sum_rel2 = 0;
    Vec3 worst;  ///< the exit of the largest relative error
    /// Adds f (sigma) against truth at exit wo; returns whether it lies outside.
    bool add(double f, double sigma, double truth, const Vec3& wo = {}) {
        const double rel = std::fabs(f - truth) / truth;
        if (rel > max_rel) worst = wo;
        max_rel = std::max(max_rel, rel);
        sum_rel2 += rel * rel;
        ++n;
        const bool out = std::fabs(f - truth) > 4 * sigma + 0.03 * truth;
        outside += out;
        return out;
    }
    double rms() const { return n ? std::sqrt(sum_rel2 / n) : 0.0; }
};

/// The grid of exits at one incidence against the closed form there: theta_o 0-85 deg in 5 deg
/// steps at phi_o 0, 90 and 180 deg (the plane of incidence on both sides and across it), the
/// mirror facet left out.

/// `outside` (if given) is called with each value outside: the exit, f, sigma and the closed form.
inline ClosedFormErrors
exit_grid(const BrdfTable& t, double theta_i_deg, const theory::ClearSlabOnWhite& slab,
          const BakedTable* baked = nullptr,
          const std::function<void(const Vec3&, double, double, double)>& outside = {}) {
    ClosedFormErrors e;
    const Vec3 wi = direction_deg(theta_i_deg, 0);
    for (double phi_o : {0.0, 90.0, 180.0})
        for (double theta_o = 0; theta_o <= 85; theta_o += 5) {
            const Vec3 wo = direction_deg(theta_o, phi_o);
            if (in_mirror_facet(t, wi, wo)) continue;
            const double f = baked ? baked->f(wi, wo)[0] : t.f(wi, wo)[0], sigma = t.f_stderr(wi, wo)[0];
            const double truth = slab.diffuse_brdf(theta_of(wi), theta_of(wo), Polarization::Unpolarized);
            if (e.add(f, sigma, truth, wo) && outside) outside(wo, f, sigma, truth);
        }
    return e;
}

}  // namespace folio::test
