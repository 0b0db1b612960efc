// Running statistics: stable where sum_sq / n - mean^2 loses every digit, merges equal to one
// pass, the zero completion of sparse tallies, and honest error bars where nothing varied.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "folio/rng.h"
#include "folio/running_stats.h"

namespace folio {
namespace {

// Mean 1e8, relative spread 1e-9 (standard deviation 0.1): the textbook formula's two terms
// agree to 18 digits, more than a double holds.
TEST(RunningStats, TinySpreadAroundAHugeMean) {
    Rng rng(1, 2);
    RunningStats s;
    double sum = 0, sum_sq = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double x = 1e8 + 0.1 * (rng.uniform() - 0.5) * std::sqrt(12.0);  // sd 0.1
        s.add(x);
        sum += x;
        sum_sq += x * x;
    }
    const double naive = sum_sq / n - (sum / n) * (sum / n);
    EXPECT_NEAR(s.mean, 1e8, 1e-3);
    EXPECT_NEAR(std::sqrt(s.variance()), 0.1, 0.002) << "naive variance " << naive;
    // The naive form is off by orders of magnitude (often negative): what the tallies used to do.
    EXPECT_GT(std::fabs(naive - 0.01), 0.1);
}

TEST(RunningStats, MergeEqualsOnePassInAnyGrouping) {
    Rng rng(3, 4);
    std::vector<double> x;
    for (int i = 0; i < 10000; ++i)
        x.push_back(5e7 + rng.uniform());
    RunningStats all, a, b, c;
    for (size_t i = 0; i < x.size(); ++i) {
        all.add(x[i]);
        (i < 1234 ? a : i < 7000 ? b : c).add(x[i]);
    }
    RunningStats merged = a;
    merged.merge(b);
    merged.merge(c);
    EXPECT_EQ(merged.n, all.n);
    EXPECT_NEAR(merged.mean, all.mean, 1e-7);
    EXPECT_NEAR(merged.variance(), all.variance(), 1e-7 * all.variance());  // both stable: rounding only
    EXPECT_NEAR(all.variance(), 1.0 / 12, 0.005);
}

// A facet reached by 3 of 10 rays: the zeros of the other 7 are part of the estimate.
TEST(RunningStats, ZeroCompletionIsTheFullSample) {
    RunningStats hits, full;
    for (double v : {2.0, 3.0, 7.0}) {
        hits.add(v);
        full.add(v);
    }
    for (int i = 0; i < 7; ++i)
        full.add(0.0);
    const RunningStats completed = hits.with_zeros(10);
    EXPECT_EQ(completed.n, 10);
    EXPECT_DOUBLE_EQ(completed.mean, full.mean);
    EXPECT_NEAR(completed.variance(), full.variance(), 1e-12);
}

// No variation seen: the error bar is the rule-of-three bound, never 0 or negative.
TEST(RunningStats, NoVariationGivesTheUnseenOutcomeBound) {
    RunningStats ones;
    for (int i = 0; i < 1000; ++i)
        ones.add(1.0);
    const Estimate e = estimate(ones, 1000, 1000);
    EXPECT_DOUBLE_EQ(e.mean, 1.0);
    EXPECT_TRUE(e.bounded);
    EXPECT_NEAR(e.stderr_, 3.0 / 1000, 0.0001);                 // about 3/N
    EXPECT_NEAR(unseen_outcome_bound(1), 0.95, 1e-12);          // one trial: 1 - 0.05
    const Estimate never = estimate(RunningStats{}, 500, 500);  // an event never observed
    EXPECT_EQ(never.mean, 0.0);
    EXPECT_GT(never.stderr_, 0.0);
    EXPECT_TRUE(never.bounded);
    const Estimate one = estimate(ones.with_zeros(0), 1, 1);
    EXPECT_GT(one.stderr_, 0.0);
    const Estimate none = estimate(RunningStats{}, 0, 0);
    EXPECT_GT(none.stderr_, 0.0);
    // With variation the sample standard error is used.
    RunningStats coin;
    for (int i = 0; i < 100; ++i)
        coin.add(i % 2);
    const Estimate c = estimate(coin, 100, 100);
    EXPECT_FALSE(c.bounded);
    EXPECT_NEAR(c.stderr_, std::sqrt(0.25 * 100 / 99 / 100), 1e-12);
}

}  // namespace
}  // namespace folio
