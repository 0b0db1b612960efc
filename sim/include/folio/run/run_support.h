#pragma once
// What every way of running a model shares: building its sample, choosing how polarisation is
// carried, and working through chunks of rays on all threads with results merged in chunk order
// (so sums, and with them every estimate, do not depend on the thread count).
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>

#include "folio/geometry/sample_scene.h"
#include "folio/model/json_reader.h"
#include "folio/model/model_spec.h"
#include "folio/parallel.h"
#include "folio/transport/path_tracer.h"

namespace folio {

/// The model's components built bottom up, each with its own seed under `seed`; what each
/// realised is appended to `realised` (with its "type").
std::unique_ptr<SampleScene> build_sample_scene(const ModelSpec& model, uint64_t seed, Json& realised);

/// Some medium's refractive index (or a turbid medium's mu_s or g) varies with wavelength: each
/// ray must carry one wavelength.
bool is_dispersive(const SampleScene& scene);

/// Leave out what the scene does not need: a scalar weight is exact where s and p light never
/// mix -- every interface parallel to the sheet, or normal incidence on a scene whose other
/// faces are parallel to the light -- and there is no depolarising white backing and no turbid
/// medium (its scattering leaves every plane of incidence).
PolarizationMode choose_mode(Polarization light, const SampleScene& scene, bool normal_incidence,
                             bool force_stokes);

/// The sheet's floor is open to air (backing none, no halfspace): light can leave and enter
/// through it, as the back's capture and a pad of sheets need.
bool floor_open_to_air(const SampleScene& scene);

/// Runs work(chunk) for chunks 0..count-1 on `threads` threads and hands the results to
/// merge(chunk, result) strictly in chunk order, so sums do not depend on the thread count;
/// progress(merged) at most every 200 ms and after the last chunk.
template <class Result, class Work, class Merge>
void run_ordered(int threads, int64_t count, Work work, Merge merge,
                 const std::function<void(int64_t)>& progress) {
    using Clock = std::chrono::steady_clock;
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

}  // namespace folio
