#include "folio/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "folio/error.h"
#include "folio/parallel.h"
#include "folio/render/camera.h"
#include "folio/rng_streams.h"
#include "folio/running_stats.h"

namespace folio::render {
namespace {

constexpr int kTile = 16;

/// Per pixel and channel the running statistics of the samples (running_stats.h: Welford, so
/// the standard error stays right where the spread is tiny against the mean). Dropped
/// non-finite samples count as zeros of the pass they belong to.
struct Film {
    int width, height;
    std::vector<RunningStats> stats;  // 3 per pixel
    Film(int w, int h) : width(w), height(h), stats(static_cast<size_t>(w) * static_cast<size_t>(h) * 3) {}

    RunningStats at(size_t i, int spp) const { return stats[i].with_zeros(spp); }

    Image standard_error(int spp) const {
        Image img(width, height);
        for (size_t p = 0, np = static_cast<size_t>(width) * static_cast<size_t>(height); p < np && spp > 1;
             ++p) {
            for (size_t c = 0; c < 3; ++c)
                img.rgba[p * 4 + c] = static_cast<float>(std::sqrt(at(p * 3 + c, spp).variance() / spp));
            img.rgba[p * 4 + 3] = 1.0f;
        }
        return img;
    }

    Image image(int spp) const {
        Image img(width, height);
        for (size_t p = 0, n = static_cast<size_t>(width) * static_cast<size_t>(height); p < n; ++p) {
            for (size_t c = 0; c < 3; ++c)
                img.rgba[p * 4 + c] = static_cast<float>(at(p * 3 + c, spp).mean);
            img.rgba[p * 4 + 3] = 1.0f;
        }
        return img;
    }
};

}  // namespace

double rmse(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height)
        throw Error("reference image is " + std::to_string(b.width) + "x" + std::to_string(b.height) +
                    ", the render " + std::to_string(a.width) + "x" + std::to_string(a.height));
    double s = 0;
    const size_t n = static_cast<size_t>(a.width) * static_cast<size_t>(a.height);
    for (size_t p = 0; p < n; ++p)
        for (size_t c = 0; c < 3; ++c) {
            const double d = static_cast<double>(a.rgba[p * 4 + c]) - static_cast<double>(b.rgba[p * 4 + c]);
            s += d * d;
        }
    return n ? std::sqrt(s / (3.0 * static_cast<double>(n))) : 0.0;
}

RenderResult render(const RenderScene& scene, const RenderOptions& opt) {
    if (opt.width < 1 || opt.height < 1 || opt.width > 16384 || opt.height > 16384)
        throw Error("--size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                    ": each side must be 1..16384");
    if (opt.spp < 1) throw Error("--spp " + std::to_string(opt.spp) + ": at least 1 sample per pixel");
    const Camera camera(scene.desc().camera, opt.width, opt.height, scene.accel().bounds_min(),
                        scene.accel().bounds_max());
    Film film(opt.width, opt.height);
    RenderResult result;
    int first_pass = 0;
    if (opt.resume) {
        if (opt.resume->width != opt.width || opt.resume->height != opt.height ||
            opt.resume->stats.size() != film.stats.size())
            throw Error("the saved film is " + std::to_string(opt.resume->width) + "x" +
                        std::to_string(opt.resume->height) + ", the render " + std::to_string(opt.width) +
                        "x" + std::to_string(opt.height));
        if (opt.resume->spp >= opt.spp)
            throw Error("the saved film has " + std::to_string(opt.resume->spp) +
                        " spp already: ask for more (--spp)");
        film.stats = opt.resume->stats;
        first_pass = opt.resume->spp;
        result.resumed_spp = first_pass;
    }
    result.threads = opt.threads > 0 ? opt.threads : hardware_threads();
    const int tiles_x = (opt.width + kTile - 1) / kTile, tiles_y = (opt.height + kTile - 1) / kTile;
    const int tiles = tiles_x * tiles_y;
    uint64_t rays = 0, invalid = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    int next_report = 1;
    while (next_report <= first_pass)
        next_report *= 2;
    double last_progress = -1;

    for (int pass = first_pass; pass < opt.spp; ++pass) {
        std::vector<PathStats> stats(static_cast<size_t>(result.threads));
        std::vector<uint64_t> bad(stats.size(), 0);
        parallel_for(result.threads, tiles, [&](int64_t tile_index, int thread) {
            const int tile = static_cast<int>(tile_index);
            const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
            for (int y = y0; y < std::min(y0 + kTile, opt.height); ++y)
                for (int x = x0; x < std::min(x0 + kTile, opt.width); ++x) {
                    const uint64_t pixel = static_cast<uint64_t>(y) * static_cast<uint64_t>(opt.width) +
                                           static_cast<uint64_t>(x);
                    Rng rng(streams::render_pass_seed(opt.seed, static_cast<uint64_t>(pass)), pixel);
                    Vec3 o, d;
                    camera.generate(x + rng.uniform(), y + rng.uniform(), o, d);
                    const Rgb c = scene.colour().to_rgb(
                        trace_path(scene, opt.integrator, o, d, rng, stats[static_cast<size_t>(thread)]));
                    if (!(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]))) {
                        ++bad[static_cast<size_t>(thread)];
                        continue;
                    }
                    for (size_t k = 0; k < 3; ++k)
                        film.stats[pixel * 3 + k].add(c[k]);
                }
        });
        for (size_t t = 0; t < stats.size(); ++t) {
            rays += stats[t].rays;
            invalid += bad[t];
        }
        result.spp = pass + 1;
        const double t = elapsed();
        const bool last = pass + 1 == opt.spp || (opt.time_limit_s > 0 && t >= opt.time_limit_s);
        if (result.spp == next_report || last) {
            ProgressPoint pt{t, result.spp, -1};
            if (opt.reference) pt.rmse = rmse(film.image(result.spp), *opt.reference);
            result.progress.push_back(pt);
            while (next_report <= result.spp)
                next_report *= 2;
        }
        if (opt.progress && (t - last_progress >= 0.5 || last || pass + 1 == opt.spp)) {
            opt.progress(result.spp, opt.spp, t, last);
            last_progress = t;
        }
        if (last) {
            result.stopped_by_time_limit = pass + 1 < opt.spp;
            break;
        }
    }
    result.seconds = elapsed();
    if (opt.keep_film) {
        result.film.width = opt.width;
        result.film.height = opt.height;
        result.film.spp = result.spp;
        result.film.stats = film.stats;
    }
    result.image = film.image(result.spp);
    result.standard_error = film.standard_error(result.spp);
    double sq = 0;
    for (size_t i = 0; i < result.standard_error.rgba.size(); ++i)
        if (i % 4 != 3)
            sq += static_cast<double>(result.standard_error.rgba[i]) *
                  static_cast<double>(result.standard_error.rgba[i]);
    result.pixel_stderr_rms =
        std::sqrt(sq / static_cast<double>(std::max<size_t>(1, result.standard_error.rgba.size() / 4 * 3)));
    result.rays = rays;
    result.invalid_samples = invalid;
    const double pixels = static_cast<double>(opt.width) * opt.height;
    result.samples_per_second = pixels * result.spp / std::max(result.seconds, 1e-9);
    result.rays_per_second = static_cast<double>(result.rays) / std::max(result.seconds, 1e-9);
    // Image mean and its standard error: var(mean) = sum over pixels of var(pixel) / P^2.
    const int n = result.spp;
    result.mean_stderr_known = n > 1;
    for (size_t c = 0; c < 3; ++c) {
        double mean = 0, var = 0;
        for (size_t p = 0, np = static_cast<size_t>(pixels); p < np; ++p) {
            const RunningStats s = film.at(p * 3 + c, n);
            mean += s.mean;
            var += s.variance() / n;
        }
        result.mean[c] = mean / pixels;
        result.mean_stderr[c] = std::sqrt(var) / pixels;  // 0 and not known from one sample
    }
    if (opt.reference) result.rmse_vs_reference = rmse(result.image, *opt.reference);
    return result;
}

}  // namespace folio::render
