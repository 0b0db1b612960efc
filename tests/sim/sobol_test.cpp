// The Owen-scrambled Sobol' points (sobol.h): the net property that makes them worth using, kept
// by the scramble, and uniform coordinates (what keeps every estimate unbiased).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "folio/sobol.h"

namespace folio {
namespace {

// The number of the first 2^m points in each dyadic box of shape 2^-a x 2^-(m-a) of dimensions
// (d0, d1); a (t, m, 2)-net puts exactly 2^t points in each box of area 2^(t-m).
bool is_net(const OwenSobol& q, int d0, int d1, int m, int t) {
    const uint32_t n = 1u << m;
    for (int a = 0; a <= m - t; ++a) {
        const int b = m - t - a;
        std::vector<int> count(size_t{1} << (m - t), 0);
        for (uint32_t i = 0; i < n; ++i) {
            const auto x = static_cast<uint32_t>(q.at(i, d0) * std::ldexp(1.0, a));
            const auto y = static_cast<uint32_t>(q.at(i, d1) * std::ldexp(1.0, b));
            ++count[(x << b) | y];
        }
        for (int c : count)
            if (c != (1 << t)) return false;
    }
    return true;
}

TEST(OwenSobol, FirstTwoDimensionsAreZeroMTwoNetsScrambledOrNot) {
    for (uint64_t seed : {0ull, 1ull, 12345ull})
        for (int m = 1; m <= 10; ++m)
            EXPECT_TRUE(is_net(OwenSobol(seed), 0, 1, m, 0)) << "seed " << seed << " m " << m;
}

TEST(OwenSobol, EveryDimensionStratifiesAlone) {
    // Each one-dimensional projection of the first 2^m points: one point per interval of 2^-m.
    const OwenSobol q(7);
    for (int d = 0; d < OwenSobol::kDimensions; ++d) {
        std::set<uint32_t> cells;
        for (uint32_t i = 0; i < 256; ++i)
            cells.insert(static_cast<uint32_t>(q.at(i, d) * 256));
        EXPECT_EQ(cells.size(), 256u) << "dimension " << d;
    }
}

TEST(OwenSobol, PairsOfLaterDimensionsAreNetsOfSmallT) {
    // Joe and Kuo chose their numbers for good two-dimensional projections; among the first
    // eight dimensions every pair is a (t, m, 2)-net with t <= 3 (a wrong direction number
    // shows up as a pair with no such t).
    const OwenSobol q(3);
    for (int d0 = 0; d0 < OwenSobol::kDimensions; ++d0)
        for (int d1 = d0 + 1; d1 < OwenSobol::kDimensions; ++d1) {
            bool any = false;
            for (int t = 0; t <= 3 && !any; ++t)
                any = is_net(q, d0, d1, 10, t);
            EXPECT_TRUE(any) << "dimensions " << d0 << ", " << d1;
        }
}

TEST(OwenSobol, ScrambledCoordinatesAreUniformOverRandomisations) {
    // Point i over many scrambles: the mean of x is 1/2 and of x^2 is 1/3 (each scrambled point
    // is uniform), for a point of the net's middle and one far along it.
    for (uint32_t i : {5u, 1000u}) {
        double s1 = 0, s2 = 0;
        const int n = 200000;
        for (int r = 0; r < n; ++r) {
            const double x = OwenSobol(static_cast<uint64_t>(r)).at(i, 2);
            s1 += x;
            s2 += x * x;
        }
        // Standard errors sqrt(1/12 / n) = 6.5e-4 and sqrt(4/45 / n) = 6.7e-4.
        EXPECT_NEAR(s1 / n, 0.5, 4 * 6.5e-4) << "point " << i;
        EXPECT_NEAR(s2 / n, 1.0 / 3.0, 4 * 6.7e-4) << "point " << i;
    }
}

TEST(OwenSobol, DifferentSeedsGiveDifferentPoints) {
    EXPECT_NE(OwenSobol(1).at(3, 0), OwenSobol(2).at(3, 0));
    EXPECT_EQ(OwenSobol(1).at(3, 0), OwenSobol(1).at(3, 0));
}

}  // namespace
}  // namespace folio
