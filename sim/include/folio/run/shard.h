#pragma once
// Shard files (folio-sim run --shard I/N -o SHARD; folio-table merge SHARD... -o TABLE;
// docs/tools.md): what one share of a capture traced (shard_state.h) with everything the merge
// needs to finish the table without the model or the sample -- the capture's key, the table's
// recipe and settings, the wavelengths and incidences, per side the refined domes, the
// polarisation modes and the share's blocks -- and the share's own report.
//
// Layout (a state file, state_file.h): "FOLIOSHD", u32 version 1, the capture key
// (checkpoint.h), u32 share index (0-based), u32 shares, i64 blocks per incidence, the recipe
// (name, i32 polarisation, u8 isotropic, u8 isotropy assumed, u8 transmission), i32 max depth,
// i32 base depth, f64 target error, u32 + f64 wavelengths, u32 + 2 f64 incidences (theta, phi
// in degrees), u32 sides, per side the two domes' split bits (u64 count, then bytes, bit k of
// byte k/8), u32 + i32 modes, u32 blocks of (u32 incidence, u32 block, tally bytes); the
// share's report (JSON text); the CRC-32.
#include <string>
#include <utility>
#include <vector>

#include "folio/run/simulate.h"

namespace folio {

struct ShardFile {
    CheckpointKey key;
    ShardCapture capture;
    TableRecipe recipe;
    CaptureSettings settings;
    std::vector<double> wavelengths_nm;
    std::vector<std::pair<double, double>> incidences_deg;
    std::string report_json;
};

/// The shard file of a share's run (simulate with SimOptions::shard); `key` is the run's.
ShardFile shard_file(const Report& share, const ModelSpec& model, const CheckpointKey& key);
void write_shard(const ShardFile& s, const std::string& path);
ShardFile read_shard(const std::string& path);
bool is_shard_file(const std::string& path);

/// The report and table of all shares of one capture: the blocks merged in (incidence, block)
/// order, so the table is the one a single process makes with the same seed, byte for byte.
/// Throws folio::Error naming the file when a shard is of another capture, a share is missing
/// or given twice, or a shard's blocks are not its share's.
Report merge_shards(const std::vector<std::string>& paths);

}  // namespace folio
