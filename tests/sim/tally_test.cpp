// An incidence's tally in batches (IncidenceTally::start_batches): the same estimates however
// its closed batches are grouped and merged, through a save and load, and the plain tally's
// estimates where the batches are single rays.
#include <gtest/gtest.h>

#include "folio/capture/tally.h"
#include "folio/rng.h"

namespace folio {
namespace {

PathOutcome random_outcome(Rng& rng, int wavelengths) {
    PathOutcome o;
    const double u = rng.uniform();
    o.kind = u < 0.4    ? ExitKind::Top
             : u < 0.7  ? ExitKind::Bottom
             : u < 0.72 ? ExitKind::Lost
                        : ExitKind::Absorbed;
    o.first_wavelength = 0;
    o.wavelength_count = wavelengths;
    for (int i = 0; i < wavelengths; ++i)
        o.weight[static_cast<size_t>(i)] = o.kind == ExitKind::Absorbed ? 0.0 : rng.uniform();
    o.segments = 3;
    return o;
}

TEST(IncidenceTally, BatchesMergeToTheSameEstimatesInAnyGrouping) {
    const int W = 3;
    Rng rng(11);
    std::vector<PathOutcome> rays;
    for (int i = 0; i < 4000; ++i)
        rays.push_back(random_outcome(rng, W));
    // One tally closing a batch every 16 rays, against chunks of 400 rays (each its own tally,
    // its batches closed at the same rays) merged in two groups, one of them saved and loaded.
    IncidenceTally one(W);
    one.start_batches();
    IncidenceTally a(W), b(W);
    for (int c = 0; c < 10; ++c) {
        IncidenceTally chunk(W);
        chunk.start_batches();
        for (int k = 0; k < 400; ++k) {
            const int i = 400 * c + k;
            one.add(rays[static_cast<size_t>(i)]);
            chunk.add(rays[static_cast<size_t>(i)]);
            if ((i + 1) % 16 == 0) {
                one.close_batch();
                chunk.close_batch();
            }
        }
        chunk.close_batch();
        (c < 5 ? a : b).merge(chunk);
    }
    std::vector<uint8_t> bytes;
    b.save(bytes);
    IncidenceTally loaded(W);
    ASSERT_TRUE(loaded.load(bytes.data(), bytes.size()));
    a.merge(loaded);
    ASSERT_TRUE(a.batched());
    for (int l = 0; l < W; ++l)
        for (auto [x, y] :
             {std::pair{one.reflectance(l), a.reflectance(l)},
              std::pair{one.transmittance(l), a.transmittance(l)},
              std::pair{one.absorptance(l), a.absorptance(l)}, std::pair{one.lost(l), a.lost(l)}}) {
            EXPECT_NEAR(x.mean, y.mean, 1e-12);
            EXPECT_NEAR(x.stderr_, y.stderr_, 1e-12 * x.stderr_);
            EXPECT_FALSE(y.bounded);
        }
}

TEST(IncidenceTally, BatchesOfSingleRaysGiveTheErrorOfSingleRays) {
    // sum_b (x_b - mu)^2 B / (B - 1) / N^2 is the sample variance over N.
    const int W = 2;
    Rng rng(3);
    IncidenceTally plain(W), batched(W);
    batched.start_batches();
    for (int i = 0; i < 2000; ++i) {
        const PathOutcome o = random_outcome(rng, W);
        plain.add(o);
        batched.add(o);
        batched.close_batch();
    }
    for (int l = 0; l < W; ++l) {
        EXPECT_NEAR(plain.reflectance(l).stderr_, batched.reflectance(l).stderr_, 1e-9);
        EXPECT_NEAR(plain.absorptance(l).stderr_, batched.absorptance(l).stderr_, 1e-9);
    }
}

TEST(IncidenceTally, ALoadedTallyOfAnotherShapeIsRefused) {
    IncidenceTally t(2);
    t.start_batches();
    Rng rng(1);
    t.add(random_outcome(rng, 2));
    t.close_batch();
    std::vector<uint8_t> bytes;
    t.save(bytes);
    IncidenceTally other(3);
    EXPECT_FALSE(other.load(bytes.data(), bytes.size()));
    bytes.pop_back();
    IncidenceTally same(2);
    EXPECT_FALSE(same.load(bytes.data(), bytes.size()));
}

}  // namespace
}  // namespace folio
