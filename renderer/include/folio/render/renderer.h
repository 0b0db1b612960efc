#pragma once
// Progressive rendering: passes of one sample per pixel over tiles shared by the threads, so
// the image after any pass (and after --time-limit stops it) has the same samples in every
// pixel. Sample s of pixel p draws from its own random stream (seed, s, p): the image is the
// same for any thread count. The film keeps sums and sums of squares, so every render knows
// its own standard error.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "folio/render/film_state.h"
#include "folio/render/image.h"
#include "folio/render/integrator.h"

namespace folio::render {

struct RenderOptions {
    int width = 960, height = 640;
    int spp = 64;
    double time_limit_s = 0;  ///< 0: none; otherwise stop after the pass that crosses it
    uint64_t seed = 1;
    int threads = 0;  ///< 0: all cores
    /// Called after passes with the samples per pixel done, asked for, the seconds so far and
    /// whether it was the last pass (at most twice a second, and always after the last); the
    /// library itself prints nothing.
    std::function<void(int spp_done, int spp_total, double seconds, bool finished)> progress;
    IntegratorOptions integrator;
    const Image* reference = nullptr;  ///< RMSE against it after passes 1, 2, 4, ... and the last
    /// Continue this film (film_state.h): its passes are done, the render goes on from there to
    /// `spp` (or the time limit); its size must be the render's.
    const FilmState* resume = nullptr;
    bool keep_film = false;  ///< RenderResult::film holds the film at the end (to save it)
};

struct ProgressPoint {
    double seconds = 0;
    int spp = 0;
    double rmse = -1;  ///< -1 without a reference
};

struct RenderResult {
    Image image;           ///< linear sRGB radiance, alpha 1
    Image standard_error;  ///< per pixel and channel: standard error of the pixel's mean (0 at 1 spp)
    int spp = 0;
    double seconds = 0;
    double samples_per_second = 0;  ///< pixel samples per second
    uint64_t rays = 0;
    double rays_per_second = 0;
    int threads = 1;
    bool stopped_by_time_limit = false;
    uint64_t invalid_samples = 0;    ///< non-finite or negative samples, dropped (should be 0)
    Rgb mean{0, 0, 0};               ///< image mean
    Rgb mean_stderr{0, 0, 0};        ///< its Monte Carlo standard error, when mean_stderr_known
    bool mean_stderr_known = false;  ///< false at 1 spp: one sample per pixel has no spread to estimate
    double pixel_stderr_rms =
        0;  ///< root mean square over pixels and channels of the pixels' standard errors
    double rmse_vs_reference = -1;
    std::vector<ProgressPoint> progress;
    int resumed_spp = 0;  ///< passes the resumed film had
    FilmState film;       ///< with keep_film: the film at the end (its key is the caller's to set)
};

RenderResult render(const RenderScene& scene, const RenderOptions& options);

/// Root-mean-square difference over the RGB channels of all pixels; throws folio::Error when the
/// sizes differ.
double rmse(const Image& a, const Image& b);

}  // namespace folio::render
