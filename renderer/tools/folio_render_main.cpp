// folio-render: renders a glTF scene with simulated paper tables (docs/tools.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "folio/error.h"
#include "folio/fnv1a.h"
#include "folio/output_file.h"
#include "folio/render/gltf_loader.h"
#include "folio/render/renderer.h"
#include "folio/tool_main.h"

namespace {

using namespace folio::render;

/// The PNG preview beside the EXR; none when the EXR goes to a device or pipe (/dev/null), where
/// a file beside it would land in /dev.
std::string preview_path(const std::string& exr) {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(exr, ec);
    if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) return {};
    std::filesystem::path p(exr);
    return p.replace_extension(".png").string();
}

void parse_size(const std::string& s, int& w, int& h) {
    const size_t x = s.find('x');
    try {
        size_t used = 0;
        if (x == std::string::npos) throw std::invalid_argument("");
        w = std::stoi(s.substr(0, x), &used);
        if (used != x) throw std::invalid_argument("");
        h = std::stoi(s.substr(x + 1), &used);
        if (used != s.size() - x - 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
        throw folio::Error("--size " + s + ": expected WIDTHxHEIGHT, e.g. 960x640");
    }
}

/// The file's bytes (for its fingerprint); empty when it cannot be read (the loader says why).
std::string read_file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"folio-render: path-traced pictures of printed paper from simulated BRDF tables"};
    app.set_version_flag("--version", std::string("folio-render ") + FOLIO_VERSION);
    std::string scene_path = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/page.gltf";
    std::string out = "render.exr", size = "960x640", reference_path, report_path, strategy = "mis",
                sampling = "table", env;
    std::vector<std::string> binds, fits, dress;
    std::vector<double> wavelengths;
    int spp = 64, threads = 0, max_depth = 12;
    double time_limit = 0, exposure = 0, env_strength = 1;
    int64_t seed = 1;
    bool quiet = false;
    app.add_option("scene", scene_path, "glTF 2.0 scene (.gltf or .glb); default: the printed page")
        ->capture_default_str();
    app.add_option("-o,--output", out, "OpenEXR image (a PNG preview is written beside it)")
        ->capture_default_str();
    app.add_option("--spp", spp, "samples per pixel")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--time-limit", time_limit, "stop after the pass that crosses S seconds")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--size", size, "image size WxH")->capture_default_str();
    app.add_option(
        "--bind", binds,
        "MATERIAL=TABLE.gbrdf[,INKED.gbrdf,COVERAGE.png] (dark coverage = ink): the sheet's front");
    std::vector<std::string> back_binds;
    app.add_option("--bind-back", back_binds,
                   "MATERIAL=TABLE.gbrdf[,INKED.gbrdf,COVERAGE.png]: what the sheet's back shows (each table "
                   "read from its front: the sheet turned over, printed on top)");
    app.add_option("--material", dress,
                   "MATERIAL=FILE.gltf: the scene's material takes the first material of FILE.gltf (e.g. "
                   "folio-fit --export-gltf), its tables unbound");
    app.add_option("--wavelengths", wavelengths,
                   "NM,NM,...: render spectrally at these wavelengths when no bound table or fit sets them "
                   "(to compare a glTF-only scene with a table render)")
        ->delimiter(',');
    app.add_option(
        "--fit", fits,
        "MATERIAL=FIT.json[,INKED.fit.json,COVERAGE.png]: fitted lobes (folio-fit) instead of tables");
    app.add_option("--reference", reference_path, "OpenEXR reference: RMSE against it over time");
    app.add_option("--report", report_path, "JSON report");
    app.add_option("--seed", seed, "random seed")->check(CLI::NonNegativeNumber);
    app.add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
    app.add_option("--max-depth", max_depth, "longest path (vertices)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    app.add_option("--strategy", strategy, "mis | bsdf | light: which estimators to combine")
        ->check(CLI::IsMember({"mis", "bsdf", "light"}))
        ->capture_default_str();
    app.add_option("--table-sampling", sampling, "table | cosine: how table materials draw directions")
        ->check(CLI::IsMember({"table", "cosine"}))
        ->capture_default_str();
    std::string lookup = "baked";
    app.add_option("--table-lookup", lookup,
                   "baked | table: look tables up on the grid baked at load (fast) or themselves")
        ->check(CLI::IsMember({"baked", "table"}))
        ->capture_default_str();
    app.add_option("--env", env, "latitude-longitude OpenEXR environment (replaces the scene's)");
    app.add_option("--env-strength", env_strength, "scale of the environment")->check(CLI::NonNegativeNumber);
    app.add_option("--exposure", exposure, "preview exposure in stops");
    app.add_flag("--quiet", quiet, "no progress or summary");
    std::string save_film, resume_film;
    app.add_option("--save-film", save_film,
                   "save the film (every pixel's sample statistics) here, to continue the render later");
    app.add_option("--resume-film", resume_film,
                   "continue the render saved in this film to --spp (same scene, options and bindings)");

    return folio::tool_main("folio-render", app, argc, argv, [&] {
        const auto t0 = std::chrono::steady_clock::now();
        RenderSceneOptions so;
        for (const std::string& b : binds)
            so.bindings.push_back(parse_binding(b));
        for (const std::string& b : fits)
            so.bindings.push_back(parse_binding(b, true));
        for (const std::string& b : back_binds)
            so.bindings.push_back(parse_binding(b, false, true));
        so.cosine_table_sampling = sampling == "cosine";
        so.exact_table_lookup = lookup == "table";
        so.wavelengths_nm = wavelengths;
        so.environment_exr = env;
        so.environment_strength = env_strength;
        RenderOptions ro;
        parse_size(size, ro.width, ro.height);
        ro.spp = spp;
        ro.time_limit_s = time_limit;
        ro.seed = static_cast<uint64_t>(seed);
        ro.threads = threads;
        if (!quiet)
            ro.progress = [](int done, int total, double seconds, bool finished) {
                std::fprintf(stderr, "\rfolio-render: %d/%d spp, %.1f s%s", done, total, seconds,
                             finished ? "\n" : "");
                std::fflush(stderr);
            };
        ro.integrator.max_depth = max_depth;
        ro.integrator.strategy = strategy == "bsdf"    ? Strategy::BsdfOnly
                                 : strategy == "light" ? Strategy::LightOnly
                                                       : Strategy::Mis;
        Image reference;
        if (!reference_path.empty()) {
            reference = read_exr(reference_path);
            if (reference.width != ro.width || reference.height != ro.height)
                throw folio::Error(reference_path + ": reference is " + std::to_string(reference.width) +
                                   "x" + std::to_string(reference.height) + ", the render " + size);
            ro.reference = &reference;
        }
        SceneDesc desc = load_gltf(scene_path);
        for (const std::string& d : dress) {
            const size_t eq = d.find('=');
            if (eq == std::string::npos || eq == 0 || eq + 1 == d.size())
                throw folio::Error("--material " + d + ": expected MATERIAL=FILE.gltf");
            const std::string name = d.substr(0, eq);
            for (const TableBinding& b : so.bindings)
                if (b.material == name)
                    throw folio::Error("--material " + d + ": \"" + name +
                                       "\" is also bound by --bind, --bind-back or --fit");
            replace_material(desc, name, d.substr(eq + 1));
        }
        const RenderScene scene(std::move(desc), so);
        const double load_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // What a saved film must have been rendered with to be continued: one line each.
        std::ostringstream key;
        key << "folio-render=" << FOLIO_VERSION << "\nscene=" << scene_path << " " << std::hex
            << folio::fnv1a_64(read_file_bytes(scene_path)) << std::dec << "\nsize=" << size
            << "\nseed=" << seed << "\nmax-depth=" << max_depth << "\nstrategy=" << strategy
            << "\ntable-sampling=" << sampling << "\nenv=" << env << " " << env_strength << "\nwavelengths=";
        for (double w : wavelengths)
            key << w << ",";
        for (const auto* list : {&binds, &back_binds, &fits, &dress})
            for (const std::string& b : *list)
                key << "\nbinding=" << b;
        FilmState resumed;
        if (!resume_film.empty()) {
            resumed = read_film_state(resume_film, key.str());
            ro.resume = &resumed;
        }
        ro.keep_film = !save_film.empty();
        RenderResult r = render(scene, ro);
        if (!save_film.empty()) {
            r.film.key = key.str();
            write_film_state(r.film, save_film);
        }
        write_exr(out, r.image);
        const std::string png = preview_path(out);
        if (!png.empty()) write_png(png, r.image, exposure);

        nlohmann::json j;
        j["scene"] = scene_path;
        if (r.resumed_spp > 0) j["resumed_from_spp"] = r.resumed_spp;
        j["output"] = out;
        j["preview"] = png;
        j["size"] = {ro.width, ro.height};
        j["spp"] = r.spp;
        j["seconds"] = r.seconds;
        j["load_seconds"] = load_seconds;
        j["samples_per_second"] = r.samples_per_second;
        j["rays"] = r.rays;
        j["rays_per_second"] = r.rays_per_second;
        j["threads"] = r.threads;
        j["seed"] = seed;
        j["strategy"] = strategy;
        j["table_sampling"] = sampling;
        j["table_lookup"] = lookup;
        j["table_bake_seconds"] = scene.table_bake_seconds();
        j["table_bake_bytes"] = scene.table_bake_bytes();
        j["stopped_by_time_limit"] = r.stopped_by_time_limit;
        j["invalid_samples"] = r.invalid_samples;
        j["colour"] = scene.colour_note();
        j["wavelengths_nm"] = scene.colour().wavelengths_nm();
        j["tables_loaded"] = scene.loaded_tables();
        j["tables_two_sided"] = scene.two_sided_tables();
        j["tables_transmitting"] = scene.transmitting_tables();
        j["table_materials"] = scene.table_materials();
        j["fit_materials"] = scene.fit_materials();
        j["subdivided_meshes"] = scene.desc().subdivided_meshes;
        j["degenerate_triangles"] = scene.desc().degenerate_triangles;
        j["mean_rgb"] = {r.mean[0], r.mean[1], r.mean[2]};
        // One sample per pixel cannot estimate its own spread: null ("n/a"), never 0.
        j["mean_rgb_stderr"] = r.mean_stderr_known
                                   ? nlohmann::json{r.mean_stderr[0], r.mean_stderr[1], r.mean_stderr[2]}
                                   : nlohmann::json{nullptr, nullptr, nullptr};
        j["pixel_stderr_rms"] =
            r.mean_stderr_known ? nlohmann::json(r.pixel_stderr_rms) : nlohmann::json(nullptr);
        if (ro.reference) j["rmse_vs_reference"] = r.rmse_vs_reference;
        nlohmann::json progress = nlohmann::json::array();
        for (const ProgressPoint& p : r.progress) {
            nlohmann::json e = {{"seconds", p.seconds}, {"spp", p.spp}};
            if (ro.reference) e["rmse"] = p.rmse;
            progress.push_back(e);
        }
        j["progress"] = progress;
        if (!report_path.empty()) folio::write_output_text(report_path, j.dump(2) + "\n");
        if (!quiet) {
            std::printf("folio-render: %s -> %s (+ %s)\n", scene_path.c_str(), out.c_str(), png.c_str());
            std::printf(
                "  %dx%d, %d spp in %.2f s (+ %.2f s loading), %.3g samples/s, %.3g rays/s, %d threads\n",
                ro.width, ro.height, r.spp, r.seconds, load_seconds, r.samples_per_second, r.rays_per_second,
                r.threads);
            char stderr_text[32] = "n/a at 1 spp";
            if (r.mean_stderr_known) std::snprintf(stderr_text, sizeof stderr_text, "%.2g", r.mean_stderr[1]);
            std::printf("  %s; image mean RGB %.4g %.4g %.4g (+- %s)\n", scene.colour_note().c_str(),
                        r.mean[0], r.mean[1], r.mean[2], stderr_text);
            if (ro.reference)
                std::printf("  RMSE against %s: %.4g\n", reference_path.c_str(), r.rmse_vs_reference);
            if (r.invalid_samples)
                std::printf("  warning: %llu non-finite samples dropped\n",
                            static_cast<unsigned long long>(r.invalid_samples));
        }
        return 0;
    });
}
