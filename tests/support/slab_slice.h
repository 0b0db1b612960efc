#pragma once
// A table of the clear slab (n 1.5) on the white backing against its closed form along an
// in-plane slice: the largest step of f between exits 0.5 deg apart beyond the closed form's own
// change there (a reconstruction constant over each facet jumps at every facet edge; a
// continuous one changes only as the truth does). The facet holding the mirror spike (a delta
// in the closed form) is left out.
#include <cmath>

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
    double at_deg = 0;  ///< its exit a (deg; + mirror side), b = a + 0.5
};

/// The largest step of the slice at theta_i (deg, phi_i 0) over exits -85 ... 85 deg, of the
/// table's lookup or (baked not null) of its bake.
inline SliceStep largest_slice_step(const BrdfTable& t, double theta_i_deg,
                                    const theory::ClearSlabOnWhite& slab, const BakedTable* baked = nullptr) {
    const Vec3 wi = direction_deg(theta_i_deg, 0);
    const auto truth = [&](const Vec3& wo) {
        return slab.diffuse_brdf(theta_of(wi), theta_of(wo), Polarization::Unpolarized);
    };
    SliceStep worst;
    for (double e = -85; e < 85; e += 0.5) {
        const Vec3 a = in_plane_exit_direction(0, e), b = in_plane_exit_direction(0, e + 0.5);
        if (in_mirror_facet(t, wi, a) || in_mirror_facet(t, wi, b)) continue;
        const double fa = baked ? baked->f(wi, a)[0] : t.f(wi, a)[0];
        const double fb = baked ? baked->f(wi, b)[0] : t.f(wi, b)[0], ca = truth(a), cb = truth(b);
        const double step = std::fabs(fb - fa) / ca - std::fabs(cb - ca) / ca;
        if (step > worst.step) worst = {step, e};
    }
    return worst;
}

}  // namespace folio::test
