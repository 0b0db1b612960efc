// capture.stop_when: a capture that stops each incidence once its facets' relative errors reach
// target_rel_error (median or 90th percentile), checked against the fixed-count capture it
// shortens -- the same rays chunk by chunk, so a target never reached gives that table byte for
// byte -- and against its own report.
#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/gbrdf_format.h"
#include "folio/model/json_reader.h"
#include "folio/model/model_spec.h"
#include "folio/run/simulate.h"

namespace folio {
namespace {

ModelSpec slab(const std::string& stop, double target) {
    ModelSpec m = load_model(std::string(FOLIO_SOURCE_DIR) + "/assets/models/slab-on-white.model.json");
    m.capture.stop_when = stop == "median" ? StopWhen::Median
                          : stop == "p90"  ? StopWhen::P90
                                           : StopWhen::Rays;
    m.capture.target_rel_error = target;
    return m;
}

Report run(const ModelSpec& m, int threads = 2) {
    SimOptions o;
    o.rays = 60000;
    o.threads = threads;
    o.capture_table = true;
    return simulate(m, o);
}

TEST(AdaptiveStop, ATargetNeverReachedGivesTheFixedCountsTableByteForByte) {
    const Report fixed = run(slab("rays", 0.05));
    const Report never = run(slab("p90", 0.05), 1);  // the p90 of this slab stays above 0.15
    for (const IncidenceResult& r : never.incidences)
        EXPECT_FALSE(r.reached_target);
    EXPECT_EQ(encode_gbrdf(*never.table), encode_gbrdf(*fixed.table));
    EXPECT_EQ(never.stop_when, "p90");
}

TEST(AdaptiveStop, EachIncidenceStopsAtItsTargetAndSaysSo) {
    const Report fixed = run(slab("rays", 0.08));
    const Report r = run(slab("median", 0.08));
    ASSERT_EQ(r.incidences.size(), fixed.incidences.size());
    for (size_t k = 0; k < r.incidences.size(); ++k) {
        const IncidenceResult& a = r.incidences[k];
        std::printf("theta %.0f: %lld rays, median facet error %.4f (fixed 60000 rays: %.4f)\n",
                    a.incidence.theta_deg, static_cast<long long>(a.tally.rays()), a.facet_rel_stderr_median,
                    fixed.incidences[k].facet_rel_stderr_median);
        EXPECT_TRUE(a.reached_target);
        EXPECT_LE(a.facet_rel_stderr_median, 0.08);
        EXPECT_LT(a.tally.rays(), 60000);
        EXPECT_EQ(a.tally.rays() % 4096, 0);  // whole chunks: the first rays of the fixed capture
        EXPECT_GT(a.facet_rel_stderr_median, fixed.incidences[k].facet_rel_stderr_median);
        // The slab over the white backing returns everything: the albedo stays 1.
        EXPECT_NEAR(a.reflectance[0].mean, 1.0, 1e-9);
    }
    EXPECT_LT(r.rays, fixed.rays);
}

TEST(AdaptiveStop, TheModelKeyIsParsedAndCheckedByName) {
    const std::string base = R"({"name": "s", "light": {"wavelengths_nm": [550]},
        "incidence": {"theta_deg": [0], "phi_deg": [0]}, "rays_per_incidence": 1000,
        "sample": {"tile_um": [10, 10], "backing": "white", "components": [
          {"type": "layers", "count": 1, "material": "cellulose", "thickness_um": 5}]},
        "materials": {"cellulose": {"ior": 1.5}}, "capture": {"stop_when": )";
    EXPECT_EQ(parse_model(parse_json_text(base + "\"p90\"}}", "m.json"), "m.json").capture.stop_when,
              StopWhen::P90);
    EXPECT_EQ(parse_model(parse_json_text(base + "\"median\"}}", "m.json"), "m.json").capture.stop_when,
              StopWhen::Median);
    try {
        parse_model(parse_json_text(base + "\"soon\"}}", "m.json"), "m.json");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("stop_when"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("expected \"rays\", \"median\" or \"p90\", got \"soon\""),
                  std::string::npos)
            << e.what();
    }
}

// capture.pilot_rays sets the pilot apart from the main pass's count: the pilot decides how far
// the dome refines (a stronger one resolves smaller differences), and its rays are the
// report's; 0 keeps the default.
TEST(AdaptiveStop, ThePilotCanBeSetApartFromTheCap) {
    ModelSpec m = slab("median", 0.05);
    m.capture.stop_when = StopWhen::Rays;
    SimOptions o;
    o.rays = 400000;  // enough main-pass rays that the children a pilot tells apart can be resolved
    o.threads = 2;
    o.capture_table = true;
    m.capture.pilot_rays = 8192;
    const Report small = simulate(m, o);
    m.capture.pilot_rays = 200000;
    const Report large = simulate(m, o);
    m.capture.pilot_rays = 0;
    const Report fallback = simulate(m, o);
    EXPECT_EQ(small.pilot_rays_per_incidence, 8192);
    EXPECT_EQ(large.pilot_rays_per_incidence, 200000);
    EXPECT_EQ(fallback.pilot_rays_per_incidence, 40000);  // a tenth of the rays
    std::printf("reflection facets: pilot 8192: %d, 40 000: %d, 200 000: %d\n",
                small.table->reflection.dome.leaf_count(), fallback.table->reflection.dome.leaf_count(),
                large.table->reflection.dome.leaf_count());
    // Which way depends on the sheet: on this slab a weak pilot splits a few facets on noise
    // (measured 350, 347, 338); on newsprint-45 a 500 000-ray pilot resolved 1 925 facets where
    // 24 000 rays resolved 320 (docs/grades.md).
    EXPECT_NE(small.table->reflection.dome.leaf_count(), large.table->reflection.dome.leaf_count());
    // Parsed from the model file and checked by name.
    const std::string base = R"({"name": "s", "light": {"wavelengths_nm": [550]},
        "incidence": {"theta_deg": [0], "phi_deg": [0]}, "rays_per_incidence": 1000,
        "sample": {"tile_um": [10, 10], "backing": "white", "components": [
          {"type": "layers", "count": 1, "material": "cellulose", "thickness_um": 5}]},
        "materials": {"cellulose": {"ior": 1.5}}, "capture": {"pilot_rays": )";
    EXPECT_EQ(parse_model(parse_json_text(base + "30000}}", "m.json"), "m.json").capture.pilot_rays, 30000);
    try {
        parse_model(parse_json_text(base + "0}}", "m.json"), "m.json");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pilot_rays"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace folio
