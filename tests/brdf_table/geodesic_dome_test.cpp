#include "folio/geodesic_dome.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "folio/conventions.h"

namespace folio {
namespace {

TEST(GeodesicDome, SolidAnglesCoverTheSphere) {
    for (int depth = 0; depth <= 4; ++depth) {
        const GeodesicDome dome(depth);
        EXPECT_EQ(dome.leaf_count(), 20 * (1 << (2 * depth)));
        double total = 0;
        for (int32_t i = 0; i < dome.leaf_count(); ++i)
            total += dome.solid_angle(i);
        EXPECT_NEAR(total, 4 * kPi, 1e-9) << "depth " << depth;
    }
}

TEST(GeodesicDome, SphericalTriangleOctant) {
    // One octant of the sphere: solid angle pi/2.
    EXPECT_NEAR(spherical_triangle_solid_angle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}), kPi / 2, 1e-14);
}

TEST(GeodesicDome, LocateFindsTheFacetHoldingTheDirection) {
    const GeodesicDome dome(3);
    for (int32_t i = 0; i < dome.leaf_count(); ++i)
        EXPECT_EQ(dome.locate(dome.centre(i)), i);
    std::mt19937_64 gen(3);
    std::normal_distribution<double> n;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 w = normalize(Vec3{n(gen), n(gen), n(gen)});
        const GeodesicDome::Node& f = dome.leaf(dome.locate(w));
        EXPECT_GE(dot(cross(f.v[0], f.v[1]), w), -1e-12);
        EXPECT_GE(dot(cross(f.v[1], f.v[2]), w), -1e-12);
        EXPECT_GE(dot(cross(f.v[2], f.v[0]), w), -1e-12);
    }
}

// With a hint the answer is the same leaf as without one, for hints that hold the direction,
// hints that do not, and no hint, on an unevenly refined dome.
TEST(GeodesicDome, LocateWithAHintAgreesWithoutOne) {
    GeodesicDome dome(2);
    std::mt19937_64 gen(5);
    std::normal_distribution<double> n;
    for (int round = 0; round < 3; ++round) {
        const std::vector<int32_t> nodes = dome.leaves();
        for (int32_t node : nodes)
            if (std::uniform_real_distribution<double>(0, 1)(gen) < 0.3) dome.split(node);
    }
    dome.renumber_leaves_depth_first();
    for (int k = 0; k < 20000; ++k) {
        const Vec3 w = normalize(Vec3{n(gen), n(gen), n(gen)});
        const Vec3 near = normalize(w + Vec3{n(gen), n(gen), n(gen)} * 0.02);
        const int32_t leaf = dome.locate(w);
        EXPECT_EQ(dome.locate(w, dome.locate(near)), leaf);
        EXPECT_EQ(dome.locate(w, leaf), leaf);
        EXPECT_EQ(dome.locate(w, -1), leaf);
    }
}

TEST(GeodesicDome, PolesAxesAndHorizonLocate) {
    const GeodesicDome dome(4);
    for (const Vec3& w : {Vec3{0, 0, 1}, Vec3{0, 0, -1}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{-1, 0, 0},
                          direction_deg(89.9999, 0), direction_deg(90, 45)}) {
        const int32_t leaf = dome.locate(w);
        ASSERT_GE(leaf, 0);
        ASSERT_LT(leaf, dome.leaf_count());
    }
}

}  // namespace
}  // namespace folio
