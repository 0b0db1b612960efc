// Table lookup and sampling against an analytic anisotropic GGX lobe in the same run, the size
// of a table against a dense grid at the same resolution, and what the adaptive capture costs.
//   ./build/release/bin/folio_table_bench --benchmark_counters_tabular=true
#include <chrono>
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "folio/baked_table.h"
#include "folio/brdf_table.h"
#include "folio/lobes/ggx.h"
#include "folio/model/model_spec.h"
#include "folio/run/simulate.h"
#include "support/analytic_table.h"
#include "support/dense_grid.h"

namespace {

using namespace folio;

const BrdfTable& table() {
    static const BrdfTable t = [] {
        const test::AnalyticBrdf brdf{0.3, 0.4, 0.3, 0.12};
        const TableData d =
            test::capture_analytic(brdf, {0, 15, 30, 45, 60, 75}, {0, 90, 180, 270}, 100000, 5);
        const std::vector<uint8_t> bytes = encode_gbrdf(d);
        return BrdfTable(decode_gbrdf(bytes.data(), bytes.size(), "bench"));
    }();
    return t;
}

struct Queries {
    std::vector<Vec3> wi, wo;
    std::vector<std::array<double, 3>> u;
    Queries() {
        std::mt19937_64 gen(1);
        std::uniform_real_distribution<double> r(0, 1);
        for (int i = 0; i < 4096; ++i) {
            wi.push_back(direction_deg(85 * r(gen), 360 * r(gen)));
            wo.push_back(direction_deg(89 * r(gen), 360 * r(gen)));
            u.push_back({r(gen), r(gen), r(gen)});
        }
    }
};
const Queries& queries() {
    static const Queries q;
    return q;
}

double g_ggx_f_ns = 0, g_ggx_sample_ns = 0;

template <class F> double time_ns_per_call(benchmark::State& state, F&& call) {
    const auto t0 = std::chrono::steady_clock::now();
    int64_t calls = 0;
    for (auto _ : state) {
        for (int i = 0; i < 4096; ++i)
            call(i);
        calls += 4096;
    }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    return ns / static_cast<double>(calls);
}

void BM_GgxF(benchmark::State& state) {
    const GgxLobe ggx(0.3, 0.12, {0.4});
    const Queries& q = queries();
    g_ggx_f_ns = time_ns_per_call(state, [&](int i) {
        const Spectrum f = ggx.f(q.wi[i], q.wo[i]);
        benchmark::DoNotOptimize(f[0]);
    });
    state.counters["ns_per_call"] = g_ggx_f_ns;
}

void BM_GgxSampleF(benchmark::State& state) {
    const GgxLobe ggx(0.3, 0.12, {0.4});
    const Queries& q = queries();
    g_ggx_sample_ns = time_ns_per_call(state, [&](int i) {
        benchmark::DoNotOptimize(ggx.sample(q.wi[i], q.u[i][0], q.u[i][1], q.u[i][2]));
    });
    state.counters["ns_per_call"] = g_ggx_sample_ns;
}

// f of table t (a BrdfTable or its bake) over the queries, and its ratio to GGX's f in the same run.
template <class Table> void time_table_f(benchmark::State& state, const Table& t) {
    const Queries& q = queries();
    const double ns = time_ns_per_call(state, [&](int i) {
        const Spectrum f = t.f(q.wi[i], q.wo[i]);
        benchmark::DoNotOptimize(f[0]);
    });
    state.counters["ns_per_call"] = ns;
    if (g_ggx_f_ns > 0) state.counters["ratio_to_ggx"] = ns / g_ggx_f_ns;
}

void BM_TableF(benchmark::State& state) {
    time_table_f(state, table());
}

// The reciprocal lookup (TableLookup::Reciprocal) of the same table: two lookups per call.
void BM_TableFReciprocal(benchmark::State& state) {
    static const BrdfTable t(table().data(), "bench", TableLookup::Reciprocal);
    time_table_f(state, t);
}

// Sampling over the queries by draw(i), and its ratio to GGX's sampling in the same run.
template <class Draw> void time_sampling(benchmark::State& state, Draw&& draw) {
    const double ns = time_ns_per_call(state, [&](int i) { benchmark::DoNotOptimize(draw(i)); });
    state.counters["ns_per_call"] = ns;
    if (g_ggx_sample_ns > 0) state.counters["ratio_to_ggx"] = ns / g_ggx_sample_ns;
}

void BM_TableSampleF(benchmark::State& state) {
    const BrdfTable& t = table();
    const Queries& q = queries();
    time_sampling(state, [&](int i) { return t.sample_exit(q.wi[i], q.u[i][0], q.u[i][1], q.u[i][2]); });
}

// Bytes of the table against a dense (theta_i, phi_i, theta_o, phi_o) grid with the same
// incidences and an exit grid as fine as the table's finest facet everywhere, storing the same
// 16-bit value and 16-bit error per wavelength (support/dense_grid.h; the ratio is asserted by
// GbrdfFormat.VersionThreeIsTenTimesSmallerThanADenseGrid), as written (version 3) and plain.
// The same table baked for a renderer (baked_table.h): f and sampling against GGX, the bake's
// time and memory, and its deviation from the table it bakes over the same queries.
const BakedTable& baked() {
    static const BakedTable b(std::make_shared<const BrdfTable>(table().data(), "bench"));
    return b;
}

void BM_BakedF(benchmark::State& state) {
    const BakedTable& b = baked();
    const Queries& q = queries();
    time_table_f(state, b);
    state.counters["bake_s"] = b.bake_seconds();
    state.counters["bake_MB"] = static_cast<double>(b.bytes()) / 1e6;
    state.counters["table_cells"] = b.table_share();
    double d2 = 0, r2 = 0;
    for (size_t i = 0; i < q.wi.size(); ++i) {
        const double exact = table().f(q.wi[i], q.wo[i])[0], fast = b.f(q.wi[i], q.wo[i])[0];
        d2 += (fast - exact) * (fast - exact);
        r2 += exact * exact;
    }
    state.counters["rms_vs_table"] = std::sqrt(d2 / r2);
}

void BM_BakedSampleF(benchmark::State& state) {
    const BakedTable& b = baked();
    const Queries& q = queries();
    time_sampling(state, [&](int i) { return b.sample_scatter(q.wi[i], q.u[i][0], q.u[i][1], q.u[i][2]); });
}

void BM_TableBytesAgainstDenseGrid(benchmark::State& state) {
    const TableData& d = table().data();
    TableData plain = d;
    plain.layout = GbrdfLayout::Plain;
    size_t bytes = 0;
    for (auto _ : state)
        bytes = encode_gbrdf(d).size();
    const double dense = test::dense_grid_bytes(d);
    state.counters["table_bytes"] = static_cast<double>(bytes);
    state.counters["plain_bytes"] = static_cast<double>(encode_gbrdf(plain).size());
    state.counters["dense_grid_bytes"] = dense;
    state.counters["dense_over_table"] = dense / static_cast<double>(bytes);
    state.counters["finest_facet_deg"] = test::finest_facet_deg(d);
    state.counters["facets"] = d.reflection.dome.leaf_count();
}

// The adaptive capture of a simulated sheet (clear slab on white): pilot, refinement and the
// memory the tallies take.
void BM_AdaptiveCapture(benchmark::State& state) {
    const ModelSpec m = load_model(std::string(FOLIO_SOURCE_DIR) + "/assets/models/slab-on-white.model.json");
    SimOptions o;
    o.rays = 100000;
    o.threads = 2;
    o.capture_table = true;
    double pilot = 0, refine = 0, total = 0;
    size_t leaves = 0, entries = 0;
    for (auto _ : state) {
        const Report r = simulate(m, o);
        pilot += r.pilot_seconds;
        refine += r.refine_seconds;
        total += r.seconds;
        leaves = static_cast<size_t>(r.table->reflection.dome.leaf_count());
        entries = r.table->reflection.entries();
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["pilot_s"] = pilot / n;
    state.counters["refine_s"] = refine / n;
    state.counters["run_s"] = total / n;
    state.counters["leaves"] = static_cast<double>(leaves);
    state.counters["entries"] = static_cast<double>(entries);
    // Dense tallies per incidence (sum and square per leaf and wavelength) plus the pilot's exits.
    state.counters["tally_bytes"] = static_cast<double>(leaves * 3 * 16);
    state.counters["pilot_bytes"] = static_cast<double>(m.incidences().size()) * 40000.0 * 40.0;
}

}  // namespace

BENCHMARK(BM_GgxF);
BENCHMARK(BM_GgxSampleF);
BENCHMARK(BM_TableF);
BENCHMARK(BM_BakedF);
BENCHMARK(BM_TableFReciprocal);
BENCHMARK(BM_TableSampleF);
BENCHMARK(BM_BakedSampleF);
BENCHMARK(BM_TableBytesAgainstDenseGrid)->Iterations(3);
BENCHMARK(BM_AdaptiveCapture)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
