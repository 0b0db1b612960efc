// folio-sim: the virtual goniospectrophotometer's command line (docs/tools.md).
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "folio/brdf_table.h"
#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/gbrdf_format.h"
#include "folio/model/json_reader.h"
#include "folio/model/model_spec.h"
#include "folio/output_file.h"
#include "folio/run/experiment.h"
#include "folio/run/shard.h"
#include "folio/run/simulate.h"
#include "folio/theory/adding_doubling.h"
#include "folio/theory/clear_slab.h"
#include "folio/theory/stack_of_plates.h"
#include "folio/tool_main.h"
#include "sim_commands.h"
#ifdef FOLIO_WITH_MPI
#include "mpi_rank_group.h"
#endif

#ifndef FOLIO_VERSION
#define FOLIO_VERSION "0"
#endif

namespace {

void print_summary(const folio::Report& r, std::ostream& os) {
    if (r.table)
        os << "table: " << r.table->reflection.dome.leaf_count()
           << " leaves (depth <= " << r.table->reflection.dome.max_leaf_depth() << "), "
           << r.table->reflection.entries() << " tagged entries; pilot " << r.pilot_rays_per_incidence
           << " rays per incidence\n";
    folio::cli::print_sheet(r.sheet, os);
    os << "model " << r.model_name << ": " << r.rays << " rays, " << r.segments << " segments in "
       << r.seconds << " s (" << (r.seconds > 0 ? static_cast<double>(r.rays) / r.seconds : 0) << " rays/s, "
       << r.threads << " threads)\n";
    char line[256];
    for (const folio::IncidenceResult& inc : r.incidences) {
        for (size_t l = 0; l < r.wavelengths_nm.size(); ++l) {
            std::snprintf(line, sizeof line,
                          "  theta %5.1f phi %5.1f  %6.1f nm  R %.5f +- %.5f  T %.5f +- %.5f  A %.5f  lost "
                          "%.1e  [%s]\n",
                          inc.incidence.theta_deg, inc.incidence.phi_deg, r.wavelengths_nm[l],
                          inc.reflectance[l].mean, inc.reflectance[l].stderr_, inc.transmittance[l].mean,
                          inc.transmittance[l].stderr_,
                          std::fabs(inc.absorptance[l].mean) < 5e-6 ? 0.0 : inc.absorptance[l].mean,
                          inc.lost[l].mean, folio::to_string(inc.mode));
            os << line;
            if (inc.reflectance[l].bounded || inc.transmittance[l].bounded)
                os << "    (no variation seen in " << inc.tally.rays_carrying(static_cast<int>(l))
                   << " rays: the +- is the 95 % bound on what they did not show)\n";
        }
    }
}

/// Set by SIGINT and SIGTERM: the capture writes its checkpoint and stops.
std::atomic<bool> g_stop{false};
extern "C" void request_stop(int) {
    g_stop.store(true);
}

struct CheckpointArgs {
    std::string path, resume;
    double every_s = 60;
};

/// How the capture is shared: --shard I/N, or the ranks of mpirun.
struct ShareArgs {
    std::string shard;
    folio::RankGroup* ranks = nullptr;
};

/// --seed (the sample's and the rays') and --ray-seed (the rays' alone); -1: not given.
struct SeedArgs {
    int64_t seed = -1, ray_seed = -1;
};

/// The key a checkpoint or shard must match: this Folio, this model (its JSON, canonically),
/// seeds, rays and whether a table is captured.
folio::CheckpointKey capture_key(const std::string& model_path, const folio::ModelSpec& model,
                                 const SeedArgs& seeds, int64_t rays, bool table) {
    folio::CheckpointKey key;
    key.version = FOLIO_VERSION;
    key.model_hash = folio::fnv1a_64(folio::parse_json_file(model_path).dump());
    const folio::RunSeeds resolved = folio::run_seeds(model, seeds.seed, seeds.ray_seed);
    key.seed = resolved.seed;
    key.ray_seed = resolved.ray_seed;
    key.rays = rays > 0 ? rays : model.rays_per_incidence;
    key.table = table;
    return key;
}

int run_command(const std::string& model_path, const std::string& table_path, const std::string& report_path,
                int64_t rays, const SeedArgs& seeds, int threads, bool quiet, bool print_json,
                int pad_sheets = 1, const CheckpointArgs& ck = {}, const ShareArgs& share = {}) {
    const folio::ModelSpec model = folio::load_model(model_path);
    if (rays > folio::kMaxRaysPerIncidence)
        throw folio::Error(model_path + ": --rays " + std::to_string(rays) + " is above the limit of " +
                           std::to_string(folio::kMaxRaysPerIncidence) + " rays per incidence");
    folio::SimOptions options;
    options.rays = rays;
    options.seed = seeds.seed;
    options.ray_seed = seeds.ray_seed;
    options.threads = threads;
    options.capture_table = !table_path.empty();
    options.pad_sheets = pad_sheets;
    options.ranks = share.ranks;
    const bool root = !share.ranks || share.ranks->rank() == 0;
    quiet = quiet || !root;
    if (!share.shard.empty()) {
        options.shard = folio::parse_shard_spec(share.shard, "--shard");
        if (share.ranks)
            throw folio::Error("--shard splits a capture without MPI: under mpirun leave it out");
        if (table_path.empty()) throw folio::Error("--shard captures a share of a table: give -o SHARD");
    }
    const bool sharded = options.shard.count > 0;
    if (sharded || !ck.path.empty() || !ck.resume.empty())
        options.checkpoint_key = capture_key(model_path, model, seeds, rays, options.capture_table);
    folio::Checkpoint resumed;
    if (!ck.path.empty() || !ck.resume.empty()) {
        options.checkpoint_path = ck.path.empty() ? ck.resume : ck.path;
        options.checkpoint_every_s = ck.every_s;
        options.stop_requested = &g_stop;
        std::signal(SIGINT, request_stop);
        std::signal(SIGTERM, request_stop);
        if (!ck.resume.empty()) {
            resumed = folio::read_checkpoint(ck.resume, options.checkpoint_key);
            options.resume = &resumed;
        }
    }
    const auto start = std::chrono::steady_clock::now();
    if (!quiet) {
        options.progress = [start](int64_t done, int64_t all) {
            folio::cli::progress_bar(
                done, all, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        };
    }
    const folio::Report report = folio::simulate(model, options);
    if (!quiet) {
        folio::cli::progress_bar(1, 1, report.seconds);
        if (isatty(fileno(stderr))) std::fprintf(stderr, "\n");
    }
    if (!root) return 0;  // rank 0 writes what all ranks captured
    if (report.shard) {
        folio::write_shard(folio::shard_file(report, model, options.checkpoint_key), table_path);
        if (!quiet)
            std::cout << "shard " << options.shard.index + 1 << " of " << options.shard.count << ": "
                      << report.rays << " rays in " << report.seconds << " s, written to " << table_path
                      << "; merge all shards with folio-table merge SHARD... -o TABLE.gbrdf\n";
    }
    if (report.table) folio::write_gbrdf(*report.table, table_path);
    folio::Json j = report.to_json();
    if (report.table || report.shard) j[report.shard ? "shard" : "table"]["file"] = table_path;
    if (!report_path.empty()) {
        folio::write_output_text(report_path, j.dump(2) + "\n");
    }
    if (print_json)
        std::cout << j.dump(2) << "\n";
    else if (!quiet && !report.shard)
        print_summary(report, std::cout);
    return 0;
}

struct TheoryArgs {
    int64_t layers = 1;
    double ior = 1.56, thickness_um = 5, absorption_per_um = 0, theta_deg = 0, mean_layers = 0;
    std::string polarization = "unpolarized", formation;
    bool json = false;
};

int theory_sb(const TheoryArgs& a) {
    if (!(a.ior > 0)) throw folio::Error("theory sb: --ior must be > 0");
    if (!(a.theta_deg >= 0 && a.theta_deg < 90))
        throw folio::Error("theory sb: --theta-deg must lie in [0, 90)");
    if (!(a.thickness_um >= 0) || !(a.absorption_per_um >= 0))
        throw folio::Error("theory sb: --thickness-um and --absorption-per-um must be >= 0");
    folio::theory::SheetSpec sheet;
    sheet.layers = a.layers;
    sheet.ior = a.ior;
    sheet.thickness_um = a.thickness_um;
    sheet.absorption_per_um = a.absorption_per_um;
    sheet.theta_deg = a.theta_deg;
    const folio::Polarization pol = folio::parse_polarization(a.polarization, "theory sb: --polarization");
    folio::theory::LayerRT rt;
    if (!a.formation.empty()) {
        if (a.formation != "poisson")
            throw folio::Error("theory sb: --formation must be \"poisson\" (Eq. 6)");
        if (!(a.mean_layers >= 0)) throw folio::Error("theory sb: --mean-layers must be >= 0");
        rt = folio::theory::poisson_sheet(sheet, a.mean_layers, pol);
    } else {
        rt = folio::theory::stack_of_plates(sheet, pol);
    }
    if (a.json) {
        std::cout << folio::Json{{"reflectance", rt.reflectance},
                                 {"transmittance", rt.transmittance},
                                 {"absorptance", rt.absorptance}}
                         .dump()
                  << "\n";
    } else {
        std::cout << "R " << rt.reflectance << "  T " << rt.transmittance << "  A " << rt.absorptance << "\n";
    }
    return 0;
}

struct SlabArgs {
    folio::theory::SlabSpec slab;
    std::vector<double> invert;  // R, T
    bool json = false;
};

/// A turbid slab by adding-doubling (normal incidence), or with --invert R,T the slab of the given
/// g and indices that reflects and transmits those.
int theory_slab(SlabArgs a) {
    folio::theory::SlabSpec& s = a.slab;
    if (!(s.g > -1 && s.g < 1)) throw folio::Error("theory slab: --g must lie in (-1, 1)");
    if (!(s.n_slab > 0) || !(s.n_outside > 0))
        throw folio::Error("theory slab: --n and --n-outside must be > 0");
    if (s.streams < 4 || s.streams > 200 || s.streams % 2)
        throw folio::Error("theory slab: --streams must be an even number in [4, 200]");
    folio::Json j;
    if (!a.invert.empty()) {
        if (a.invert.size() != 2 || !(a.invert[0] >= 0) || !(a.invert[1] >= 0))
            throw folio::Error("theory slab: --invert takes R,T, two reflectances >= 0");
        const folio::theory::SlabFit fit =
            folio::theory::inverse_adding_doubling(a.invert[0], a.invert[1], s);
        j = {{"tau", fit.tau},
             {"albedo", fit.albedo},
             {"reflectance", fit.achieved.reflectance},
             {"transmittance", fit.achieved.transmittance},
             {"converged", fit.converged}};
        if (!a.json) {
            std::cout << "tau " << fit.tau << "  albedo " << fit.albedo << "  (R " << fit.achieved.reflectance
                      << "  T " << fit.achieved.transmittance
                      << (fit.converged ? ")" : "; no slab of this g and index gives the pair)") << "\n";
            return fit.converged ? 0 : 1;
        }
    } else {
        if (!(s.tau >= 0) || !(s.albedo >= 0 && s.albedo <= 1))
            throw folio::Error("theory slab: --tau must be >= 0 and --albedo in [0, 1]");
        const folio::theory::SlabRT rt = folio::theory::adding_doubling_slab(s);
        j = {{"reflectance", rt.reflectance}, {"transmittance", rt.transmittance}};
        if (!a.json) {
            std::cout << "R " << rt.reflectance << "  T " << rt.transmittance << "\n";
            return 0;
        }
    }
    std::cout << j.dump() << "\n";
    return 0;
}

int theory_white_slab(double ior, double theta_deg, double step, const std::string& polarization) {
    if (!(ior > 0)) throw folio::Error("theory white-slab: --ior must be > 0");
    if (!(theta_deg >= 0 && theta_deg < 90))
        throw folio::Error("theory white-slab: --theta-deg must lie in [0, 90)");
    if (!(step > 0 && step <= 90)) throw folio::Error("theory white-slab: --step must lie in (0, 90]");
    const folio::Polarization pol =
        folio::parse_polarization(polarization, "theory white-slab: --polarization");
    const double theta_i = folio::radians(theta_deg);
    const folio::theory::ClearSlabOnWhite slab(ior);
    std::printf(
        "# clear slab (ior %g) on a white Lambertian backing, incidence %g deg: mirror reflectance %.6f\n",
        ior, theta_deg, slab.specular(theta_i, pol));
    std::printf("exit_deg,brdf_diffuse\n");
    const int n = static_cast<int>(std::floor(180.0 / step + 1e-9));
    for (int i = 0; i <= n; ++i) {
        const double exit = -90.0 + i * step;
        std::printf("%g,%.8g\n", exit, slab.diffuse_brdf(theta_i, folio::radians(std::fabs(exit)), pol));
    }
    return 0;
}

// folio-sim experiment NAME: one of assets/experiments/NAME/NAME.model.json (or a model file),
// simulated with table capture; writes the table, the report, the in-plane curves (CSV) and a
// plot, and prints the figures of merit.
int experiment(const std::string& name, const std::string& out_dir, int64_t rays, int threads, bool quiet) {
    std::string path = name;
    std::string stem = name;
    if (!std::ifstream(path)) {
        path = std::string(FOLIO_SOURCE_DIR) + "/assets/experiments/" + name + "/" + name + ".model.json";
        if (!std::ifstream(path))
            throw folio::Error("experiment " + name + ": no such experiment (looked for " + path + ")");
    } else {
        const size_t slash = stem.find_last_of('/');
        if (slash != std::string::npos) stem = stem.substr(slash + 1);
        const size_t dot = stem.find(".model.json");
        if (dot != std::string::npos) stem = stem.substr(0, dot);
    }
    const std::string dir = out_dir.empty() ? "out/experiments/" + stem : out_dir;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw folio::Error(dir + ": cannot create the directory (" + ec.message() + ")");
    const std::string table_path = dir + "/" + stem + ".gbrdf";
    run_command(path, table_path, dir + "/report.json", rays, SeedArgs{}, threads, quiet, false);
    const folio::BrdfTable table = folio::BrdfTable::load(table_path);
    const std::vector<folio::InPlaneCurve> curves = folio::in_plane_curves(table, 1.0);
    const std::string csv = dir + "/" + stem + ".inplane.csv";
    folio::write_output_text(csv, folio::curves_csv(curves));
    std::printf("\nexperiment %s: in-plane curves (670 nm sweep -90..80 deg) in %s\n", stem.c_str(),
                csv.c_str());
    std::printf("  theta   phi    mirror f(+theta)   retro f(-theta)   retro/mirror\n");
    for (const folio::InPlaneCurve& c : curves)
        std::printf("  %5.1f %5.1f   %12.4g      %12.4g     %8.3f\n", c.theta_deg, c.phi_deg, c.mirror(),
                    c.retro(), c.mirror() > 0 ? c.retro() / c.mirror() : 0.0);
    for (const folio::InPlaneCurve& c : curves) {
        if (c.phi_deg != 0 || c.theta_deg == 0) continue;
        const folio::InPlaneCurve* cd = folio::find_curve(curves, c.theta_deg, 90);
        if (cd && cd->mirror() > 0)
            std::printf("  MD/CD ratio of the mirror peak at %4.1f deg: %.3f\n", c.theta_deg,
                        c.mirror() / cd->mirror());
    }
    const std::string plot = std::string(FOLIO_SOURCE_DIR) + "/assets/experiments/plot_inplane.py";
    const std::string png = dir + "/" + stem + ".png";
    if (std::ifstream(plot) && std::ifstream("/usr/bin/python3")) {
        const std::string cmd = "/usr/bin/python3 '" + plot + "' '" + csv + "' '" + png + "' '" + stem + "'";
        if (std::system(cmd.c_str()) == 0)
            std::printf("  plot: %s\n", png.c_str());
        else
            std::fprintf(stderr, "folio-sim: warning: the plot could not be made (%s)\n", cmd.c_str());
    }
    return 0;
}

}  // namespace

/// An MPI launcher started this process as one of several (mpirun sets these).
bool started_as_mpi_rank() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* n = std::getenv(v); n && std::atoi(n) > 1) return true;
    return false;
}

int main(int argc, char** argv) {
    std::unique_ptr<folio::RankGroup> ranks;
#ifdef FOLIO_WITH_MPI
    ranks = folio::cli::join_mpi_ranks(argc, argv);
#else
    if (started_as_mpi_rank()) {
        std::cerr << "folio-sim: error: started by mpirun as one of several processes, but this folio-sim "
                     "was built without MPI (FOLIO_WITH_MPI, needs libopenmpi-dev): each process would "
                     "write the same table; run one process, or --shard I/N\n";
        return 1;
    }
#endif
    CLI::App app{"folio-sim: Monte Carlo simulation of light in a paper microstructure"};
    app.set_version_flag("--version", std::string("folio-sim ") + FOLIO_VERSION);
    app.require_subcommand(1);

    std::string model_path, report_path, table_path;
    int64_t rays = 0;
    SeedArgs seeds;
    int threads = 0;
    bool quiet = false, print_json = false;
    CLI::App* run =
        app.add_subcommand("run", "simulate a model file and report R, T, A with standard errors");
    run->add_option("model", model_path, "model file (*.model.json)")->required();
    run->add_option("-o,--output", table_path, "capture the BRDF table and write it here (.gbrdf)");
    run->add_option("--report", report_path, "write the JSON report here");
    run->add_option("--rays", rays, "rays per incidence (overrides rays_per_incidence)")
        ->check(CLI::PositiveNumber);
    run->add_option("--seed", seeds.seed, "random seed (overrides the model's)")
        ->check(CLI::NonNegativeNumber);
    run->add_option("--ray-seed", seeds.ray_seed,
                    "seed of the rays alone: the same sample traced with other rays (default: the seed)")
        ->check(CLI::NonNegativeNumber);
    run->add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
    run->add_flag("--quiet", quiet, "no progress bar or summary");
    CheckpointArgs ck;
    ShareArgs share;
    run->add_option("--checkpoint", ck.path,
                    "write the capture's state here every --checkpoint-every seconds and on SIGINT/SIGTERM");
    run->add_option("--checkpoint-every", ck.every_s, "seconds between checkpoints")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    run->add_option(
        "--resume", ck.resume,
        "continue the capture saved in this checkpoint (same model, --seed, --ray-seed, --rays and -o); "
        "it keeps checkpointing there unless --checkpoint names another file");
    run->add_flag("--json", print_json, "print the report as JSON on stdout");
    int run_pad = 1;
    run->add_option("--pad", run_pad, "trace a pad of this many copies of the sheet (backing none)")
        ->check(CLI::PositiveNumber);

    folio::cli::MeasureArgs ma;
    const auto add_measure_options = [](CLI::App* c, folio::cli::MeasureArgs& m) {
        c->add_option("model", m.model_path, "model file (*.model.json)")->required();
        c->add_option("--rays", m.rays, "rays per instrument channel (default: rays_per_incidence)")
            ->check(CLI::PositiveNumber);
        c->add_option("--seed", m.seed, "random seed (overrides the model's)")->check(CLI::NonNegativeNumber);
        c->add_option("--threads", m.threads, "worker threads (default: all cores)")
            ->check(CLI::PositiveNumber);
        c->add_option("--metrics", m.metrics,
                      "metrics to measure (default all): gloss_20 gloss_60 gloss_75 gloss_85 gloss r457 y_r0 "
                      "y_rinf opacity cielab cie_whiteness tint y_rinf_km")
            ->delimiter(',');
        c->add_option("--azimuth-deg", m.azimuth_deg, "plane of the gloss meters, from +x (MD)");
        c->add_option("--pad-sheets", m.pad_sheets, "sheets in the pad that stands for an opaque pad")
            ->check(CLI::PositiveNumber);
        c->add_flag("--gloss-on-pad", m.gloss_on_pad, "gloss meters on the pad, not one sheet over black");
        c->add_flag("--quiet", m.quiet, "no progress bar or summary");
    };
    CLI::App* meas = app.add_subcommand(
        "measure",
        "simulate the paper industry's instruments: gloss, ISO brightness, opacity, CIELAB, whiteness");
    add_measure_options(meas, ma);
    meas->add_flag("--json", ma.json, "print the measurement as JSON on stdout");
    meas->add_option("--report", ma.report_path, "write the JSON measurement here");

    folio::cli::SweepArgs sa;
    CLI::App* sweep = app.add_subcommand("sweep", "measure a model over the values of one or more keys");
    add_measure_options(sweep, sa.measure);
    sweep->add_option("--set", sa.sets, "KEY=V1,V2,... (a key path of the model file); repeat for a grid")
        ->required();
    sweep->add_option("-o,--output", sa.out_dir, "output directory (sweep.csv, sweep.json, sweep.png)")
        ->required();
    sweep->add_option("--jobs", sa.jobs, "points measured at once (default: as cores allow)")
        ->check(CLI::PositiveNumber);

    folio::cli::MaterialsArgs mat;
    CLI::App* materials =
        app.add_subcommand("materials", "list the material library, or show one entry with its sources");
    materials->add_option("name", mat.name, "one library material (default: list them all)");
    materials->add_flag("--json", mat.json, "print the entries (curves and sources) as JSON");

    CLI::App* theory = app.add_subcommand("theory", "closed-form predictions");
    theory->require_subcommand(1);
    TheoryArgs ta;
    CLI::App* sb =
        theory->add_subcommand("sb", "Scallan-Borch / stack of plates for flat cell-wall layers in air");
    sb->add_option("--layers", ta.layers, "number of layers")->check(CLI::NonNegativeNumber);
    sb->add_option("--ior", ta.ior, "refractive index of the cell wall");
    sb->add_option("--thickness-um", ta.thickness_um, "layer thickness (um)");
    sb->add_option("--absorption-per-um", ta.absorption_per_um, "Bouguer-Beer absorption coefficient (1/um)");
    sb->add_option("--theta-deg", ta.theta_deg, "incidence angle (deg)");
    sb->add_option("--polarization", ta.polarization, "s, p or unpolarized");
    sb->add_option("--formation", ta.formation, "poisson: Eq. 6 with --mean-layers");
    sb->add_option("--mean-layers", ta.mean_layers, "mean layer count for --formation");
    sb->add_flag("--json", ta.json, "print {\"reflectance\", \"transmittance\"} as JSON");

    double ws_ior = 1.5, ws_theta = 0, ws_step = 1;
    std::string ws_pol = "unpolarized";
    CLI::App* ws = theory->add_subcommand("white-slab",
                                          "diffuse BRDF of a clear slab on the white backing (in-plane CSV)");
    ws->add_option("--ior", ws_ior, "refractive index of the slab");
    ws->add_option("--theta-deg", ws_theta, "incidence angle (deg)");
    ws->add_option("--step", ws_step, "exit angle step (deg)");
    ws->add_option("--polarization", ws_pol, "s, p or unpolarized");

    SlabArgs sl;
    CLI::App* slab_cmd = theory->add_subcommand(
        "slab",
        "a turbid slab (the turbid component) by adding-doubling, normal incidence; or its inversion");
    slab_cmd->add_option("--tau", sl.slab.tau, "optical depth (mu_s + mu_a) d");
    slab_cmd->add_option("--albedo", sl.slab.albedo, "single-scattering albedo mu_s / (mu_s + mu_a)");
    slab_cmd->add_option("--g", sl.slab.g, "Henyey-Greenstein asymmetry");
    slab_cmd->add_option("--n", sl.slab.n_slab, "the slab's refractive index");
    slab_cmd->add_option("--n-outside", sl.slab.n_outside, "the index above and below");
    slab_cmd->add_option("--streams", sl.slab.streams, "Gauss-Legendre streams per hemisphere");
    slab_cmd->add_option("--invert", sl.invert, "R,T: find tau and the albedo instead")->delimiter(',');
    slab_cmd->add_flag("--json", sl.json, "print JSON");

    std::string ex_name, ex_out;
    int64_t ex_rays = 0;
    int ex_threads = 0;
    bool ex_quiet = false;
    CLI::App* ex =
        app.add_subcommand("experiment", "run one of the paper's experiments (assets/experiments)");
    ex->add_option("name", ex_name, "fig7, fig8a, fig8b, fig9, fig10a, fig10b, ... or a model file")
        ->required();
    ex->add_option("-o,--output", ex_out, "output directory (default out/experiments/NAME)");
    ex->add_option("--rays", ex_rays, "rays per incidence")->check(CLI::PositiveNumber);
    ex->add_option("--threads", ex_threads, "worker threads")->check(CLI::PositiveNumber);
    ex->add_flag("--quiet", ex_quiet, "no progress bar or summary");

    run->add_option("--shard", share.shard,
                    "trace share I of N (1 <= I <= N) and write it to -o; folio-table merge of all N "
                    "shards is the table of one process");
    const int code = folio::tool_main("folio-sim", app, argc, argv, [&] {
        if (ranks && !run->parsed())
            throw folio::Error("under mpirun only folio-sim run shares its work over the ranks");
        if (ranks) {
            share.ranks = ranks.get();
#ifdef FOLIO_WITH_MPI
            if (threads == 0) threads = folio::cli::threads_per_rank(*ranks);
#endif
        }
        if (run->parsed())
            return run_command(model_path, table_path, report_path, rays, seeds, threads, quiet, print_json,
                               run_pad, ck, share);
        if (meas->parsed()) return folio::cli::measure_command(ma);
        if (sweep->parsed()) return folio::cli::sweep_command(sa);
        if (materials->parsed()) return folio::cli::materials_command(mat);
        if (sb->parsed()) return theory_sb(ta);
        if (ws->parsed()) return theory_white_slab(ws_ior, ws_theta, ws_step, ws_pol);
        if (slab_cmd->parsed()) return theory_slab(sl);
        if (ex->parsed()) return experiment(ex_name, ex_out, ex_rays, ex_threads, ex_quiet);
        return 0;
    });
#ifdef FOLIO_WITH_MPI
    if (ranks && code != 0) folio::cli::abort_ranks(*ranks, code);
#endif
    return code;
}
