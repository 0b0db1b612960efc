#include "folio/run/simulate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <numeric>

#include "folio/byte_io.h"
#include "folio/capture/ray_points.h"
#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/geometry/scene_builder.h"
#include "folio/parallel.h"
#include "folio/quantiles.h"
#include "folio/rng_streams.h"
#include "folio/run/run_support.h"
#include "folio/table_builder.h"

namespace folio {

namespace {

constexpr int64_t kChunkRays = 4096;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct PilotExit {
    Vec3 direction;
    double weight;
    bool transmitted;
};

/// The rays of one capture and how they fall into chunks: the pilot (only when a table is
/// captured) decides where the shared dome subdivides, the main pass fills it. The main pass's
/// chunks of an incidence fall into blocks of block_chunks = max(1, main_chunks / 16)
/// consecutive chunks (so at most 31 blocks): a block's tally is the sum of its chunks, the
/// incidence's the sum of its blocks, each in order (shard_state.h). A block is what shares of
/// the capture trace and what capture.stop_when decides after.
struct RayBudget {
    int64_t rays = 0;        ///< main-pass rays per incidence
    int64_t pilot_rays = 0;  ///< pilot rays per incidence (0 without a table)
    int64_t pilot_chunks = 0, main_chunks = 0;
    int64_t block_chunks = 1, blocks = 0;
    int64_t incidences = 0;
    int64_t all_rays = 0;  ///< what progress counts to

    RayBudget(int64_t rays_per_incidence, int64_t incidence_count, bool table, int64_t pilot_rays_asked)
        : rays(rays_per_incidence), incidences(incidence_count) {
        // capture.pilot_rays, or 10 % of the rays, at least 20 000 (or all of them) and at most
        // 500 000.
        if (table)
            pilot_rays =
                pilot_rays_asked > 0
                    ? pilot_rays_asked
                    : std::min<int64_t>(std::max<int64_t>(std::min<int64_t>(rays, 20000), rays / 10), 500000);
        pilot_chunks = (pilot_rays + kChunkRays - 1) / kChunkRays;
        main_chunks = (rays + kChunkRays - 1) / kChunkRays;
        block_chunks = std::max<int64_t>(1, main_chunks / 16);
        blocks = (main_chunks + block_chunks - 1) / block_chunks;
        all_rays = (pilot_rays + rays) * incidences;
    }
    int64_t block_end(int64_t block) const { return std::min(main_chunks, (block + 1) * block_chunks); }
    int64_t chunk_rays(int64_t chunk) const { return std::min(kChunkRays, rays - chunk * kChunkRays); }
};

/// The relative standard errors of an incidence's reflection facets, stderr / value over every
/// facet and wavelength that rays reached (as folio-table info reports them from the table):
/// the median and the 90th percentile.
struct FacetErrorStats {
    double median = 0, p90 = 0;
    size_t facets = 0;  ///< facet-wavelength values counted
};
FacetErrorStats facet_errors(const IncidenceTally& t) {
    const int w = t.wavelengths();
    std::vector<double> rel;
    const DomeTally& dome = t.dome_top();
    for (size_t e = 0; e < dome.stats.size(); ++e) {
        const RunningStats& s = dome.stats[e];
        if (s.n == 0) continue;
        const size_t l = e % static_cast<size_t>(w);
        const int64_t total = t.rays_carrying(static_cast<int>(l));
        if (total <= 0) continue;
        const double mean = s.sum() / static_cast<double>(total);
        if (!(mean > 0)) continue;
        const double se = dome.batched()
                              ? batch_stderr(s.sum(), total, dome.batch_sums[e], t.batch_counts()[l])
                              : std::sqrt(s.with_zeros(total).variance() / static_cast<double>(total));
        rel.push_back(se / mean);
    }
    FacetErrorStats out;
    out.facets = rel.size();
    const MedianP90 q = median_and_p90(std::move(rel));
    out.median = q.median;
    out.p90 = q.p90;
    return out;
}

}  // namespace

TableRecipe table_recipe(const ModelSpec& model, uint64_t seed) {
    TableRecipe r;
    r.name = model.name;
    r.seed = seed;
    r.polarization = model.polarization;
    r.isotropic = model.isotropic();
    r.isotropy_assumed = model.isotropy_assumed();
    r.transmission = model.capture.transmission;
    return r;
}

CaptureSettings capture_settings(const ModelSpec& model) {
    CaptureSettings s;
    s.max_depth = model.capture.max_depth;
    s.target_rel_error = model.capture.target_rel_error;
    s.transmission = model.capture.transmission;
    return s;
}

namespace {

/// One run of simulate(), phase by phase: build the sample, set up each incidence's paths,
/// the pilot and refinement of the table's dome, the main capture, the results.
class Simulation {
  public:
    Simulation(const ModelSpec& model, const SimOptions& options)
        : m_model(model), m_options(options), m_incidences(model.incidences()),
          m_budget(options.rays > 0 ? options.rays : model.rays_per_incidence,
                   static_cast<int64_t>(m_incidences.size()), options.capture_table,
                   model.capture.pilot_rays) {
        m_report.model_name = model.name;
        m_report.wavelengths_nm = model.wavelengths_nm;
        const RunSeeds seeds = run_seeds(model, options.seed, options.ray_seed);
        m_report.seed = seeds.seed;
        m_report.ray_seed = seeds.ray_seed;
        m_report.threads = options.threads > 0 ? options.threads : hardware_threads();
        m_report.sampling = model.capture.sampling == Sampling::Sobol ? "sobol" : "random";
        m_report.stop_when = model.capture.stop_when == StopWhen::Median ? "median"
                             : model.capture.stop_when == StopWhen::P90  ? "p90"
                                                                         : "rays";
    }

    Report run() {
        const Clock::time_point t0 = Clock::now();
        m_last_checkpoint = t0;
        const Checkpoint* resume = m_options.resume;
        if ((sharded() || shares() > 1) && !m_options.checkpoint_path.empty())
            throw Error(m_model.name + ": --checkpoint is for a capture in one process; a share of one "
                                       "(--shard, mpirun) that fails is run again");
        if (sharded() && m_model.capture.stop_when != StopWhen::Rays)
            throw Error(m_model.name + ": --shard needs capture.stop_when \"rays\": shares that cannot "
                                       "talk cannot stop together (mpirun can)");
        if (sharded() && !m_options.capture_table)
            throw Error(m_model.name + ": --shard captures a share of a table: give -o");
        if (sharded()) {
            m_report.shard.emplace();
            m_report.shard->spec = m_options.shard;
            m_report.shard->blocks_per_incidence = m_budget.blocks;
        }
        m_report.ranks = m_options.ranks ? m_options.ranks->size() : 1;
        if (resume) {
            m_report.resumed_side = resume->side;
            m_report.resumed_round_block = resume->round_block;
            m_report.resumed_items = resume->merged;
        }
        build_sample();
        m_report.build_seconds = seconds_since(t0);
        if (resume && resume->side == 1) {
            if (!m_model.capture.both_sides)
                throw Error(m_model.name + ": the checkpoint is of a two-sided capture");
            restore_front(*resume);
        } else {
            run_side(resume);
        }
        if (m_model.capture.both_sides) {
            // The same sample turned over: every phase again, with its own dome.
            m_back = true;
            m_setups.clear();
            m_table.reset();
            const bool resuming_back = resume && resume->side == 1;
            if (!resuming_back && !m_options.checkpoint_path.empty()) {
                // The back's first round is next: every incidence, from block 0.
                write_side_unbegun();
            }
            run_side(resuming_back ? resume : nullptr);
        }
        m_report.seconds = seconds_since(t0);
        return std::move(m_report);
    }

  private:
    int wavelength_count() const { return static_cast<int>(m_model.wavelengths_nm.size()); }

    /// The shares the capture is split into and this process's (shard_state.h).
    int shares() const {
        return m_options.ranks ? m_options.ranks->size() : std::max(1, m_options.shard.count);
    }
    int share() const { return m_options.ranks ? m_options.ranks->rank() : m_options.shard.index; }
    bool sharded() const { return !m_options.ranks && m_options.shard.count > 0; }
    /// This process finishes the results: the only one, or rank 0.
    bool finishes() const { return !sharded() && share() == 0; }
    bool owns_block(size_t inc, int64_t block) const {
        const int64_t unit = static_cast<int64_t>(inc) * m_budget.blocks + block;
        return unit % shares() == share();
    }

    void run_side(const Checkpoint* resume) {
        set_up_paths();
        count_progress();
        if (m_options.capture_table) {
            if (resume && !resume->reflection_splits.empty())
                restore_refinement(*resume);
            else
                pilot_and_refine();
        }
        capture(resume);
        collect_results();
    }

    /// A two-sided capture resumed on its back: the finished front from the checkpoint.
    void restore_front(const Checkpoint& c) {
        m_front = std::make_unique<TableData>(decode_gbrdf(c.front_table.data(), c.front_table.size(),
                                                           m_options.checkpoint_path + " (front table)"));
        if (c.front_tallies.size() != m_incidences.size() || c.front_modes.size() != m_incidences.size())
            throw Error(m_model.name + ": the checkpoint's front does not fit this model's incidences");
        for (size_t i = 0; i < m_incidences.size(); ++i) {
            IncidenceResult r;
            r.incidence = m_incidences[i];
            r.mode = static_cast<PolarizationMode>(c.front_modes[i]);
            r.reached_target = i < c.front_reached.size() && c.front_reached[i] != 0;
            DomeCapture top{&m_front->reflection.dome, {}}, bottom;
            if (m_front->has_transmission) bottom = {&m_front->transmission.dome, {}};
            r.tally = IncidenceTally(wavelength_count(), top, bottom);
            if (!r.tally.load(c.front_tallies[i].bytes.data(), c.front_tallies[i].bytes.size()))
                throw Error(m_model.name + ": the checkpoint's front tallies do not fit this capture");
            fill_estimates(r);
            m_report.rays += r.tally.rays();
            m_report.segments += r.tally.segments();
            m_report.incidences.push_back(std::move(r));
        }
        m_report.dropped_energy += c.front_dropped_energy;
        m_report.table = *m_front;
    }

    /// The state after `merged` items of the main pass's round that starts at block
    /// `round_block` and traces the incidences `active`, on the side being captured (side_unbegun:
    /// nothing of that side kept -- the front finished and the back not begun, or a stop before
    /// the side's pilot ended), written atomically.
    void write_checkpoint_now(int64_t round_block, const std::vector<size_t>& active, int64_t merged,
                              bool side_unbegun = false) {
        Checkpoint c;
        c.key = m_options.checkpoint_key;
        c.side = m_back ? 1 : 0;
        c.merged = merged;
        c.round_block = round_block;
        if (m_table && !side_unbegun) {
            c.reflection_splits = m_table->dome(false).split_bits();
            c.transmission_splits = m_table->dome(true).split_bits();
        }
        for (size_t i : active)
            c.active.push_back(static_cast<uint32_t>(i));
        if (!side_unbegun)
            for (size_t i = 0; i < results().size(); ++i) {
                c.tallies.emplace_back();
                results()[i].tally.save(c.tallies.back().bytes);
                c.open_blocks.emplace_back();
                m_open[i].save(c.open_blocks.back().bytes);
            }
        if (m_back) {
            c.front_table = encode_gbrdf(*m_report.table);
            for (const IncidenceResult& r : m_report.incidences) {
                c.front_tallies.emplace_back();
                r.tally.save(c.front_tallies.back().bytes);
                c.front_modes.push_back(static_cast<int>(r.mode));
                c.front_reached.push_back(r.reached_target ? 1 : 0);
            }
            c.front_dropped_energy = m_report.dropped_energy;  // the back's is added when it ends
        }
        write_checkpoint(c, m_options.checkpoint_path);
        ++m_report.checkpoints_written;
        m_last_checkpoint = Clock::now();
    }

    /// A checkpoint from which the side being captured starts again: its pilot and then every
    /// incidence from block 0 (what a finished front and an unbegun back are, too).
    void write_side_unbegun() {
        std::vector<size_t> every(m_incidences.size());
        std::iota(every.begin(), every.end(), size_t{0});
        write_checkpoint_now(0, every, 0, true);
    }

    /// SIGINT/SIGTERM (Options::stop_requested) in a run that writes checkpoints.
    bool stop_requested() const {
        return !m_options.checkpoint_path.empty() && m_options.stop_requested &&
               m_options.stop_requested->load();
    }

    /// A stop after the sample's build or in a side's pilot, which is a tenth of the rays and on a
    /// large sheet many minutes: the pilot is abandoned (its chunks not begun return at once),
    /// and the checkpoint keeps the finished front if any, so the resumed run traces this side's
    /// pilot again -- the same rays, so the same domes and table.
    void stop_before_main_pass() {
        write_side_unbegun();
        throw interrupted();
    }

    /// What a stopped run throws, naming its checkpoint.
    Error interrupted() const {
        return Error("interrupted: the capture so far is in " + m_options.checkpoint_path +
                     "; continue it with --resume " + m_options.checkpoint_path);
    }

    /// The results of the side being captured.
    std::vector<IncidenceResult>& results() {
        return m_back ? m_report.back_incidences : m_report.incidences;
    }

    /// The random stream index of incidence inc: the back's follow every possible front one.
    uint64_t stream_incidence(size_t inc) const {
        return static_cast<uint64_t>(inc) + (m_back ? kGbrdfMaxIncidences : 0u);
    }

    /// The quasi-random first draws of incidence inc's rays in the pilot or the main pass
    /// (capture.sampling "sobol"); none under plain Monte Carlo.
    std::optional<RayPoints> ray_points(size_t inc, bool pilot) const {
        if (m_model.capture.sampling != Sampling::Sobol) return std::nullopt;
        return RayPoints(ray_classes(inc), m_report.ray_seed,
                         (pilot ? 1ull << 62 : 0ull) ^ stream_incidence(inc));
    }

    /// The interleaved estimators of incidence inc's rays: ray r is of class r mod ray_classes,
    /// one per wavelength of a dispersive model, times s and p for unpolarised light traced as
    /// both (path_tracer.cpp).
    int64_t ray_classes(size_t inc) const {
        const PathSetup& s = m_setups[inc];
        return (s.dispersive ? s.wavelengths : 1) * (s.mode == PolarizationMode::ScalarSP ? 2 : 1);
    }

    /// The rays of one batch of incidence inc's tallies (IncidenceTally::start_batches), 0 for
    /// none (standard errors from single rays). Quasi-random rays: one net's. Unpolarised light
    /// traced as s and p: one ray of every class, so s and p come in equal shares -- a
    /// stratified sample, whose error the spread of single rays overstates by the difference
    /// of the s and p results (about 15 % on a stack of plates at 45 degrees).
    int64_t batch_rays(size_t inc) const {
        if (m_model.capture.sampling == Sampling::Sobol) return RayPoints::kBatchRays;
        return m_setups[inc].mode == PolarizationMode::ScalarSP ? ray_classes(inc) : 0;
    }

    /// Traces one ray of incidence inc. On the back, the light comes from below and the exit is
    /// told in the frame of the sheet turned over (flip_side): what leaves downwards is the
    /// back's reflection, so the tally and the table see a front capture of the turned sheet.
    void trace(size_t inc, int64_t ray, Rng& rng, PathOutcome& o, const PathDraws* draws = nullptr) const {
        trace_path(*m_scene, m_setups[inc], ray, rng, o, draws);
        if (!m_back || (o.kind != ExitKind::Top && o.kind != ExitKind::Bottom)) return;
        o.direction = flip_side(o.direction);
        o.kind = o.kind == ExitKind::Top ? ExitKind::Bottom : ExitKind::Top;
    }

    /// The sample; what each component realised goes in the report.
    void build_sample() {
        m_scene = build_sample_scene(m_model, m_report.seed, m_report.components);
        if (m_model.capture.both_sides && !floor_open_to_air(*m_scene))
            throw Error(m_model.file +
                        ": capture.sides \"both\" lights the sheet from below, through its floor, which "
                        "must be open to air: use backing \"none\" and no halfspace");
        if (m_options.pad_sheets > 1 && !floor_open_to_air(*m_scene))
            throw Error(m_model.file + ": a pad of " + std::to_string(m_options.pad_sheets) +
                        " sheets stacks copies of the sheet with air between them, so the sheet's floor "
                        "must be open to air: use backing \"none\" and no halfspace");
        m_report.primitives = m_scene->primitive_count();
        m_report.z_top_um = m_scene->z_top_um();
        m_report.sheet = sheet_summary(m_model, m_report.z_top_um);
        m_report.dispersive = is_dispersive(*m_scene) && !m_options.force_all_wavelengths;
    }

    /// Each incidence's light: direction, s axis, Stokes vector and polarisation mode.
    void set_up_paths() {
        for (const Incidence& inc : m_incidences) {
            PathSetup s;
            s.wi = direction_deg(inc.theta_deg, inc.phi_deg);
            const double phi = radians(inc.phi_deg);
            s.s_axis = {-std::sin(phi), std::cos(phi), 0.0};
            if (m_back) {  // the incidence is the turned sheet's: from below in the sample's frame
                s.wi = flip_side(s.wi);
                s.s_axis = flip_side(s.s_axis);
                s.from_below = true;
            }
            s.incident_stokes = m_model.polarization == Polarization::S   ? optics::kSPolarized
                                : m_model.polarization == Polarization::P ? optics::kPPolarized
                                                                          : optics::kUnpolarized;
            s.mode = choose_mode(m_model.polarization, *m_scene, inc.theta_deg == 0, m_options.force_stokes);
            s.wavelengths = wavelength_count();
            s.dispersive = m_report.dispersive;
            s.film_mode = m_model.capture.film_mode;
            s.film_tolerance = m_model.capture.film_tolerance;
            s.limits = m_options.limits;
            s.pad_sheets = m_options.pad_sheets;
            m_setups.push_back(s);
        }
    }

    void report_progress(int64_t done) const {
        if (m_options.progress) m_options.progress(std::min(done, m_progress_all), m_progress_all);
    }

    /// What this process traces of the side, in rays: its pilot and its blocks.
    void count_progress() {
        const bool split = m_options.ranks && shares() > 1;
        m_progress_pilot = m_budget.pilot_rays * m_budget.incidences / (split ? shares() : 1);
        m_progress_all = m_progress_pilot;
        for (size_t i = 0; i < m_incidences.size(); ++i)
            for (int64_t b = 0; b < m_budget.blocks; ++b)
                if (owns_block(i, b))
                    for (int64_t c = b * m_budget.block_chunks; c < m_budget.block_end(b); ++c)
                        m_progress_all += m_budget.chunk_rays(c);
    }

    /// The exits of pilot chunk `chunk` (chunks_per_incidence to an incidence) to the table.
    void add_pilot_exits(size_t chunk, size_t chunks_per_incidence, const std::vector<PilotExit>& exits) {
        for (const PilotExit& e : exits)
            m_table->add_pilot(chunk / chunks_per_incidence, e.transmitted, e.direction, e.weight);
    }

    /// Every rank's pilot exits on every rank. Each sends its chunks as u64 chunk, u64 exits and
    /// per exit the direction (3 f64), the weight (f64) and u8 transmitted.
    void share_pilot_exits(const std::vector<int64_t>& mine, std::vector<std::vector<PilotExit>>& exits) {
        std::vector<uint8_t> out;
        for (int64_t c : mine) {
            const std::vector<PilotExit>& list = exits[static_cast<size_t>(c)];
            put_value<uint64_t>(out, static_cast<uint64_t>(c));
            put_value<uint64_t>(out, list.size());
            for (const PilotExit& e : list) {
                for (double v : {e.direction.x, e.direction.y, e.direction.z, e.weight})
                    put_value<double>(out, v);
                put_value<uint8_t>(out, e.transmitted ? 1 : 0);
            }
        }
        const std::vector<std::vector<uint8_t>> all = m_options.ranks->all_gather(out);
        for (size_t r = 0; r < all.size(); ++r) {
            if (static_cast<int>(r) == share()) continue;
            ByteReader in(all[r].data(), all[r].size());
            const auto damaged = [&] {
                return Error(m_model.name + ": rank " + std::to_string(r) +
                             "'s pilot exits do not fit this capture");
            };
            while (in.remaining() > 0) {
                uint64_t c = 0, n = 0;
                if (!in.get(c) || !in.get(n) || c >= exits.size() || n > in.remaining() / 33) throw damaged();
                std::vector<PilotExit>& list = exits[static_cast<size_t>(c)];
                list.resize(static_cast<size_t>(n));
                for (PilotExit& e : list) {
                    uint8_t t = 0;
                    if (!in.get(e.direction.x) || !in.get(e.direction.y) || !in.get(e.direction.z) ||
                        !in.get(e.weight) || !in.get(t))
                        throw damaged();
                    e.transmitted = t != 0;
                }
            }
        }
    }

    /// The side's table builder, its domes not yet refined.
    void start_table() {
        std::vector<std::pair<double, double>> incs;
        for (const Incidence& inc : m_incidences)
            incs.emplace_back(inc.theta_deg, inc.phi_deg);
        m_table.emplace(m_model.wavelengths_nm, incs, capture_settings(m_model));
    }

    /// The pilot pass: exits (direction, mean weight) tell the table where to subdivide.
    void pilot_and_refine() {
        if (stop_requested()) stop_before_main_pass();
        const Clock::time_point tp = Clock::now();
        start_table();
        const int64_t chunks = m_budget.pilot_chunks, pilot_rays = m_budget.pilot_rays;
        // Under mpirun each rank traces the chunks c with c mod ranks == rank and every rank gets
        // every chunk's exits; shards trace the whole pilot. All then add them in chunk order.
        const bool split = m_options.ranks && shares() > 1;
        std::vector<int64_t> mine;
        for (int64_t c = 0; c < chunks * m_budget.incidences; ++c)
            if (!split || c % shares() == share()) mine.push_back(c);
        // One process adds each chunk's exits as it is merged; ranks keep them until all are in.
        std::vector<std::vector<PilotExit>> exits(split ? static_cast<size_t>(chunks * m_budget.incidences)
                                                        : 0);
        run_ordered<std::vector<PilotExit>>(
            m_report.threads, static_cast<int64_t>(mine.size()),
            [&](int64_t item) {
                std::vector<PilotExit> out;
                if (stop_requested()) return out;
                const int64_t chunk = mine[static_cast<size_t>(item)];
                const size_t inc = static_cast<size_t>(chunk / chunks);
                const int64_t first = (chunk % chunks) * kChunkRays;
                const int64_t count = std::min(kChunkRays, pilot_rays - first);
                Rng rng(m_report.ray_seed,
                        streams::pilot_chunk(stream_incidence(inc), static_cast<uint64_t>(chunk % chunks)));
                const std::optional<RayPoints> points = ray_points(inc, true);
                PathDraws draws;
                PathOutcome o;
                for (int64_t k = 0; k < count; ++k) {
                    if (points) points->draws(first + k, draws);
                    trace(inc, first + k, rng, o, points ? &draws : nullptr);
                    if (o.kind != ExitKind::Top && o.kind != ExitKind::Bottom) continue;
                    double w = 0;
                    for (int i = 0; i < o.wavelength_count; ++i)
                        w += o.weight[i];
                    out.push_back({o.direction, w / o.wavelength_count, o.kind == ExitKind::Bottom});
                }
                return out;
            },
            [&](int64_t item, std::vector<PilotExit>& out) {
                const size_t chunk = static_cast<size_t>(mine[static_cast<size_t>(item)]);
                if (split) {
                    exits[chunk] = std::move(out);  // until every rank's are here
                    return;
                }
                add_pilot_exits(chunk, static_cast<size_t>(chunks), out);
            },
            [&](int64_t merged) { report_progress(std::min(merged * kChunkRays, m_progress_pilot)); });
        if (stop_requested()) stop_before_main_pass();  // a pilot cut short refines nothing
        if (split) {
            const Clock::time_point tx = Clock::now();
            share_pilot_exits(mine, exits);
            m_report.exchange_seconds += seconds_since(tx);
            for (size_t chunk = 0; chunk < exits.size(); ++chunk)
                add_pilot_exits(chunk, static_cast<size_t>(chunks), exits[chunk]);
        }
        m_report.pilot_rays_per_incidence = pilot_rays;
        m_report.pilot_seconds += seconds_since(tp);
        const Clock::time_point tr = Clock::now();
        m_table->set_ray_counts(static_cast<uint64_t>(pilot_rays), static_cast<uint64_t>(m_budget.rays));
        m_table->refine();
        m_report.refine_seconds += seconds_since(tr);
    }

    /// A run resumed in its main pass: the domes its pilot refined, from the checkpoint, in place
    /// of tracing the pilot again (the same domes: refine() is deterministic, and set_domes numbers
    /// their leaves as it does).
    void restore_refinement(const Checkpoint& c) {
        start_table();
        const int depth = capture_settings(m_model).max_depth;
        m_table->set_domes(
            GeodesicDome::from_split_bits(c.reflection_splits, depth, m_options.checkpoint_path),
            GeodesicDome::from_split_bits(c.transmission_splits, depth, m_options.checkpoint_path));
        m_report.pilot_rays_per_incidence = m_budget.pilot_rays;
        m_report.pilot_from_checkpoint = true;
    }

    /// An empty tally of incidence inc, with the table's domes when a table is captured.
    IncidenceTally make_tally(size_t inc) const {
        if (!m_table) return IncidenceTally(wavelength_count());
        DomeCapture top{&m_table->dome(false), m_table->frame(inc, false)};
        DomeCapture bottom;
        if (m_model.capture.transmission) bottom = {&m_table->dome(true), m_table->frame(inc, true)};
        return IncidenceTally(wavelength_count(), top, bottom);
    }

    /// The main pass: every chunk's tally merged into its incidence's open block in chunk order,
    /// a block merged into the incidence's tally when its last chunk is in. With
    /// capture.stop_when "median" or "p90" it runs a block at a time, and an incidence whose
    /// statistic of facet errors has reached target_rel_error after a block traces no more.
    /// Chunk k of an incidence is the same rays whichever round traces it and merges in the same
    /// order, so a run that never reaches its target is the run with the fixed count, table byte
    /// for byte. A share traces only its blocks (owns_block); under mpirun rank 0 merges every
    /// rank's blocks in order after each round.
    void capture(const Checkpoint* resume) {
        m_open.clear();
        for (size_t i = 0; i < m_incidences.size(); ++i) {
            IncidenceResult r;
            r.incidence = m_incidences[i];
            r.mode = m_setups[i].mode;
            r.tally = make_tally(i);
            m_open.push_back(make_tally(i));
            // A checkpoint taken between the sides holds the finished front and nothing of the back.
            const bool load = resume && !(resume->merged == 0 && resume->tallies.empty());
            if (load &&
                (resume->tallies.size() != m_incidences.size() ||
                 resume->open_blocks.size() != m_incidences.size() ||
                 !r.tally.load(resume->tallies[i].bytes.data(), resume->tallies[i].bytes.size()) ||
                 !m_open[i].load(resume->open_blocks[i].bytes.data(), resume->open_blocks[i].bytes.size())))
                throw Error(m_model.name + ": the checkpoint's tallies do not fit this capture");
            results().push_back(std::move(r));
        }
        const bool adaptive = m_model.capture.stop_when != StopWhen::Rays && m_table;
        const int64_t step = adaptive ? 1 : m_budget.blocks;  // blocks per round
        std::vector<size_t> active(m_incidences.size());
        for (size_t i = 0; i < active.size(); ++i)
            active[i] = i;
        // A resumed run takes up the checkpoint's round after its last merged item; the
        // incidences that round does not trace had reached their targets before it.
        int64_t first_round = 0, skip = 0;
        if (resume) {
            first_round = resume->round_block;
            skip = resume->merged;
            if (first_round < 0 || first_round >= std::max<int64_t>(1, m_budget.blocks) ||
                first_round % step != 0 || resume->active.empty() ||
                resume->active.back() >= m_incidences.size() ||
                !std::is_sorted(resume->active.begin(), resume->active.end()))
                throw Error(m_model.name + ": the checkpoint's round (block " + std::to_string(first_round) +
                            ") does not fit this capture");
            active.assign(resume->active.begin(), resume->active.end());
            for (size_t i = 0; i < m_incidences.size(); ++i)
                if (!std::binary_search(active.begin(), active.end(), i)) results()[i].reached_target = true;
        }
        int64_t traced = m_progress_pilot;  // rays of this process so far, for progress
        struct Item {
            size_t inc;
            int64_t chunk, block;
            bool last;  // the block's last chunk
        };
        for (int64_t b0 = first_round; b0 < m_budget.blocks && !active.empty(); b0 += step) {
            if (b0 != first_round) skip = 0;  // only the resumed round holds merged items
            std::vector<Item> items;          // incidence-major, chunk order
            for (size_t inc : active)
                for (int64_t b = b0; b < std::min(m_budget.blocks, b0 + step); ++b)
                    if (owns_block(inc, b))
                        for (int64_t c = b * m_budget.block_chunks; c < m_budget.block_end(b); ++c)
                            items.push_back({inc, c, b, c + 1 == m_budget.block_end(b)});
            if (skip > static_cast<int64_t>(items.size()))
                throw Error(m_model.name + ": the checkpoint holds more rays than this capture");
            std::vector<int64_t> rays_before(items.size() + 1, 0);  // for progress
            for (size_t k = 0; k < items.size(); ++k)
                rays_before[k + 1] = rays_before[k] + m_budget.chunk_rays(items[k].chunk);
            run_ordered<IncidenceTally>(
                m_report.threads, static_cast<int64_t>(items.size()) - skip,
                [&](int64_t item) {
                    const Item& it = items[static_cast<size_t>(item + skip)];
                    if (m_interrupted) return make_tally(it.inc);
                    const int64_t first = it.chunk * kChunkRays;
                    const int64_t count = m_budget.chunk_rays(it.chunk);
                    IncidenceTally tally = make_tally(it.inc);
                    const int64_t batch = batch_rays(it.inc);
                    if (batch > 0) tally.start_batches();
                    Rng rng(m_report.ray_seed, streams::capture_chunk(stream_incidence(it.inc),
                                                                      static_cast<uint64_t>(it.chunk)));
                    const std::optional<RayPoints> points = ray_points(it.inc, false);
                    PathDraws draws;
                    PathOutcome outcome;
                    for (int64_t k = 0; k < count; ++k) {
                        if (points) points->draws(first + k, draws);
                        trace(it.inc, first + k, rng, outcome, points ? &draws : nullptr);
                        tally.add(outcome);
                        if (batch > 0 && (first + k + 1) % batch == 0) tally.close_batch();
                    }
                    if (batch > 0) tally.close_batch();
                    return tally;
                },
                [&](int64_t item_, IncidenceTally& tally) {
                    const int64_t item = item_ + skip;
                    const Item& it = items[static_cast<size_t>(item)];
                    m_open[it.inc].merge(tally);
                    if (it.last) {
                        close_block(it.inc, it.block);
                        m_open[it.inc] = make_tally(it.inc);
                    }
                    // A stop is saved here, at the item just merged, and the pass then runs out
                    // (items not begun return at once; the caller throws). Throwing from here
                    // would leave the merged item pending, to be merged again.
                    if (m_options.checkpoint_path.empty() || m_interrupted) return;
                    const bool stop = stop_requested();
                    if (stop || seconds_since(m_last_checkpoint) >= m_options.checkpoint_every_s)
                        write_checkpoint_now(b0, active, item + 1);
                    if (stop) m_interrupted = true;
                },
                [&](int64_t merged) {
                    report_progress(traced + rays_before[static_cast<size_t>(merged + skip)] -
                                    rays_before[static_cast<size_t>(skip)]);
                });
            if (m_interrupted) throw interrupted();
            traced += rays_before.back();
            const Clock::time_point tx = Clock::now();
            if (m_options.ranks && shares() > 1)
                gather_blocks(active, b0, std::min(m_budget.blocks, b0 + step));
            if (!adaptive) {
                m_report.exchange_seconds += seconds_since(tx);
                break;
            }
            std::vector<size_t> still;
            if (finishes())
                for (size_t inc : active) {
                    IncidenceResult& r = results()[inc];
                    const FacetErrorStats e = facet_errors(r.tally);
                    const double stat = m_model.capture.stop_when == StopWhen::Median ? e.median : e.p90;
                    if (e.facets > 0 && stat <= m_model.capture.target_rel_error)
                        r.reached_target = true;
                    else
                        still.push_back(inc);
                }
            if (m_options.ranks && shares() > 1) share_active(still);
            m_report.exchange_seconds += seconds_since(tx);
            active = std::move(still);
        }
    }

    /// Block `block` of incidence inc is complete in m_open[inc]: merged into the incidence's
    /// tally in one process, kept (as bytes) for the merge when the capture is shared.
    void close_block(size_t inc, int64_t block) {
        m_traced_rays += m_open[inc].rays();
        m_traced_segments += m_open[inc].segments();
        if (!sharded() && shares() == 1) {
            results()[inc].tally.merge(m_open[inc]);
            return;
        }
        ShardBlock b;
        b.incidence = static_cast<uint32_t>(inc);
        b.block = static_cast<uint32_t>(block);
        m_open[inc].save(b.tally);
        m_blocks.push_back(std::move(b));
    }

    /// Under mpirun, after a round of blocks [b0, b1) of the active incidences: every rank sends
    /// its blocks to rank 0, which merges all of them in (incidence, block) order -- the order
    /// one process merges them in.
    void gather_blocks(const std::vector<size_t>& active, int64_t b0, int64_t b1) {
        RankGroup& ranks = *m_options.ranks;
        if (!finishes()) {
            for (const ShardBlock& b : m_blocks)
                ranks.send(0, b.tally);
            m_blocks.clear();
            return;
        }
        size_t own = 0;
        for (size_t inc : active)
            for (int64_t b = b0; b < b1; ++b) {
                const int owner =
                    static_cast<int>((static_cast<int64_t>(inc) * m_budget.blocks + b) % shares());
                const std::vector<uint8_t> bytes =
                    owner == 0 ? std::move(m_blocks.at(own++).tally) : ranks.receive(owner);
                IncidenceTally t = make_tally(inc);
                if (!t.load(bytes.data(), bytes.size()))
                    throw Error(m_model.name + ": rank " + std::to_string(owner) + "'s block " +
                                std::to_string(b) + " of incidence " + std::to_string(inc) +
                                " does not fit this capture");
                results()[inc].tally.merge(t);
            }
        m_blocks.clear();
    }

    /// Rank 0's decision of which incidences trace on (capture.stop_when), on every rank.
    void share_active(std::vector<size_t>& still) {
        std::vector<uint8_t> bytes;
        for (size_t inc : still)
            put_value<uint32_t>(bytes, static_cast<uint32_t>(inc));
        m_options.ranks->broadcast(bytes);
        ByteReader in(bytes.data(), bytes.size());
        still.clear();
        for (uint32_t inc = 0; in.get(inc);)
            still.push_back(inc);
    }

    /// The side's estimates and its table; a shard's blocks and domes instead; nothing on the
    /// ranks that do not finish.
    void collect_results() {
        if (sharded()) {
            ShardSide side;
            side.reflection_splits = m_table->dome(false).split_bits();
            side.transmission_splits = m_table->dome(true).split_bits();
            for (const PathSetup& s : m_setups)
                side.modes.push_back(static_cast<int32_t>(s.mode));
            side.blocks = std::move(m_blocks);
            m_report.shard->sides.push_back(std::move(side));
        }
        if (!finishes()) {
            results().clear();
            m_report.rays += m_traced_rays;
            m_report.segments += m_traced_segments;
            m_traced_rays = m_traced_segments = 0;
            return;
        }
        m_traced_rays = m_traced_segments = 0;
        for (IncidenceResult& r : results()) {
            m_report.rays += r.tally.rays();
            m_report.segments += r.tally.segments();
        }
        if (!m_table) {
            for (IncidenceResult& r : results())
                fill_estimates(r);
            return;
        }
        TableData side =
            finish_side(*m_table, results(), table_recipe(m_model, m_report.seed), m_report.dropped_energy);
        if (m_back)
            m_report.table->back = std::make_shared<const TableData>(std::move(side));
        else
            m_report.table = std::move(side);
    }

    const ModelSpec& m_model;
    const SimOptions& m_options;
    const std::vector<Incidence> m_incidences;
    const RayBudget m_budget;
    Report m_report;
    std::unique_ptr<SampleScene> m_scene;
    std::vector<PathSetup> m_setups;
    std::optional<TableBuilder> m_table;
    bool m_back = false;  // capturing the back (capture.sides "both", after the front)
    Clock::time_point m_last_checkpoint;
    std::atomic<bool> m_interrupted{false};            // a stop was saved: the pass runs out
    std::unique_ptr<TableData> m_front;                // a resumed back's front, whose domes its tallies use
    std::vector<IncidenceTally> m_open;                // per incidence, the block being merged
    std::vector<ShardBlock> m_blocks;                  // a share's closed blocks, in (incidence, block) order
    int64_t m_traced_rays = 0, m_traced_segments = 0;  // traced by this process on this side
    int64_t m_progress_pilot = 0, m_progress_all = 1;  // this process's rays of the side
};

}  // namespace

std::unique_ptr<SampleScene> build_sample_scene(const ModelSpec& model, uint64_t seed, Json& realised) {
    SceneBuilder builder(model.materials, model.wavelengths_nm, model.tile_x_um, model.tile_y_um,
                         model.backing, model.file);
    double z = 0;
    for (size_t i = 0; i < model.components.size(); ++i) {
        Component& c = *model.components[i];
        z = c.build(builder, z, streams::component_seed(seed, i));
        Json r = c.realised();
        r["type"] = c.type();
        realised.push_back(r);
    }
    return builder.commit(z);
}

bool is_dispersive(const SampleScene& scene) {
    const auto varies = [](const std::vector<double>& v) {
        for (double x : v)
            if (x != v.front()) return true;
        return false;
    };
    for (const Medium& m : scene.media()) {
        for (const auto& e : m.eta)
            if (e.real() != m.eta.front().real()) return true;
        // A turbid medium's free paths and scattering angles are drawn for one wavelength.
        if (m.scattering && (varies(m.scattering_per_um) || varies(m.hg_g))) return true;
    }
    return false;
}

PolarizationMode choose_mode(Polarization light, const SampleScene& scene, bool normal_incidence,
                             bool force_stokes) {
    if (force_stokes) return PolarizationMode::Stokes;
    const SurfaceOrientations& o = scene.orientations();
    if (scene.backing() == Backing::White || o.oblique) return PolarizationMode::Stokes;
    // A turbid medium turns light out of every plane of incidence (and depolarises it).
    for (const Medium& m : scene.media())
        if (m.scattering) return PolarizationMode::Stokes;
    if (o.vertical && !normal_incidence) return PolarizationMode::Stokes;
    if (normal_incidence) return PolarizationMode::ScalarNormal;
    switch (light) {
    case Polarization::S:
        return PolarizationMode::ScalarS;
    case Polarization::P:
        return PolarizationMode::ScalarP;
    default:
        return PolarizationMode::ScalarSP;
    }
}

bool floor_open_to_air(const SampleScene& scene) {
    return scene.backing() == Backing::None && scene.floor_medium() == kAirMedium;
}

RunSeeds run_seeds(const ModelSpec& model, int64_t seed, int64_t ray_seed) {
    RunSeeds s;
    s.seed = seed >= 0 ? static_cast<uint64_t>(seed) : model.seed;
    s.ray_seed = ray_seed >= 0 ? static_cast<uint64_t>(ray_seed) : s.seed;
    return s;
}

Report simulate(const ModelSpec& model, const SimOptions& options) {
    return Simulation(model, options).run();
}

void fill_estimates(IncidenceResult& r) {
    const int nl = r.tally.wavelengths();
    r.reflectance.clear();
    r.transmittance.clear();
    r.absorptance.clear();
    r.lost.clear();
    for (int l = 0; l < nl; ++l) {
        r.reflectance.push_back(r.tally.reflectance(l));
        r.transmittance.push_back(r.tally.transmittance(l));
        r.absorptance.push_back(r.tally.absorptance(l));
        r.lost.push_back(r.tally.lost(l));
    }
    const FacetErrorStats e = facet_errors(r.tally);
    r.facet_rel_stderr_median = e.median;
    r.facet_rel_stderr_p90 = e.p90;
}

TableData finish_side(TableBuilder& builder, std::vector<IncidenceResult>& results, const TableRecipe& recipe,
                      double& dropped) {
    for (size_t i = 0; i < results.size(); ++i) {
        IncidenceResult& r = results[i];
        fill_estimates(r);
        std::vector<double> a, ae, t, te;
        for (size_t l = 0; l < r.reflectance.size(); ++l) {
            a.push_back(r.reflectance[l].mean);
            ae.push_back(r.reflectance[l].stderr_);
            t.push_back(r.transmittance[l].mean);
            te.push_back(r.transmittance[l].stderr_);
        }
        builder.set_result(i, static_cast<uint64_t>(r.tally.rays()), r.tally.dome_top(),
                           recipe.transmission ? &r.tally.dome_bottom() : nullptr, a, ae, t, te,
                           r.tally.rays_per_wavelength(), r.tally.batch_counts());
    }
    TableData side = builder.finish(recipe.name, recipe.seed, recipe.polarization, recipe.isotropic,
                                    recipe.isotropy_assumed);
    dropped += builder.dropped_energy();
    return side;
}

namespace {

/// The per-incidence entries of the report.
Json incidence_list(const std::vector<IncidenceResult>& results) {
    Json list = Json::array();
    for (const IncidenceResult& r : results) {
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
        if (r.tally.dome_top().stats.size() > 0) {
            e["facet_rel_stderr_median"] = r.facet_rel_stderr_median;
            e["facet_rel_stderr_p90"] = r.facet_rel_stderr_p90;
            e["reached_target_rel_error"] = r.reached_target;
        }
        list.push_back(e);
    }
    return list;
}

}  // namespace

Json Report::to_json() const {
    Json j;
    j["model"] = model_name;
    j["wavelengths_nm"] = wavelengths_nm;
    j["rays"] = rays;
    j["segments"] = segments;
    j["seconds"] = seconds;
    j["build_seconds"] = build_seconds;
    j["stop_when"] = stop_when;
    j["sampling"] = sampling;
    if (resumed_side >= 0)
        j["resumed"] = {{"side", resumed_side == 1 ? "back" : "front"},
                        {"round_block", resumed_round_block},
                        {"items", resumed_items},
                        {"pilot", pilot_from_checkpoint ? "from the checkpoint" : "traced again"}};
    if (checkpoints_written > 0) j["checkpoints_written"] = checkpoints_written;
    j["rays_per_second"] = seconds > 0 ? static_cast<double>(rays) / seconds : 0.0;
    j["threads"] = threads;
    if (ranks > 1) j["ranks"] = ranks;
    if (exchange_seconds > 0) j["exchange_seconds"] = exchange_seconds;
    if (shard) {
        size_t blocks = 0;
        for (const ShardSide& side : shard->sides)
            blocks += side.blocks.size();
        j["shard"] = {{"index", shard->spec.index + 1},
                      {"count", shard->spec.count},
                      {"blocks", blocks},
                      {"blocks_per_incidence", shard->blocks_per_incidence}};
    }
    j["seed"] = seed;
    j["ray_seed"] = ray_seed;
    j["primitives"] = primitives;
    j["sample_height_um"] = z_top_um;
    j["components"] = components;
    j["sheet"] = sheet;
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
        if (table->back)
            j["table"]["back"] = {{"reflection_leaves", table->back->reflection.dome.leaf_count()},
                                  {"reflection_entries", table->back->reflection.entries()},
                                  {"transmission_leaves", table->back->transmission.dome.leaf_count()},
                                  {"transmission_entries", table->back->transmission.entries()}};
    }
    j["incidences"] = incidence_list(incidences);
    if (!back_incidences.empty()) j["back_incidences"] = incidence_list(back_incidences);
    return j;
}

}  // namespace folio
