// Simulator speed measured against Embree's bare closest-hit rate on the same scene, in one run
// (absolute times on shared machines are noise; the ratios are the figures).
//   ./build/release/bin/folio_bench --benchmark_counters_tabular=true
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include "folio/geometry/scene_builder.h"
#include "folio/rng.h"
#include "folio/run/simulate.h"

namespace {

using namespace folio;

ModelSpec layered_sheet(int layers) {
    Json j = Json::parse(R"({
      "name": "bench", "light": {"wavelengths_nm": [670], "polarization": "unpolarized"},
      "incidence": {"theta_deg": [45]}, "rays_per_incidence": 20000, "seed": 1,
      "materials": {"cellulose": {"ior": 1.56, "absorption_per_um": 0.002}},
      "sample": {"tile_um": [100, 100], "components": [
        {"type": "layers", "count": 10, "material": "cellulose", "thickness_um": 5, "gap_um": 5}]}})");
    j["sample"]["components"][0]["count"] = layers;
    return parse_model(j, "bench");
}

// A fibre web (Fig. 8a-like, 15 deg spread) and a coating over it (Fig. 10a-like). The web is
// anisotropic; one azimuth is enough to time the transport, so the capture assumes isotropy.
ModelSpec paper_scene(bool coated) {
    Json j = Json::parse(R"({
      "name": "bench-web", "light": {"wavelengths_nm": [670], "polarization": "s"},
      "incidence": {"theta_deg": [45]}, "rays_per_incidence": 32768, "seed": 1,
      "capture": {"assume_isotropic": true},
      "materials": {"cellulose": {"ior": 1.56, "absorption_per_um": 0.002}, "calcite": {"ior": 1.6},
                    "binder": {"ior": 1.1}},
      "sample": {"tile_um": [420, 420], "components": [
        {"type": "fiber_web", "fibers_per_layer": 100, "layers": 4, "length_um": 400, "outer_diameter_um": 20,
         "lumen_diameter_um": 10, "flatten": 0.5, "orientation": {"mean_deg": 0, "spread_deg": 15},
         "material": "cellulose"}]}})");
    if (coated)
        j["sample"]["components"].push_back({{"type", "coating"},
                                             {"radius_um", 0.5},
                                             {"volume_fraction", 0.25},
                                             {"thickness_um", 4},
                                             {"pigment", "calcite"},
                                             {"binder", "binder"},
                                             {"binder_fill", 0.6}});
    return parse_model(j, coated ? "bench-coating" : "bench-web");
}

std::unique_ptr<SampleScene> build(const ModelSpec& m) {
    SceneBuilder b(m.materials, m.wavelengths_nm, m.tile_x_um, m.tile_y_um, m.backing, m.file);
    double z = 0;
    for (const auto& c : m.components)
        z = c->build(b, z, 1);
    return b.commit(z);
}

double g_bare_queries_per_second = 0;
double g_bare_rate[3] = {0, 0, 0};  // layers, web, coating
double g_one_thread_seconds = 0;

// The scene's full planes as Embree triangles (two per plane, a little larger than the tile), the
// way the simulator met them before they were met in closed form: the bare reference for a
// sheet made of planes only, whose own BVH is empty.
struct PlanesAsTriangles {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    explicit PlanesAsTriangles(const SampleScene& s) {
        device = rtcNewDevice("verbose=0");
        scene = rtcNewScene(device);
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        const size_t n = s.planes().size();
        float* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float), 4 * n));
        uint32_t* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), 2 * n));
        const float mx = static_cast<float>(0.05 * s.tile_x_um()),
                    my = static_cast<float>(0.05 * s.tile_y_um());
        const float x1 = static_cast<float>(s.tile_x_um()) + mx, y1 = static_cast<float>(s.tile_y_um()) + my;
        for (size_t k = 0; k < n; ++k) {
            const float z = static_cast<float>(s.planes().planes()[k].z_um);
            const float corners[4][3] = {{-mx, -my, z}, {x1, -my, z}, {x1, y1, z}, {-mx, y1, z}};
            for (int c = 0; c < 4; ++c)
                for (int a = 0; a < 3; ++a)
                    v[12 * k + 3 * static_cast<size_t>(c) + static_cast<size_t>(a)] = corners[c][a];
            const uint32_t b = static_cast<uint32_t>(4 * k);
            const uint32_t tris[6] = {b, b + 1, b + 2, b, b + 2, b + 3};
            std::copy(tris, tris + 6, ix + 6 * k);
        }
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene, geom);
        rtcReleaseGeometry(geom);
        rtcCommitScene(scene);
    }
    ~PlanesAsTriangles() {
        rtcReleaseScene(scene);
        rtcReleaseDevice(device);
    }
};

// Embree alone: closest hits of `count` rays with origins spread through the sample's volume and
// isotropic directions, the same kind of work the transport asks of it. Returns queries / s.
double bare_closest_hits(RTCScene rtc, const SampleScene& scene, Rng& rng, int64_t count) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int64_t k = 0; k < count; ++k) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        rh.ray.org_x = static_cast<float>(rng.uniform() * scene.tile_x_um());
        rh.ray.org_y = static_cast<float>(rng.uniform() * scene.tile_y_um());
        rh.ray.org_z = static_cast<float>(rng.uniform() * scene.z_top_um());
        const double z = 2 * rng.uniform() - 1, phi = 6.283185307179586 * rng.uniform();
        const double sz = std::sqrt(1 - z * z);
        rh.ray.dir_x = static_cast<float>(sz * std::cos(phi));
        rh.ray.dir_y = static_cast<float>(sz * std::sin(phi));
        rh.ray.dir_z = static_cast<float>(z);
        rh.ray.tfar = 1e30f;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rtc, &ctx, &rh);
        benchmark::DoNotOptimize(rh.hit.geomID);
    }
    return static_cast<double>(count) /
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The bare rate of an Embree scene over the benchmark's iterations (rays spread through `scene`).
double bare_rate(benchmark::State& state, RTCScene rtc, const SampleScene& scene, uint64_t seed) {
    Rng rng(seed);
    double queries = 0, seconds = 0;
    for (auto _ : state) {
        seconds += 1024 / bare_closest_hits(rtc, scene, rng, 1024);
        queries += 1024;
    }
    state.counters["queries_per_s"] = queries / seconds;
    return queries / seconds;
}

void BM_BareClosestHit(benchmark::State& state) {
    const auto scene = build(layered_sheet(static_cast<int>(state.range(0))));
    const PlanesAsTriangles planes(*scene);
    g_bare_queries_per_second = bare_rate(state, planes.scene, *scene, 1);
}

// Bare closest hits in the fibre web (0) and the coating (1): their BVHs (the coating's one full
// plane, the binder's bottom, is met in closed form and left out of both).
void BM_BarePaperScene(benchmark::State& state) {
    const bool coated = state.range(0) == 1;
    const auto scene = build(paper_scene(coated));
    g_bare_rate[coated ? 2 : 1] = bare_rate(state, static_cast<RTCScene>(scene->embree_scene()), *scene, 2);
    state.counters["primitives"] = static_cast<double>(scene->primitive_count());
}

double g_paper_one_thread_seconds[2] = {0, 0};  // web, coating

// The simulator on the same scenes, on 1 and 2 threads (range 1): segments per second against
// bare Embree per thread, and the speed-up of 2 threads over 1.
void BM_TransportPaperScene(benchmark::State& state) {
    const bool coated = state.range(0) == 1;
    const ModelSpec m = paper_scene(coated);
    SimOptions o;
    o.threads = static_cast<int>(state.range(1));
    int64_t segments = 0;
    double seconds = 0;
    for (auto _ : state) {
        const Report r = simulate(m, o);
        segments += r.segments;
        seconds += r.seconds - r.build_seconds;
    }
    const double rate = static_cast<double>(segments) / seconds;
    state.counters["segments_per_s"] = rate;
    if (g_bare_rate[coated ? 2 : 1] > 0)
        state.counters["ratio_to_bare_1thread"] =
            rate / static_cast<double>(o.threads) / g_bare_rate[coated ? 2 : 1];
    const double per_run = seconds / static_cast<double>(state.iterations());
    if (o.threads == 1)
        g_paper_one_thread_seconds[coated ? 1 : 0] = per_run;
    else if (g_paper_one_thread_seconds[coated ? 1 : 0] > 0)
        state.counters["speedup_vs_1_thread"] = g_paper_one_thread_seconds[coated ? 1 : 0] / per_run;
}

// The whole simulator: Fresnel branching, walls, roulette, tallies (per thread count).
void BM_TransportLayeredSheet(benchmark::State& state) {
    const ModelSpec m = layered_sheet(10);
    SimOptions o;
    o.threads = static_cast<int>(state.range(0));
    o.capture_table = false;
    int64_t segments = 0, rays = 0;
    double seconds = 0;
    for (auto _ : state) {
        const Report r = simulate(m, o);
        segments += r.segments;
        rays += r.rays;
        seconds += r.seconds;
    }
    const double segments_per_s = static_cast<double>(segments) / seconds;
    state.counters["segments_per_s"] = segments_per_s;
    state.counters["rays_per_s"] = static_cast<double>(rays) / seconds;
    if (g_bare_queries_per_second > 0)
        state.counters["ratio_to_bare_1thread"] =
            segments_per_s / static_cast<double>(o.threads) / g_bare_queries_per_second;
    const double per_run = seconds / static_cast<double>(state.iterations());
    if (o.threads == 1)
        g_one_thread_seconds = per_run;
    else if (g_one_thread_seconds > 0)
        state.counters["speedup_vs_1_thread"] = g_one_thread_seconds / per_run;
}

}  // namespace

BENCHMARK(BM_BareClosestHit)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TransportLayeredSheet)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BarePaperScene)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TransportPaperScene)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);
BENCHMARK_MAIN();
