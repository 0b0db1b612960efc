// Full planes met in closed form: the next plane up or down, its media, t_max, level and
// nearly level rays, the tolerance for a point rounded past its plane, and hundreds of planes
// against a search of every plane.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/geometry/plane_stack.h"
#include "folio/rng.h"

namespace folio {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

PlaneStack three_planes(double tolerance_um = 0) {
    PlaneStack s(tolerance_um);
    s.add({5.0, 3, 0, -1});  // any order
    s.add({1.0, 0, 1, 2});
    s.add({2.0, 1, 3, -1});
    return s;
}

TEST(PlaneStack, NextPlaneUpAndDownWithItsMedia) {
    const PlaneStack s = three_planes();
    SurfaceHit h;
    ASSERT_TRUE(s.next_hit({0, 0, 1.5}, {0.6, 0, 0.8}, kInf, h));
    EXPECT_DOUBLE_EQ(h.t, 0.5 / 0.8);
    EXPECT_EQ(h.normal.z, 1.0);
    EXPECT_EQ(h.back, 1);  // below z = 2
    EXPECT_EQ(h.front, 3);
    EXPECT_EQ(h.film, -1);
    ASSERT_TRUE(s.next_hit({0, 0, 1.5}, {0, 0.6, -0.8}, kInf, h));
    EXPECT_DOUBLE_EQ(h.t, 0.5 / 0.8);
    EXPECT_EQ(h.back, 0);
    EXPECT_EQ(h.front, 1);
    EXPECT_EQ(h.film, 2);
}

TEST(PlaneStack, NothingBeyondTMaxAboveTheTopOrBelowTheBottom) {
    const PlaneStack s = three_planes();
    SurfaceHit h;
    EXPECT_FALSE(s.next_hit({0, 0, 1.5}, {0, 0, 1}, 0.49, h));
    EXPECT_TRUE(s.next_hit({0, 0, 1.5}, {0, 0, 1}, 0.5, h));
    EXPECT_FALSE(s.next_hit({0, 0, 6}, {0, 0, 1}, kInf, h));
    EXPECT_FALSE(s.next_hit({0, 0, 0.5}, {0, 0, -1}, kInf, h));
    EXPECT_FALSE(PlaneStack().next_hit({0, 0, 0.5}, {0, 0, 1}, kInf, h));
}

TEST(PlaneStack, LevelAndNearlyLevelRaysMeetNothingInfinite) {
    const PlaneStack s = three_planes();
    SurfaceHit h;
    EXPECT_FALSE(s.next_hit({0, 0, 1.5}, {1, 0, 0}, kInf, h));
    EXPECT_FALSE(s.next_hit({0, 0, 1.5}, {1, 0, -0.0}, kInf, h));
    // d.z = 1e-310 (subnormal): the plane lies at an infinite distance, so none is met.
    EXPECT_FALSE(s.next_hit({0, 0, 1.5}, {1, 0, 1e-310}, kInf, h));
    // Grazing but finite: met far away, exactly.
    ASSERT_TRUE(s.next_hit({0, 0, 1.5}, {1, 0, 1e-9}, kInf, h));
    EXPECT_DOUBLE_EQ(h.t, 0.5e9);
}

TEST(PlaneStack, APointRoundedPastItsPlaneStillMeetsIt) {
    const double tolerance = 1e-6;
    const PlaneStack s = three_planes(tolerance);
    SurfaceHit h;
    // A few ulps above z = 2, still going up: it has not crossed yet.
    ASSERT_TRUE(s.next_hit({0, 0, std::nextafter(std::nextafter(2.0, 3.0), 3.0)}, {0, 0, 1}, kInf, h));
    EXPECT_EQ(h.t, 0.0);
    EXPECT_EQ(h.back, 1);
    // Moved a whole offset (far more than the tolerance) off z = 2 after reflecting down: the
    // plane is behind it, z = 1 is next.
    ASSERT_TRUE(s.next_hit({0, 0, 2 - 64 * tolerance}, {0, 0, -1}, kInf, h));
    EXPECT_DOUBLE_EQ(h.t, 1 - 64 * tolerance);
    EXPECT_EQ(h.front, 1);
    EXPECT_EQ(h.back, 0);
}

TEST(PlaneStack, TwoPlanesAtOneHeightAreRefused) {
    PlaneStack s;
    s.add({1.0, 0, 1, -1});
    EXPECT_THROW(s.add({1.0, 1, 0, -1}), Error);
}

// 500 walls (1000 planes, the stiffest stacks users build): the plane found is the nearest of
// all planes the ray meets, for random origins and directions.
TEST(PlaneStack, HundredsOfPlanesAgreeWithASearchOfEveryPlane) {
    PlaneStack s;
    for (int k = 0; k < 1000; ++k)
        s.add({0.5 + 3.7 * k, k % 2, (k + 1) % 2, -1});
    Rng rng(3);
    for (int n = 0; n < 20000; ++n) {
        const Vec3 o{0, 0, rng.uniform() * 3800 - 10};
        const double z = 2 * rng.uniform() - 1;
        const Vec3 d{std::sqrt(1 - z * z), 0, z};
        double best = kInf;
        int best_k = -1;
        for (int k = 0; k < 1000; ++k) {
            const double t = (s.planes()[static_cast<size_t>(k)].z_um - o.z) / d.z;
            if (t > 0 && t < best) best = t, best_k = k;
        }
        SurfaceHit h;
        const bool got = s.next_hit(o, d, kInf, h);
        ASSERT_EQ(got, best_k >= 0) << "origin z " << o.z << ", d.z " << d.z;
        if (!got) continue;
        EXPECT_DOUBLE_EQ(h.t, best);
        EXPECT_EQ(h.back, best_k % 2);
    }
}

}  // namespace
}  // namespace folio
