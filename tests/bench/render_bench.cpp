// Renderer speed on the default page scene, as ratios measured in one run:
//  - samples per second with the page's tables against the same page as a Lambertian;
//  - the renderer's rays per second against Embree's bare closest-hit rate on the same scene
//    (camera rays and cosine bounces from their hits, the mix a path tracer asks for).
//   ./build/release/bin/folio_render_bench --benchmark_counters_tabular=true
#include <chrono>
#include <cmath>
#include <memory>

#include <benchmark/benchmark.h>

#include "folio/lobes/ggx.h"
#include "folio/render/camera.h"
#include "folio/render/gltf_loader.h"
#include "folio/render/renderer.h"

namespace {

using namespace folio;
using namespace folio::render;

const std::string kScene = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/page.gltf";
constexpr int kWidth = 160, kHeight = 107;

std::unique_ptr<RenderScene> page(bool tables) {
    SceneDesc d = load_gltf(kScene);
    RenderSceneOptions o;
    if (!tables) {
        o.default_bindings = false;
        const int m = d.find_material("paper");
        d.materials[static_cast<size_t>(m)].specular = 0;   // pure Lambertian
        d.materials[static_cast<size_t>(m)].base_color = {0.65, 0.65, 0.65};
    }
    return std::make_unique<RenderScene>(std::move(d), o);
}

double g_bare_rays_per_second = 0, g_lambert_samples_per_second = 0;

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
        dir.push_back(Basis(n).to_world(cosine_hemisphere(rng.uniform(), rng.uniform())));
    }
    uint64_t rays = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
        for (size_t i = 0; i < org.size(); ++i) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            RTCRayHit rh;
            rh.ray.org_x = static_cast<float>(org[i].x);
            rh.ray.org_y = static_cast<float>(org[i].y);
            rh.ray.org_z = static_cast<float>(org[i].z);
            rh.ray.dir_x = static_cast<float>(dir[i].x);
            rh.ray.dir_y = static_cast<float>(dir[i].y);
            rh.ray.dir_z = static_cast<float>(dir[i].z);
            rh.ray.tnear = 0;
            rh.ray.tfar = 1e30f;
            rh.ray.mask = 0xFFFFFFFFu;
            rh.ray.flags = 0;
            rh.ray.time = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(accel.rtc_scene(), &ctx, &rh);
            benchmark::DoNotOptimize(rh.hit.geomID);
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
    o.progress = false;
    return folio::render::render(scene, o);
}

void BM_PageLambert(benchmark::State& state) {
    const std::unique_ptr<RenderScene> scene = page(false);
    double seconds = 0, samples = 0;
    for (auto _ : state) {
        const RenderResult r = one_pass(*scene);
        seconds += r.seconds;
        samples += kWidth * kHeight;
    }
    g_lambert_samples_per_second = samples / seconds;
    state.counters["samples_per_s"] = g_lambert_samples_per_second;
}

void BM_PageTables(benchmark::State& state) {
    const std::unique_ptr<RenderScene> scene = page(true);
    double seconds = 0, samples = 0, rays = 0;
    for (auto _ : state) {
        const RenderResult r = one_pass(*scene);
        seconds += r.seconds;
        samples += kWidth * kHeight;
        rays += static_cast<double>(r.rays);
    }
    state.counters["samples_per_s"] = samples / seconds;
    state.counters["rays_per_s"] = rays / seconds;
    if (g_lambert_samples_per_second > 0)
        state.counters["table_cost_over_lambert"] = g_lambert_samples_per_second / (samples / seconds) - 1.0;
    if (g_bare_rays_per_second > 0) state.counters["rays_over_bare_embree"] = rays / seconds / g_bare_rays_per_second;
}

BENCHMARK(BM_PageBareEmbree)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PageLambert)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PageTables)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
