// folio-table check's reciprocity test judges |f(a,b) - f(b,a)| by the values' standard errors:
// captured tables of reciprocal BRDFs pass, a table made non-reciprocal on purpose fails.
#include "folio/table_check.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "support/analytic_table.h"

namespace folio {
namespace {

TEST(TableCheck, BinomialTailIsExact) {
    EXPECT_NEAR(binomial_upper_tail(0, 10, 0.3), 1.0, 1e-15);
    EXPECT_NEAR(binomial_upper_tail(10, 10, 0.5), 1.0 / 1024, 1e-15);
    EXPECT_NEAR(binomial_upper_tail(1, 3, 0.5), 7.0 / 8, 1e-15);
    EXPECT_NEAR(binomial_upper_tail(2, 5, 0.1), 1 - std::pow(0.9, 5) - 5 * 0.1 * std::pow(0.9, 4), 1e-14);
    EXPECT_EQ(binomial_upper_tail(11, 10, 0.5), 0.0);
}

TEST(TableCheck, CapturedReciprocalBrdfsPass) {
    for (int64_t rays : {20000, 200000}) {
        for (double alpha : {0.1, 0.25, 0.5}) {
            const BrdfTable t(
                test::capture_analytic({0.3, 0.4, alpha, alpha}, {0, 15, 30, 45, 60, 75, 85}, {0}, rays, 5));
            const ReciprocityCheck r = check_reciprocity(t);
            std::printf(
                "alpha %.2f, %lld rays: %zu of %zu beyond 4 sigma, largest %.1f, p %.3g, median %.3f\n",
                alpha, static_cast<long long>(rays), r.beyond_4_sigma, r.pairs, r.largest_z, r.p_value,
                r.median_relative_deviation);
            EXPECT_TRUE(r.passed());
        }
    }
}

// The same capture with each incidence's values scaled by 1 + beta sin(theta_i): f(a, b) and
// f(b, a) then differ by the ratio of the factors, as a simulator that mishandled the light's
// entry angle would make them.
TEST(TableCheck, ANonReciprocalTableFails) {
    const TableData captured =
        test::capture_analytic({0.3, 0.4, 0.25, 0.25}, {0, 15, 30, 45, 60, 75, 85}, {0}, 200000, 5);
    for (double beta : {0.1, 0.2, 0.3, 0.5}) {
        TableData broken = captured;
        for (size_t e = 0; e < broken.reflection.entries(); ++e) {
            const double factor =
                1 + beta * std::sin(radians(broken.incidences[broken.reflection.tag[e]].theta_deg));
            broken.reflection.value[e] *= factor;
        }
        const ReciprocityCheck r = check_reciprocity(BrdfTable(broken));
        std::printf("beta %.2f: %zu of %zu beyond 4 sigma, %zu beyond 8, largest %.1f, p %.3g, median %.3f\n",
                    beta, r.beyond_4_sigma, r.pairs, r.beyond_8_sigma, r.largest_z, r.p_value,
                    r.median_relative_deviation);
        if (beta >= 0.5) {  // pairs 15/85 deg apart differ by 27 %
            EXPECT_FALSE(r.passed()) << beta;
        }
    }
}

// The shipped default tables (the matte-coated grade, simulated from both sides at 100 000 rays
// per incidence) pass, as the README says.
TEST(TableCheck, TheShippedTablesPass) {
    for (const char* name : {"paper.gbrdf", "inked.gbrdf"}) {
        const BrdfTable t = BrdfTable::load(std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/" + name);
        const ReciprocityCheck r = check_reciprocity(t);
        EXPECT_TRUE(r.passed()) << name << ": " << r.beyond_4_sigma << " of " << r.pairs << ", largest "
                                << r.largest_z;
        EXPECT_TRUE(check_energy(t).passed()) << name;
    }
}

}  // namespace
}  // namespace folio
