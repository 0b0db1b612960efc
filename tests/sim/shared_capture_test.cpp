// One capture shared out: --shard I/N files merged (N = 1, a job array of one, included), and ranks (threads
// standing in for mpirun's processes, thread_rank_group.h) -- each must give the table and the estimates of
// one process with the same seed, byte for byte, for any number of shares, both sides of a sheet, and a
// capture that stops at its target. The errors that keep shares of different captures apart.
#include <algorithm>
#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/gbrdf_format.h"
#include "folio/run/shard.h"
#include "folio/run/simulate.h"
#include "support/errors.h"
#include "support/models.h"
#include "support/thread_rank_group.h"

namespace folio {
namespace {

/// Two plates, lit from 0 and 50 degrees on both sides: cheap, with a transmission dome and a
/// back side, and 8 blocks per incidence at 32 768 rays.
ModelSpec two_sided() {
    test::LayersModel lm;
    lm.layers = 2;
    lm.theta_deg = {0, 50};
    lm.tile_um = 20;
    Json j = test::layers_json(lm);
    j["capture"] = {{"sides", "both"}, {"max_depth", 4}};
    return parse_model(j, "two-sided.model.json");
}

constexpr int64_t kRays = 8 * 4096;

void expect_error(const std::function<void()>& f, const std::string& fragment) {
    const std::string message = test::error_of(f);
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
}

SimOptions options(int threads) {
    SimOptions o;
    o.rays = kRays;
    o.threads = threads;
    o.capture_table = true;
    return o;
}

CheckpointKey key_of(const ModelSpec& m) {
    CheckpointKey k;
    k.version = "test";
    k.model_hash = 42;
    k.seed = m.seed;
    k.rays = kRays;
    k.table = true;
    return k;
}

class SharedCapture : public ::testing::Test {
  protected:
    void SetUp() override {
        m_dir =
            std::filesystem::temp_directory_path() /
            ("folio-shards-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override { std::filesystem::remove_all(m_dir); }
    /// Every share of `count` run and written; the paths.
    std::vector<std::string> write_shards(const ModelSpec& m, int count, const CheckpointKey& key) {
        std::vector<std::string> paths;
        for (int i = 0; i < count; ++i) {
            SimOptions o = options(1);
            o.shard = {i, count};
            const Report r = simulate(m, o);
            EXPECT_FALSE(r.table);
            EXPECT_TRUE(r.shard);
            paths.push_back((m_dir / ("s" + std::to_string(i) + ".fshard")).string());
            write_shard(shard_file(r, m, key), paths.back());
        }
        return paths;
    }
    std::filesystem::path m_dir;
};

void expect_same_results(const Report& a, const Report& b) {
    ASSERT_TRUE(a.table && b.table);
    EXPECT_EQ(encode_gbrdf(*a.table), encode_gbrdf(*b.table));
    EXPECT_EQ(a.rays, b.rays);
    EXPECT_EQ(a.segments, b.segments);
    ASSERT_EQ(a.incidences.size(), b.incidences.size());
    ASSERT_EQ(a.back_incidences.size(), b.back_incidences.size());
    for (size_t i = 0; i < a.incidences.size(); ++i) {
        EXPECT_EQ(a.incidences[i].reflectance[0].mean, b.incidences[i].reflectance[0].mean);
        EXPECT_EQ(a.incidences[i].transmittance[0].stderr_, b.incidences[i].transmittance[0].stderr_);
        EXPECT_EQ(a.back_incidences[i].absorptance[0].mean, b.back_incidences[i].absorptance[0].mean);
    }
}

TEST_F(SharedCapture, MergedShardsAreTheTableOfOneProcessForAnyCount) {
    const ModelSpec m = two_sided();
    const Report one = simulate(m, options(2));
    ASSERT_TRUE(one.table && one.table->back);
    for (int count : {1, 2, 3, 5}) {
        SCOPED_TRACE(count);
        std::vector<std::string> paths = write_shards(m, count, key_of(m));
        std::reverse(paths.begin(), paths.end());  // the order given does not matter
        const Report merged = merge_shards(paths);
        expect_same_results(merged, one);
        EXPECT_EQ(merged.ranks, count);
    }
}

TEST_F(SharedCapture, RanksGiveTheTableOfOneProcess) {
    const ModelSpec m = two_sided();
    const Report one = simulate(m, options(1));
    for (int ranks : {2, 3}) {
        SCOPED_TRACE(ranks);
        const std::vector<Report> out = test::run_ranks<Report>(ranks, [&](RankGroup& g) {
            SimOptions o = options(1);
            o.ranks = &g;
            return simulate(m, o);
        });
        expect_same_results(out[0], one);
        EXPECT_EQ(out[0].ranks, ranks);
        for (int r = 1; r < ranks; ++r) {  // the others hand their blocks on and keep no results
            EXPECT_FALSE(out[static_cast<size_t>(r)].table);
            EXPECT_TRUE(out[static_cast<size_t>(r)].incidences.empty());
            EXPECT_GT(out[static_cast<size_t>(r)].rays, 0);
        }
    }
}

TEST_F(SharedCapture, RanksStopTogetherWhereOneProcessStops) {
    ModelSpec m = two_sided();
    m.capture.stop_when = StopWhen::Median;
    m.capture.target_rel_error = 0.08;
    const Report one = simulate(m, options(1));
    bool stopped_early = false;
    for (const IncidenceResult& r : one.incidences)
        stopped_early = stopped_early || (r.reached_target && r.tally.rays() < kRays);
    ASSERT_TRUE(stopped_early) << "the target must stop some incidence early for this test to mean anything";
    const std::vector<Report> out = test::run_ranks<Report>(3, [&](RankGroup& g) {
        SimOptions o = options(1);
        o.ranks = &g;
        return simulate(m, o);
    });
    expect_same_results(out[0], one);
    for (size_t i = 0; i < one.incidences.size(); ++i) {
        EXPECT_EQ(out[0].incidences[i].reached_target, one.incidences[i].reached_target);
        EXPECT_EQ(out[0].incidences[i].tally.rays(), one.incidences[i].tally.rays());
    }
}

TEST_F(SharedCapture, SharesOfAnotherCaptureMissingOrTwiceAreRefusedNamingTheFile) {
    const ModelSpec m = two_sided();
    const std::vector<std::string> paths = write_shards(m, 3, key_of(m));
    expect_error([&] { merge_shards({paths[0], paths[2]}); }, "share 2 of 3 is missing");
    expect_error(
        [&] {
            merge_shards({paths[0], paths[1], paths[1], paths[2]});
        },
        paths[1] + ": share 2 of 3 is given twice");
    // A share of the same model with another seed.
    CheckpointKey other = key_of(m);
    other.seed = 8;
    SimOptions o = options(1);
    o.shard = {1, 3};
    o.seed = 8;
    const std::string stranger = (m_dir / "other.fshard").string();
    write_shard(shard_file(simulate(m, o), m, other), stranger);
    expect_error(
        [&] {
            merge_shards({paths[0], stranger, paths[2]});
        },
        stranger + ": the shard is of another seed (8, the first shard 7)");
    // A table is not a shard; a shard cut short is damaged.
    expect_error(
        [&] { read_shard(std::string(FOLIO_SOURCE_DIR) + "/tests/data/models/two-walls-coated.model.json"); },
        "not a folio-table shard");
    std::filesystem::resize_file(paths[2], std::filesystem::file_size(paths[2]) - 9);
    expect_error([&] { merge_shards(paths); }, "shard checksum mismatch");
}

TEST(ShardSpec, ParsesOneBasedSharesAndRefusesTheRest) {
    const ShardSpec s = parse_shard_spec("2/5", "--shard");
    EXPECT_EQ(s.index, 1);
    EXPECT_EQ(s.count, 5);
    for (const char* bad : {"0/3", "4/3", "3", "/3", "1/", "a/b", "1/0", "-1/3", "1/3/4"})
        expect_error([&] { parse_shard_spec(bad, "--shard"); }, "--shard: expected I/N");
}

TEST(ShardSpec, ASharedCaptureThatCannotTalkMustHaveAFixedCountAndATable) {
    ModelSpec m = two_sided();
    m.capture.stop_when = StopWhen::P90;
    SimOptions o = options(1);
    o.shard = {0, 2};
    expect_error([&] { simulate(m, o); }, "--shard needs capture.stop_when \"rays\"");
    m.capture.stop_when = StopWhen::Rays;
    o.capture_table = false;
    expect_error([&] { simulate(m, o); }, "--shard captures a share of a table");
}

}  // namespace
}  // namespace folio
