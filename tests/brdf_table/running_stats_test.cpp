// Running statistics: stable where sum_sq / n - mean^2 loses every digit, merges equal to one
// pass, the zero completion of sparse tallies, honest error bars where nothing varied, and the
// standard errors of batch means.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "folio/batch_means.h"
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

// Three batches of one sample each, 1, 2 and 3: the batch means' sample variance is 1, so the
// standard error of their mean 2 is sqrt(1 / 3).
TEST(BatchMeans, EqualBatchesGiveTheSampleVarianceOfTheirMeans) {
    BatchSums s;
    BatchCount c;
    for (double x : {1.0, 2.0, 3.0}) {
        s.s2 += x * x;
        s.sn += x;
        c.batches += 1;
        c.n2 += 1;
    }
    EXPECT_NEAR(batch_stderr(6.0, 3, s, c), std::sqrt(1.0 / 3.0), 1e-12);
    // Unequal batches, the ratio form by hand: sums {4, 1} of {3, 1} samples.
    BatchSums u{4.0 * 4 + 1.0 * 1, 4.0 * 3 + 1.0 * 1};
    BatchCount uc{2, 3.0 * 3 + 1.0 * 1};
    const double mu = 5.0 / 4.0;
    const double spread = (4 - mu * 3) * (4 - mu * 3) + (1 - mu * 1) * (1 - mu * 1);
    EXPECT_NEAR(batch_stderr(5.0, 4, u, uc), std::sqrt(2.0 * spread) / 4.0, 1e-12);
}

TEST(BatchMeans, BelowTwoBatchesTheErrorIsTheUnseenOutcomeBound) {
    RunningStats st;
    for (int i = 0; i < 10; ++i)
        st.add(0.5);
    const Estimate e = batch_estimate(st, 20, 20, BatchSums{25, 50}, BatchCount{1, 400});
    EXPECT_DOUBLE_EQ(e.mean, 0.25);
    EXPECT_TRUE(e.bounded);
    EXPECT_DOUBLE_EQ(e.stderr_, unseen_outcome_bound(20));
}

// Batches of independent samples: the batch error agrees with the error of single samples
// (both estimate the same variance; 4000 batches of 8 known to about 1 %).
TEST(BatchMeans, IndependentSamplesAgreeWithTheErrorOfSingleSamples) {
    Rng rng(5);
    RunningStats all;
    BatchSums s;
    BatchCount c;
    for (int b = 0; b < 4000; ++b) {
        double sum = 0;
        for (int k = 0; k < 8; ++k) {
            const double x = rng.uniform() < 0.3 ? rng.uniform() : 0.0;
            all.add(x);
            sum += x;
        }
        s.s2 += sum * sum;
        s.sn += sum * 8;
        c.batches += 1;
        c.n2 += 64;
    }
    const double single = std::sqrt(all.variance() / static_cast<double>(all.n));
    EXPECT_NEAR(batch_stderr(all.sum(), all.n, s, c) / single, 1.0, 0.05);
}

}  // namespace
}  // namespace folio
