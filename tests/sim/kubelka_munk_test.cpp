#include "folio/theory/kubelka_munk.h"

#include <cmath>

#include <gtest/gtest.h>

#include "folio/error.h"

namespace folio::theory {
namespace {

TEST(KubelkaMunk, InversionRecoversSAndK) {
    for (const KubelkaMunk km : {KubelkaMunk{40, 0.5}, KubelkaMunk{5, 2}, KubelkaMunk{100, 0.01}}) {
        const double x = 0.01;
        const double r0 = km_r0(km, x), rinf = km_r_infinity(km.k / km.s);
        const KubelkaMunk back = km_invert(r0, rinf, x);
        EXPECT_NEAR(back.s / km.s, 1.0, 1e-9);
        EXPECT_NEAR(back.k / km.k, 1.0, 1e-9);
    }
}

TEST(KubelkaMunk, BackingsAndLimits) {
    const KubelkaMunk km{50, 1};
    const double rinf = km_r_infinity(km.k / km.s);
    EXPECT_NEAR(km_reflectance(km, 0.03, rinf), rinf, 1e-14);  // over itself
    EXPECT_NEAR(km_reflectance(km, 10.0, 0.0), rinf, 1e-12);   // thick sheet
    EXPECT_GT(km_reflectance(km, 0.03, 1.0), km_r0(km, 0.03));
    EXPECT_NEAR(km_opacity(km_r0(km, 10.0), rinf), 1.0, 1e-12);
    // Energy: R0 + T + A = 1 with T from the closed form; k -> 0 is continuous.
    const KubelkaMunk weak{50, 1e-9}, none{50, 0};
    EXPECT_NEAR(km_r0(weak, 0.03), km_r0(none, 0.03), 1e-6);
    EXPECT_NEAR(km_r0(none, 0.03) + km_transmittance(none, 0.03), 1.0, 1e-14);
    EXPECT_NEAR(km_transmittance(weak, 0.03), km_transmittance(none, 0.03), 1e-6);
    EXPECT_THROW(km_invert(0.5, 0.4, 1.0), Error);
}

}  // namespace
}  // namespace folio::theory
