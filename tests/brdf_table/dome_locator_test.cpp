#include "folio/dome_locator.h"

#include <random>

#include <gtest/gtest.h>

#include "support/uneven_dome.h"

namespace {

using namespace folio;

// The locator answers exactly as the dome: for random directions, for directions a hair away
// from every leaf's edges and corners (where a grid cell's start node may not hold them), on
// the poles and axes, with and without a hint -- on a dome refined unevenly to depth 5 and on a
// coarse grid whose cells straddle many leaves.
TEST(DomeLocator, AgreesWithTheDomeEverywhere) {
    const GeodesicDome dome = test::uneven_dome(7);
    for (int side : {3, 128}) {
        const DomeLocator locator(dome, side);
        std::mt19937_64 gen(11);
        std::normal_distribution<double> n;
        std::vector<Vec3> probes = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
        for (int k = 0; k < 20000; ++k)
            probes.push_back(normalize(Vec3{n(gen), n(gen), n(gen)}));
        for (int32_t l = 0; l < dome.leaf_count(); ++l) {
            const auto& v = dome.leaf(l).v;
            const Vec3 c = dome.centre(l);
            for (const Vec3& corner : v)
                probes.push_back(normalize(corner + (c - corner) * 1e-9));
            for (size_t e = 0; e < 3; ++e)
                probes.push_back(normalize(v[e] + v[(e + 1) % 3] + (c - v[e]) * 1e-12));
        }
        size_t mismatches = 0;
        int32_t hint = -1;
        for (const Vec3& w : probes) {
            const int32_t leaf = dome.locate(w);
            mismatches += locator.locate(w) != leaf;
            // Any hint, right or wrong, gives the same leaf for directions strictly inside one.
            if (locator.inside(leaf, w)) mismatches += locator.locate(w, hint) != leaf;
            hint = leaf;
        }
        EXPECT_EQ(mismatches, 0u) << side << " cells per side, " << probes.size() << " probes";
    }
}

}  // namespace
