#include "folio/run/simulate.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>

#include "folio/conventions.h"
#include "folio/geometry/scene_builder.h"
#include "folio/parallel.h"
#include "folio/rng_streams.h"
#include "folio/table_builder.h"

namespace folio {

namespace {

constexpr int64_t kChunkRays = 4096;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Leave out what the scene does not need: a scalar weight is exact where s and p
/// light never mix -- every interface parallel to the sheet, or normal incidence on a scene
/// whose other faces are parallel to the light -- and there is no depolarising white backing.
PolarizationMode choose_mode(const ModelSpec& model, const SampleScene& scene, const Incidence& inc,
                             bool force) {
    if (force) return PolarizationMode::Stokes;
    const SurfaceOrientations& o = scene.orientations();
    const bool normal = inc.theta_deg == 0;
    if (scene.backing() == Backing::White || o.oblique) return PolarizationMode::Stokes;
    if (o.vertical && !normal) return PolarizationMode::Stokes;
    if (normal) return PolarizationMode::ScalarNormal;
    switch (model.polarization) {
    case Polarization::S:
        return PolarizationMode::ScalarS;
    case Polarization::P:
        return PolarizationMode::ScalarP;
    default:
        return PolarizationMode::ScalarSP;
    }
}

bool is_dispersive(const SampleScene& scene) {
    for (const Medium& m : scene.media())
        for (const auto& e : m.eta)
            if (e.real() != m.eta.front().real()) return true;
    return false;
}

/// Runs work(chunk) for chunks 0..count-1 on `threads` threads and hands the results to
/// merge(chunk, result) strictly in chunk order, so sums do not depend on the thread count;
/// progress(merged) at most every 200 ms and after the last chunk.
template <class Result, class Work, class Merge>
void run_ordered(int threads, int64_t count, Work work, Merge merge,
                 const std::function<void(int64_t)>& progress) {
    std::mutex mutex;
    std::map<int64_t, Result> pending;
    int64_t merged = 0;
    Clock::time_point last_progress = Clock::now();
    parallel_for(threads, count, [&](int64_t chunk, int) {
        Result r = work(chunk);
        std::lock_guard<std::mutex> lock(mutex);
        pending.emplace(chunk, std::move(r));
        while (!pending.empty() && pending.begin()->first == merged) {
            merge(merged, pending.begin()->second);
            pending.erase(pending.begin());
            ++merged;
        }
        if (progress && (merged == count || Clock::now() - last_progress > std::chrono::milliseconds(200))) {
            progress(merged);
            last_progress = Clock::now();
        }
    });
}

struct PilotExit {
    Vec3 direction;
    double weight;
    bool transmitted;
};

}  // namespace

Report simulate(const ModelSpec& model, const SimOptions& options) {
    const Clock::time_point t0 = Clock::now();
    Report report;
    report.model_name = model.name;
    report.wavelengths_nm = model.wavelengths_nm;
    report.seed = options.seed >= 0 ? static_cast<uint64_t>(options.seed) : model.seed;
    const int64_t rays = options.rays > 0 ? options.rays : model.rays_per_incidence;
    report.threads = options.threads > 0 ? options.threads : hardware_threads();

    // Build the sample, bottom up.
    SceneBuilder builder(model.materials, model.wavelengths_nm, model.tile_x_um, model.tile_y_um,
                         model.backing, model.file);
    double z = 0;
    for (size_t i = 0; i < model.components.size(); ++i) {
        z = model.components[i]->build(builder, z, streams::component_seed(report.seed, i));
        Json realised = model.components[i]->realised();
        realised["type"] = model.components[i]->type();
        report.components.push_back(realised);
    }
    const std::unique_ptr<SampleScene> scene = builder.commit(z);
    report.primitives = scene->primitive_count();
    report.z_top_um = z;
    report.dispersive = is_dispersive(*scene) && !options.force_all_wavelengths;
    report.build_seconds = seconds_since(t0);

    const int nl = static_cast<int>(model.wavelengths_nm.size());
    const std::vector<Incidence> incidences = model.incidences();
    const int64_t incidence_count = static_cast<int64_t>(incidences.size());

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
        s.film_mode = model.capture.film_mode;
        s.film_tolerance = model.capture.film_tolerance;
        s.limits = options.limits;
        setups.push_back(s);
    }

    // Table capture: a pilot pass decides where the shared dome subdivides.
    std::optional<TableBuilder> table;
    const int64_t pilot_rays =
        std::min<int64_t>(std::max<int64_t>(std::min<int64_t>(rays, 20000), rays / 10), 500000);
    const int64_t pilot_chunks = (pilot_rays + kChunkRays - 1) / kChunkRays;
    const int64_t main_chunks = (rays + kChunkRays - 1) / kChunkRays;
    const int64_t all_rays = (options.capture_table ? pilot_rays + rays : rays) * incidence_count;
    if (options.capture_table) {
        const Clock::time_point tp = Clock::now();
        std::vector<std::pair<double, double>> incs;
        for (const Incidence& inc : incidences)
            incs.emplace_back(inc.theta_deg, inc.phi_deg);
        CaptureSettings settings;
        settings.max_depth = model.capture.max_depth;
        settings.target_rel_error = model.capture.target_rel_error;
        settings.transmission = model.capture.transmission;
        table.emplace(model.wavelengths_nm, incs, settings);
        run_ordered<std::vector<PilotExit>>(
            report.threads, pilot_chunks * incidence_count,
            [&](int64_t chunk) {
                const size_t inc = static_cast<size_t>(chunk / pilot_chunks);
                const int64_t first = (chunk % pilot_chunks) * kChunkRays;
                const int64_t count = std::min(kChunkRays, pilot_rays - first);
                Rng rng(report.seed, streams::pilot_chunk(inc, static_cast<uint64_t>(chunk % pilot_chunks)));
                std::vector<PilotExit> exits;
                PathOutcome o;
                for (int64_t k = 0; k < count; ++k) {
                    trace_path(*scene, setups[inc], first + k, rng, o);
                    if (o.kind != ExitKind::Top && o.kind != ExitKind::Bottom) continue;
                    double w = 0;
                    for (int i = 0; i < o.wavelength_count; ++i)
                        w += o.weight[i];
                    exits.push_back({o.direction, w / o.wavelength_count, o.kind == ExitKind::Bottom});
                }
                return exits;
            },
            [&](int64_t chunk, std::vector<PilotExit>& exits) {
                const size_t inc = static_cast<size_t>(chunk / pilot_chunks);
                for (const PilotExit& e : exits)
                    table->add_pilot(inc, e.transmitted, e.direction, e.weight);
            },
            [&](int64_t merged) {
                if (options.progress)
                    options.progress(std::min(merged * kChunkRays, pilot_rays * incidence_count), all_rays);
            });
        report.pilot_rays_per_incidence = pilot_rays;
        report.pilot_seconds = seconds_since(tp);
        const Clock::time_point tr = Clock::now();
        table->set_ray_counts(static_cast<uint64_t>(pilot_rays), static_cast<uint64_t>(rays));
        table->refine();
        report.refine_seconds = seconds_since(tr);
    }

    const auto make_tally = [&](size_t inc) {
        if (!table) return IncidenceTally(nl);
        DomeCapture top{&table->dome(false), table->frame(inc, false)};
        DomeCapture bottom;
        if (model.capture.transmission) bottom = {&table->dome(true), table->frame(inc, true)};
        return IncidenceTally(nl, top, bottom);
    };
    for (size_t i = 0; i < incidences.size(); ++i) {
        IncidenceResult r;
        r.incidence = incidences[i];
        r.mode = setups[i].mode;
        r.tally = make_tally(i);
        report.incidences.push_back(std::move(r));
    }
    const int64_t done_before = options.capture_table ? pilot_rays * incidence_count : 0;
    run_ordered<IncidenceTally>(
        report.threads, main_chunks * incidence_count,
        [&](int64_t chunk) {
            const size_t inc = static_cast<size_t>(chunk / main_chunks);
            const int64_t in_inc = chunk % main_chunks;
            const int64_t first = in_inc * kChunkRays;
            const int64_t count = std::min(kChunkRays, rays - first);
            IncidenceTally tally = make_tally(inc);
            Rng rng(report.seed, streams::capture_chunk(inc, static_cast<uint64_t>(in_inc)));
            PathOutcome outcome;
            for (int64_t k = 0; k < count; ++k) {
                trace_path(*scene, setups[inc], first + k, rng, outcome);
                tally.add(outcome);
            }
            return tally;
        },
        [&](int64_t chunk, IncidenceTally& tally) {
            report.incidences[static_cast<size_t>(chunk / main_chunks)].tally.merge(tally);
        },
        [&](int64_t merged) {
            if (options.progress)
                options.progress(done_before + std::min(merged * kChunkRays, rays * incidence_count),
                                 all_rays);
        });

    for (size_t i = 0; i < report.incidences.size(); ++i) {
        IncidenceResult& r = report.incidences[i];
        for (int l = 0; l < nl; ++l) {
            r.reflectance.push_back(r.tally.reflectance(l));
            r.transmittance.push_back(r.tally.transmittance(l));
            r.absorptance.push_back(r.tally.absorptance(l));
            r.lost.push_back(r.tally.lost(l));
        }
        report.rays += r.tally.rays();
        report.segments += r.tally.segments();
        if (table) {
            std::vector<double> a, ae, t, te;
            for (int l = 0; l < nl; ++l) {
                a.push_back(r.reflectance[l].mean);
                ae.push_back(r.reflectance[l].stderr_);
                t.push_back(r.transmittance[l].mean);
                te.push_back(r.transmittance[l].stderr_);
            }
            table->set_result(i, static_cast<uint64_t>(r.tally.rays()), r.tally.dome_top(),
                              model.capture.transmission ? &r.tally.dome_bottom() : nullptr, a, ae, t, te,
                              r.tally.rays_per_wavelength());
        }
    }
    if (table) {
        report.table = table->finish(model.name, report.seed, model.polarization, model.isotropic(),
                                     model.isotropy_assumed());
        report.dropped_energy = table->dropped_energy();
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
    j["transport"] = {
        {"dispersive", dispersive},
        {"note", dispersive ? "refractive indices vary with wavelength: each ray carries one wavelength"
                            : "all wavelengths share each path"}};
    if (table) {
        j["table"] = {{"pilot_rays_per_incidence", pilot_rays_per_incidence},
                      {"pilot_seconds", pilot_seconds},
                      {"refine_seconds", refine_seconds},
                      {"reflection_leaves", table->reflection.dome.leaf_count()},
                      {"reflection_entries", table->reflection.entries()},
                      {"max_leaf_depth", table->reflection.dome.max_leaf_depth()},
                      {"dropped_energy", dropped_energy}};
        if (table->has_transmission) {
            j["table"]["transmission_leaves"] = table->transmission.dome.leaf_count();
            j["table"]["transmission_entries"] = table->transmission.entries();
        }
    }
    Json list = Json::array();
    for (const IncidenceResult& r : incidences) {
        Json e;
        e["theta_deg"] = r.incidence.theta_deg;
        e["phi_deg"] = r.incidence.phi_deg;
        e["polarization_mode"] = to_string(r.mode);
        const auto means = [](const std::vector<Estimate>& v) {
            std::vector<double> out;
            for (const Estimate& x : v)
                out.push_back(x.mean);
            return out;
        };
        const auto errors = [](const std::vector<Estimate>& v) {
            std::vector<double> out;
            for (const Estimate& x : v)
                out.push_back(x.stderr_);
            return out;
        };
        e["reflectance"] = means(r.reflectance);
        e["reflectance_stderr"] = errors(r.reflectance);
        e["transmittance"] = means(r.transmittance);
        e["transmittance_stderr"] = errors(r.transmittance);
        e["absorptance"] = means(r.absorptance);
        e["absorptance_stderr"] = errors(r.absorptance);
        e["lost"] = means(r.lost);
        // Where no variation was seen the *_stderr value is the rule-of-three bound
        // (running_stats.h), named here so a reader can tell it from a sample standard error.
        Json bounded = Json::array();
        for (const auto& [name, v] :
             {std::pair{"reflectance", &r.reflectance}, std::pair{"transmittance", &r.transmittance},
              std::pair{"absorptance", &r.absorptance}})
            for (const Estimate& x : *v)
                if (x.bounded) {
                    bounded.push_back(name);
                    break;
                }
        if (!bounded.empty()) e["stderr_is_bound"] = bounded;
        e["rays"] = r.tally.rays();
        e["segments"] = r.tally.segments();
        list.push_back(e);
    }
    j["incidences"] = list;
    return j;
}

}  // namespace folio
