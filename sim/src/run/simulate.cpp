#include "folio/run/simulate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include "folio/conventions.h"
#include "folio/geometry/scene_builder.h"

namespace folio {

namespace {

constexpr int64_t kChunkRays = 4096;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Leave out what the scene does not need (DESIGN.md): a scalar weight is exact where s and p
/// light never mix -- every interface parallel to the sheet, or normal incidence on a scene
/// whose other faces are parallel to the light -- and there is no depolarising white backing.
PolarizationMode choose_mode(const ModelSpec& model, const SampleScene& scene, const Incidence& inc, bool force) {
    if (force) return PolarizationMode::Stokes;
    const SurfaceOrientations& o = scene.orientations();
    const bool normal = inc.theta_deg == 0;
    if (scene.backing() == Backing::White || o.oblique) return PolarizationMode::Stokes;
    if (o.vertical && !normal) return PolarizationMode::Stokes;
    if (normal) return PolarizationMode::ScalarNormal;
    switch (model.polarization) {
        case Polarization::S: return PolarizationMode::ScalarS;
        case Polarization::P: return PolarizationMode::ScalarP;
        default: return PolarizationMode::ScalarSP;
    }
}

bool is_dispersive(const SampleScene& scene) {
    for (const Medium& m : scene.media())
        for (const auto& e : m.eta)
            if (e.real() != m.eta.front().real()) return true;
    return false;
}

}  // namespace

Report simulate(const ModelSpec& model, const SimOptions& options) {
    const Clock::time_point t0 = Clock::now();
    Report report;
    report.model_name = model.name;
    report.wavelengths_nm = model.wavelengths_nm;
    report.seed = options.seed >= 0 ? static_cast<uint64_t>(options.seed) : model.seed;
    const int64_t rays = options.rays > 0 ? options.rays : model.rays_per_incidence;
    const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    report.threads = options.threads > 0 ? options.threads : hw;

    // Build the sample, bottom up.
    SceneBuilder builder(model.materials, model.wavelengths_nm, model.tile_x_um, model.tile_y_um, model.backing,
                         model.file);
    double z = 0;
    for (size_t i = 0; i < model.components.size(); ++i) {
        z = model.components[i]->build(builder, z, splitmix64(report.seed ^ (0xC0FFEEull + i)));
        Json realised = model.components[i]->realised();
        realised["type"] = model.components[i]->type();
        report.components.push_back(realised);
    }
    const std::unique_ptr<SampleScene> scene = builder.commit(z);
    report.primitives = scene->primitive_count();
    report.z_top_um = z;
    report.dispersive = is_dispersive(*scene) && !options.force_all_wavelengths;
    report.build_seconds = seconds_since(t0);

    const int dome_depth = options.dome_depth >= 0 ? options.dome_depth : std::min(model.capture.max_depth, 4);
    report.dome = std::make_shared<GeodesicDome>(dome_depth);
    const int nl = static_cast<int>(model.wavelengths_nm.size());

    const std::vector<Incidence> incidences = model.incidences();
    const int64_t chunks_per_incidence = (rays + kChunkRays - 1) / kChunkRays;
    const int64_t total_chunks = chunks_per_incidence * static_cast<int64_t>(incidences.size());

    std::vector<PathSetup> setups;
    for (const Incidence& inc : incidences) {
        PathSetup s;
        s.wi = direction_deg(inc.theta_deg, inc.phi_deg);
        const double phi = radians(inc.phi_deg);
        s.s_axis = {-std::sin(phi), std::cos(phi), 0.0};
        s.incident_stokes = model.polarization == Polarization::S   ? optics::kSPolarized
                            : model.polarization == Polarization::P ? optics::kPPolarized
                                                                    : optics::kUnpolarized;
        s.mode = choose_mode(model, *scene, inc, options.force_stokes);
        s.wavelengths = nl;
        s.dispersive = report.dispersive;
        s.limits = options.limits;
        setups.push_back(s);
        IncidenceResult r;
        r.incidence = inc;
        r.mode = s.mode;
        r.tally = IncidenceTally(nl, report.dome.get(), model.capture.transmission);
        report.incidences.push_back(std::move(r));
    }

    // Chunks are handed out in order; finished chunks are merged strictly in chunk order.
    std::atomic<int64_t> next_chunk{0};
    std::mutex mutex;
    std::condition_variable done_cv;
    std::map<int64_t, IncidenceTally> pending;
    int64_t next_merge = 0, rays_done = 0;
    std::exception_ptr failure;

    const auto worker = [&]() {
        try {
            for (;;) {
                const int64_t chunk = next_chunk.fetch_add(1);
                if (chunk >= total_chunks) break;
                const size_t inc = static_cast<size_t>(chunk / chunks_per_incidence);
                const int64_t in_inc = chunk % chunks_per_incidence;
                const int64_t first = in_inc * kChunkRays;
                const int64_t count = std::min(kChunkRays, rays - first);
                IncidenceTally tally(nl, report.dome.get(), model.capture.transmission);
                Rng rng(report.seed, splitmix64(static_cast<uint64_t>(inc) * 0x100000001B3ull + static_cast<uint64_t>(in_inc)));
                PathOutcome outcome;
                for (int64_t k = 0; k < count; ++k) {
                    trace_path(*scene, setups[inc], first + k, rng, outcome);
                    tally.add(outcome);
                }
                std::lock_guard<std::mutex> lock(mutex);
                pending.emplace(chunk, std::move(tally));
                while (!pending.empty() && pending.begin()->first == next_merge) {
                    const size_t target = static_cast<size_t>(next_merge / chunks_per_incidence);
                    report.incidences[target].tally.merge(pending.begin()->second);
                    rays_done += pending.begin()->second.rays();
                    pending.erase(pending.begin());
                    ++next_merge;
                }
                done_cv.notify_all();
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex);
            if (!failure) failure = std::current_exception();
            next_chunk = total_chunks;
            done_cv.notify_all();
        }
    };
    const Clock::time_point trace_start = Clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < report.threads; ++t) pool.emplace_back(worker);
    {
        std::unique_lock<std::mutex> lock(mutex);
        const int64_t all = rays * static_cast<int64_t>(incidences.size());
        while (next_merge < total_chunks && !failure) {
            done_cv.wait_for(lock, std::chrono::milliseconds(200));
            if (options.progress) options.progress(rays_done, all);
        }
    }
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    (void)trace_start;

    for (IncidenceResult& r : report.incidences) {
        for (int l = 0; l < nl; ++l) {
            r.reflectance.push_back(r.tally.reflectance(l));
            r.transmittance.push_back(r.tally.transmittance(l));
            r.absorptance.push_back(r.tally.absorptance(l));
            r.lost.push_back(r.tally.lost(l));
        }
        report.rays += r.tally.rays();
        report.segments += r.tally.segments();
    }
    report.seconds = seconds_since(t0);
    return report;
}

Json Report::to_json() const {
    Json j;
    j["model"] = model_name;
    j["wavelengths_nm"] = wavelengths_nm;
    j["rays"] = rays;
    j["segments"] = segments;
    j["seconds"] = seconds;
    j["build_seconds"] = build_seconds;
    j["rays_per_second"] = seconds > 0 ? static_cast<double>(rays) / seconds : 0.0;
    j["threads"] = threads;
    j["seed"] = seed;
    j["primitives"] = primitives;
    j["sample_height_um"] = z_top_um;
    j["components"] = components;
    j["transport"] = {{"dispersive", dispersive},
                      {"note", dispersive ? "refractive indices vary with wavelength: each ray carries one wavelength"
                                          : "all wavelengths share each path"}};
    Json list = Json::array();
    for (const IncidenceResult& r : incidences) {
        Json e;
        e["theta_deg"] = r.incidence.theta_deg;
        e["phi_deg"] = r.incidence.phi_deg;
        e["polarization_mode"] = to_string(r.mode);
        const auto means = [](const std::vector<Estimate>& v) {
            std::vector<double> out;
            for (const Estimate& x : v) out.push_back(x.mean);
            return out;
        };
        const auto errors = [](const std::vector<Estimate>& v) {
            std::vector<double> out;
            for (const Estimate& x : v) out.push_back(x.stderr_);
            return out;
        };
        e["reflectance"] = means(r.reflectance);
        e["reflectance_stderr"] = errors(r.reflectance);
        e["transmittance"] = means(r.transmittance);
        e["transmittance_stderr"] = errors(r.transmittance);
        e["absorptance"] = means(r.absorptance);
        e["absorptance_stderr"] = errors(r.absorptance);
        e["lost"] = means(r.lost);
        e["rays"] = r.tally.rays();
        e["segments"] = r.tally.segments();
        list.push_back(e);
    }
    j["incidences"] = list;
    return j;
}

}  // namespace folio
