// Renderer speed on the default page scene, as ratios measured in one run:
//  - samples per second with the page's tables against the same page as a Lambertian;
//  - the renderer's rays per second against Embree's bare closest-hit rate on the same scene
//    (camera rays and cosine bounces from their hits, the mix a path tracer asks for).
//   ./build/release/bin/folio_render_bench --benchmark_counters_tabular=true
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include <benchmark/benchmark.h>

#include "folio/fit/fit_json.h"
#include "folio/lobes/fit_model.h"
#include "folio/lobes/ggx.h"
#include "folio/render/camera.h"
#include "folio/render/gltf_loader.h"
#include "folio/render/renderer.h"
#include "folio/sampling.h"
#include "folio/table_bsdf.h"

namespace {

using namespace folio;
using namespace folio::render;

const std::string kScene = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/page.gltf";
constexpr int kWidth = 160, kHeight = 107;
const std::string kDefault = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/";

std::unique_ptr<RenderScene> page(bool tables, bool fits = false, bool exact_tables = false) {
    SceneDesc d = load_gltf(kScene);
    RenderSceneOptions o;
    o.exact_table_lookup = exact_tables;
    if (fits)
        o.bindings.push_back(parse_binding("paper=" + kDefault + "paper.fit.json," + kDefault +
                                               "inked.fit.json," + kDefault + "coverage.png",
                                           true));
    if (!tables) {
        o.default_bindings = false;
        o.wavelengths_nm = BrdfTable::load(kDefault + "paper.gbrdf").data().wavelengths_nm;  // same channels
        const int m = d.find_material("paper");
        d.materials[static_cast<size_t>(m)].specular = 0;  // pure Lambertian
        d.materials[static_cast<size_t>(m)].base_color = {0.65, 0.65, 0.65};
    }
    return std::make_unique<RenderScene>(std::move(d), o);
}

double g_bare_rays_per_second = 0, g_lambert_samples_per_second = 0, g_table_samples_per_second = 0;

void BM_PageBareEmbree(benchmark::State& state) {
    const std::unique_ptr<RenderScene> scene = page(false);
    const Accel& accel = scene->accel();
    const Camera cam(scene->desc().camera, kWidth, kHeight, accel.bounds_min(), accel.bounds_max());
    // Rays: each camera ray, and a cosine bounce from its hit.
    std::vector<Vec3> org, dir;
    Rng rng(3, 4);
    for (int i = 0; i < 40000; ++i) {
        Vec3 o, d;
        cam.generate(rng.uniform() * kWidth, rng.uniform() * kHeight, o, d);
        org.push_back(o);
        dir.push_back(d);
        SurfaceHit h;
        if (!accel.intersect(o, d, 1e30, h)) continue;
        const Vec3 n = dot(h.ng, d) < 0 ? h.ng : -h.ng;
        org.push_back(h.p + n * accel.offset(h.p));
        dir.push_back(Basis(n).to_world(sample_cosine_hemisphere(rng.uniform(), rng.uniform())));
    }
    uint64_t rays = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
        for (size_t i = 0; i < org.size(); ++i) {
            RTCRayHit rh;
            benchmark::DoNotOptimize(accel.closest_hit(org[i], dir[i], 1e30, rh));
        }
        rays += org.size();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    g_bare_rays_per_second = static_cast<double>(rays) / s;
    state.counters["rays_per_s"] = g_bare_rays_per_second;
}

RenderResult one_pass(const RenderScene& scene) {
    RenderOptions o;
    o.width = kWidth;
    o.height = kHeight;
    o.spp = 1;
    o.threads = 1;
    return folio::render::render(scene, o);
}

/// Single-threaded one-sample passes over the scene for as long as the benchmark runs: samples
/// per second and rays per sample.
struct Passes {
    double seconds = 0, samples = 0, rays = 0;
    double samples_per_second() const { return samples / seconds; }
    double rays_per_sample() const { return rays / samples; }
};
Passes passes(benchmark::State& state, const RenderScene& scene) {
    Passes p;
    for (auto _ : state) {
        const RenderResult r = one_pass(scene);
        p.seconds += r.seconds;
        p.samples += kWidth * kHeight;
        p.rays += static_cast<double>(r.rays);
    }
    return p;
}

void BM_PageLambert(benchmark::State& state) {
    g_lambert_samples_per_second = passes(state, *page(false)).samples_per_second();
    state.counters["samples_per_s"] = g_lambert_samples_per_second;
}

void BM_PageTables(benchmark::State& state) {
    const Passes p = passes(state, *page(true));
    state.counters["samples_per_s"] = p.samples_per_second();
    state.counters["rays_per_s"] = p.rays / p.seconds;
    g_table_samples_per_second = p.samples_per_second();
    if (g_lambert_samples_per_second > 0)
        state.counters["table_cost_over_lambert"] =
            g_lambert_samples_per_second / p.samples_per_second() - 1.0;
    if (g_bare_rays_per_second > 0)
        state.counters["rays_over_bare_embree"] = p.rays / p.seconds / g_bare_rays_per_second;
}

// The page with its tables looked up themselves (--table-lookup table) instead of their bakes.
void BM_PageExactTables(benchmark::State& state) {
    const double rate = passes(state, *page(true, false, true)).samples_per_second();
    state.counters["samples_per_s"] = rate;
    if (g_table_samples_per_second > 0) state.counters["baked_speedup"] = g_table_samples_per_second / rate;
}

void BM_PageFits(benchmark::State& state) {
    const double rate = passes(state, *page(true, true)).samples_per_second();
    state.counters["samples_per_s"] = rate;
    if (g_lambert_samples_per_second > 0)
        state.counters["fit_cost_over_lambert"] = g_lambert_samples_per_second / rate - 1.0;
    if (g_table_samples_per_second > 0)
        state.counters["table_time_over_fit"] = rate / g_table_samples_per_second;
}

// Transmission's cost: the page bound to the two-sided, transmitting tables of the window scene
// against the same tables with their transmission and back side taken out (reflection only).
// The two scenes' passes alternate within one benchmark, so the drift of a shared machine falls
// on both alike; besides the ratio of their total times, the ratio of their fastest passes (the
// least disturbed of each) is reported.
const std::string kWindow = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/window/";

std::unique_ptr<RenderScene> translucent_page(bool transmit) {
    std::string paper = kWindow + "paper.gbrdf", inked = kWindow + "inked.gbrdf";
    if (!transmit) {
        for (std::string* path : {&paper, &inked}) {
            TableData d = read_gbrdf(*path);
            d.has_transmission = false;
            d.transmission = TaggedDome{};
            d.back = nullptr;
            const std::string out = "/tmp/folio_bench_opaque_" + std::to_string(path == &paper) + ".gbrdf";
            write_gbrdf(d, out);
            *path = out;
        }
    }
    RenderSceneOptions o;
    o.bindings.push_back(parse_binding("paper=" + paper + "," + inked + "," + kDefault + "coverage.png"));
    return std::make_unique<RenderScene>(load_gltf(kScene), o);
}

void BM_PageTransmissionCost(benchmark::State& state) {
    const std::unique_ptr<RenderScene> opaque = translucent_page(false),
                                       transmitting = translucent_page(true);
    Passes sum[2];
    double fastest[2] = {1e300, 1e300};
    for (auto _ : state) {
        int i = 0;
        for (const RenderScene* scene : {opaque.get(), transmitting.get()}) {
            const RenderResult r = one_pass(*scene);
            sum[i].seconds += r.seconds;
            sum[i].samples += kWidth * kHeight;
            sum[i].rays += static_cast<double>(r.rays);
            fastest[i] = std::min(fastest[i], r.seconds);
            ++i;
        }
    }
    const double per_sample = sum[1].seconds / sum[0].seconds;  // equal samples in each
    const double ray_ratio = sum[1].rays_per_sample() / sum[0].rays_per_sample();
    state.counters["reflection_only_samples_per_s"] = sum[0].samples_per_second();
    state.counters["transmitting_samples_per_s"] = sum[1].samples_per_second();
    state.counters["rays_per_sample_ratio"] = ray_ratio;
    // Per sample, and per ray: the paths the light now takes through the sheet are longer.
    state.counters["time_over_reflection_only"] = per_sample;
    state.counters["fastest_pass_over_reflection_only"] = fastest[1] / fastest[0];
    state.counters["ray_time_over_reflection_only"] = per_sample / ray_ratio;
}

// One evaluation of the default paper's table against its fitted lobes (8 wavelengths), both
// as the renderer sees them (bsdf.h).
const TableBsdf& paper_table() {
    // The lookup folio-render bakes and looks up.
    static const TableBsdf t(
        std::make_shared<const BrdfTable>(BrdfTable::load(kDefault + "paper.gbrdf", kBakedLookup)));
    return t;
}
// The same table baked, as folio-render looks it up (baked_table.h).
const TableBsdf& paper_baked() {
    static const auto baked = std::make_shared<const BakedTable>(paper_table().table_ptr());
    static const TableBsdf t(baked, baked.get());
    return t;
}
const FitModel& paper_fit() {
    static const FitModel m(fit::read_fit(kDefault + "paper.fit.json"));
    return m;
}
template <class F> void evaluate(benchmark::State& state, const Bsdf& b) {
    Rng rng(1, 2);
    std::vector<Vec3> wi, wo;
    for (int i = 0; i < 1024; ++i) {
        wi.push_back(sample_cosine_hemisphere(rng.uniform(), rng.uniform()));
        wo.push_back(sample_cosine_hemisphere(rng.uniform(), rng.uniform()));
    }
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(F{}(b, wi[i & 1023], wo[i & 1023], rng));
        ++i;
    }
}
struct EvalF {
    double operator()(const Bsdf& b, const Vec3& wi, const Vec3& wo, Rng&) const { return b.f(wi, wo)[0]; }
};
struct EvalSample {
    double operator()(const Bsdf& b, const Vec3&, const Vec3& wo, Rng& rng) const {
        const double uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const std::optional<BsdfSample> s = b.sample(wo, uc, u1, u2);
        return s ? s->pdf : 0.0;
    }
};
void BM_TableF(benchmark::State& s) {
    evaluate<EvalF>(s, paper_table());
}
void BM_BakedTableF(benchmark::State& s) {
    evaluate<EvalF>(s, paper_baked());
}
void BM_FitF(benchmark::State& s) {
    evaluate<EvalF>(s, paper_fit());
}
void BM_TableSample(benchmark::State& s) {
    evaluate<EvalSample>(s, paper_table());
}
void BM_BakedTableSample(benchmark::State& s) {
    evaluate<EvalSample>(s, paper_baked());
}
void BM_FitSample(benchmark::State& s) {
    evaluate<EvalSample>(s, paper_fit());
}

BENCHMARK(BM_PageBareEmbree)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PageTransmissionCost)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PageLambert)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PageTables)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PageExactTables)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PageFits)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TableF);
BENCHMARK(BM_BakedTableF);
BENCHMARK(BM_FitF);
BENCHMARK(BM_TableSample);
BENCHMARK(BM_BakedTableSample);
BENCHMARK(BM_FitSample);

}  // namespace

BENCHMARK_MAIN();
