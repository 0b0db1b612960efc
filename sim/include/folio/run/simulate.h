#pragma once
// Runs a model: builds its sample once, traces rays_per_incidence rays per incidence over all
// threads, and reports reflectance, transmittance and absorptance with standard errors.
// The same seed gives the same estimates whatever the thread count, and however the capture is
// shared out (shards, mpirun ranks): rays come in fixed chunks, each with its own random stream,
// chunks are summed in order into fixed blocks and blocks in order into the incidence
// (shard_state.h).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "folio/capture/tally.h"
#include "folio/gbrdf_format.h"
#include "folio/model/model_spec.h"
#include "folio/run/checkpoint.h"
#include "folio/run/rank_group.h"
#include "folio/run/shard_state.h"
#include "folio/table_builder.h"

namespace folio {

struct SimOptions {
    int64_t rays = 0;   ///< rays per incidence; 0 keeps the model's rays_per_incidence
    int64_t seed = -1;  ///< -1 keeps the model's seed
    /// The rays' streams from this seed instead of the sample's: the same sheet traced with
    /// other rays (repeats that show the Monte Carlo error alone); -1: the seed.
    int64_t ray_seed = -1;
    int threads = 0;                     ///< 0: all hardware threads
    bool force_stokes = false;           ///< never leave the Stokes vector out (tests of what is left out)
    bool force_all_wavelengths = false;  ///< trace wavelengths together even if dispersive (tests only)
    bool capture_table = false;          ///< pilot pass, adaptive dome and the tagged table (Report::table)
    /// Trace a pad of this many copies of the sheet (PathSetup::pad_sheets); the floor must be
    /// open to air. R and T (and the table) are then the pad's.
    int pad_sheets = 1;
    TransportLimits limits;
    /// Called now and then with (rays done, rays in all); from the calling thread.
    std::function<void(int64_t, int64_t)> progress;
    /// Checkpoints (checkpoint.h): written to checkpoint_path every checkpoint_every_s seconds of
    /// the main pass, at the end of a two-sided capture's front, and when *stop_requested turns
    /// true (the run then throws folio::Error saying where its state is; a stop in a pilot
    /// abandons it, and the resumed run traces it again); resume continues one.
    std::string checkpoint_path;
    double checkpoint_every_s = 60;
    CheckpointKey checkpoint_key;
    const Checkpoint* resume = nullptr;
    const std::atomic<bool>* stop_requested = nullptr;
    /// A share of the capture (shard_state.h): with shard.count > 0 the run traces the whole
    /// pilot and only its share's blocks, and returns them (Report::shard) instead of a table;
    /// merge_shards() (shard.h) makes the table of all shares.
    ShardSpec shard;
    /// Processes sharing the capture (mpirun): each traces its share of the pilot and of the
    /// blocks; rank 0 merges them in order and returns the report and table of a single process,
    /// byte for byte; the other ranks' reports hold no results.
    RankGroup* ranks = nullptr;
};

struct IncidenceResult {
    Incidence incidence;
    PolarizationMode mode = PolarizationMode::Stokes;
    std::vector<Estimate> reflectance, transmittance, absorptance, lost;
    IncidenceTally tally;
    /// Of the reflection facets (a table capture), at the end: stderr / value, median and 90th
    /// percentile over facets and wavelengths; whether capture.stop_when's target was reached.
    double facet_rel_stderr_median = 0, facet_rel_stderr_p90 = 0;
    bool reached_target = false;
};

struct Report {
    std::string model_name;
    std::vector<double> wavelengths_nm;
    int64_t rays = 0, segments = 0;
    double seconds = 0, build_seconds = 0;
    std::string stop_when = "rays";  ///< capture.stop_when of the run
    /// capture.sampling: "random", or "sobol" (quasi-random first draws; standard errors from
    /// the spread between batches of 512 rays)
    std::string sampling = "random";
    /// A resumed run: the checkpoint's side, round (its first block) and the items of that round
    /// it continued from (side -1: not resumed); checkpoints this run wrote.
    int resumed_side = -1;
    int64_t resumed_round_block = 0, resumed_items = 0;
    bool pilot_from_checkpoint = false;  ///< the refined domes were the checkpoint's (no pilot traced)
    int checkpoints_written = 0;
    int threads = 1;
    int ranks = 1;  ///< processes that shared the capture (mpirun), or shards merged
    /// Under mpirun: this rank's time exchanging pilot exits and blocks (waits for the others
    /// included) and merging the others' blocks.
    double exchange_seconds = 0;
    uint64_t seed = 0;
    uint64_t ray_seed = 0;  ///< the seed of the rays' streams (the seed unless --ray-seed)
    bool dispersive = false;
    size_t primitives = 0;
    double z_top_um = 0;
    Json components = Json::array();  ///< what each component realised
    Json sheet;                       ///< caliper and basis weight (sheet_summary)
    std::vector<IncidenceResult> incidences;
    /// capture.sides "both": the back's, in the frame of the sheet turned over (flip_side).
    std::vector<IncidenceResult> back_incidences;

    /// The captured table (capture_table): its data, the pilot's size and what the capture cost.
    std::optional<TableData> table;
    int64_t pilot_rays_per_incidence = 0;
    double pilot_seconds = 0, refine_seconds = 0;
    double dropped_energy = 0;
    /// A share's run (SimOptions::shard): its blocks, to be merged; `table` is then empty.
    std::optional<ShardCapture> shard;

    Json to_json() const;
};

Report simulate(const ModelSpec& model, const SimOptions& options = {});

/// The seeds a run uses: the sample's (the model's unless `seed` >= 0) and the rays' streams'
/// (the sample's unless `ray_seed` >= 0).
struct RunSeeds {
    uint64_t seed = 0, ray_seed = 0;
};
RunSeeds run_seeds(const ModelSpec& model, int64_t seed, int64_t ray_seed);

/// What a side's table is told when it is finished (TableBuilder::finish).
struct TableRecipe {
    std::string name;
    uint64_t seed = 0;
    Polarization polarization = Polarization::Unpolarized;
    bool isotropic = true, isotropy_assumed = false, transmission = false;
};

/// The model's table recipe (with the run's seed) and dome settings.
TableRecipe table_recipe(const ModelSpec& model, uint64_t seed);
CaptureSettings capture_settings(const ModelSpec& model);

/// R, T, A and lost energy per wavelength and the facet-error statistics of r's finished tally.
void fill_estimates(IncidenceResult& r);
/// Every incidence's estimates (fill_estimates) and tallies handed to `builder`, whose domes the
/// tallies are on, and the side's table; the energy it drops is added to `dropped`.
TableData finish_side(TableBuilder& builder, std::vector<IncidenceResult>& results, const TableRecipe& recipe,
                      double& dropped);

}  // namespace folio
