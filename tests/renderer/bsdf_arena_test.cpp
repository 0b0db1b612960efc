// The per-hit BSDF storage: objects built in place, destroyed by clear(), refused beyond the
// buffer (a programming error, caught by FOLIO_CHECK).
#include <gtest/gtest.h>

#include "folio/blend_bsdf.h"
#include "folio/lobes/ggx.h"
#include "folio/render/bsdf_arena.h"

namespace folio::render {
namespace {

int g_alive = 0;

class Counted final : public Bsdf {
  public:
    Counted() { ++g_alive; }
    ~Counted() override { --g_alive; }
    int wavelength_count() const override { return 1; }
    Spectrum f(const Vec3&, const Vec3&) const override { return Spectrum(1, 0.25); }
    double pdf(const Vec3&, const Vec3&) const override { return 0; }
    std::optional<BsdfSample> sample(const Vec3&, double, double, double) const override {
        return std::nullopt;
    }
};

TEST(BsdfArena, BuildsInPlaceAndDestroysOnClear) {
    BsdfArena arena;
    const LambertLobe a({0.5});
    const GgxLobe b(0.2, 0.2, {0.5});
    for (int round = 0; round < 3; ++round) {
        const Counted& c = arena.make<Counted>();
        const BlendBsdf& blend = arena.make<BlendBsdf>(a, b, 0.5);
        const CosineSampledBsdf& cosine = arena.make<CosineSampledBsdf>(blend);
        EXPECT_EQ(g_alive, 1);
        EXPECT_EQ(c.f({0, 0, 1}, {0, 0, 1})[0], 0.25);
        const Vec3 w = direction_deg(30, 0);
        EXPECT_EQ(cosine.f(w, w)[0], blend.f(w, w)[0]);
        arena.clear();
        EXPECT_EQ(g_alive, 0);
    }
    arena.make<Counted>();
    EXPECT_EQ(g_alive, 1);
}

TEST(BsdfArenaDeathTest, RefusesMoreObjectsThanItHolds) {
    EXPECT_DEATH(
        {
            BsdfArena arena;
            for (int i = 0; i < 100; ++i)
                arena.make<Counted>();
        },
        "");
}

}  // namespace
}  // namespace folio::render
