#pragma once
// A capture's checkpoint (folio-sim run --checkpoint / --resume; docs/tools.md): what a run has
// merged so far, so that a run killed at any moment continues from its last checkpoint to the
// table of an uninterrupted run, byte for byte.
//
// Why that holds: the main pass is a sequence of work items (incidence-major, chunk order),
// chunk k of incidence i always the same rays (its random stream is (seed, i, k)), merged in
// item order into the open block of its incidence, a block merged into the incidence's tally
// when its last chunk is in (simulate.cpp). The state after M items -- the tallies and the open
// blocks -- is therefore a function of M alone, and a run that loads it and merges items M, M+1, ... repeats
// the uninterrupted run's arithmetic exactly. The sample and the paths are deterministic too: a
// resumed run rebuilds them instead of storing them. The pilot is deterministic as well, but it
// is a tenth of the rays: the checkpoint keeps what it decided, the refined domes, and a run
// resumed in the main pass does not trace it again. No random-number state is stored --
// there is none beyond the item index.
//
// Layout (a state file, state_file.h: little-endian, checksummed, written atomically):
// "FOLIOCKP", u32 version 4, the key (folio version string, u64 model hash, u64 seed, i64 rays
// per incidence, u8 table), u8 side (0 front, 1 back), the side's refined reflection and
// transmission domes (split bits, StateWriter::put_bits; none before its pilot has run), i64
// the round's first block, u32 the round's incidences and their indices (u32 each), i64 items
// of that round merged, u32 incidences and their tallies (IncidenceTally::save), the same for their open
// blocks; on the back side also the finished front: its table (.gbrdf bytes), its tallies, polarisation modes
// and whether each reached its target, and the front's dropped energy; then the CRC-32.
//
// Rounds: with capture.stop_when "median" or "p90" the main pass runs a block at a time and
// after each block the incidences at their target stop, so the items of a round depend on the
// rounds before it. Which incidences stopped is a function of the tallies after each round, as
// deterministic as the tallies; the checkpoint names the round it was taken in and the
// incidences that round traces, and the resumed run takes up that round at the item after the
// last one merged. A fixed-count capture is one round of every block and every incidence.
#include <cstdint>
#include <string>
#include <vector>

#include "folio/capture/tally.h"
#include "folio/fnv1a.h"

namespace folio {

/// What a checkpoint must match to be resumed: the same Folio, model, seed, rays and capture.
struct CheckpointKey {
    std::string version;
    uint64_t model_hash = 0;  ///< fnv1a_64 of the model file's JSON, canonically dumped
    uint64_t seed = 0;
    uint64_t ray_seed = 0;  ///< the rays' streams' (the seed unless --ray-seed)
    int64_t rays = 0;
    bool table = false;
};

/// A tally's counters and statistics without its dome pointers (the resumed run's own domes,
/// rebuilt by the same pilot, are attached when it is loaded).
struct SavedTally {
    std::vector<uint8_t> bytes;
};

struct Checkpoint {
    CheckpointKey key;
    int side = 0;  ///< 0: the front (or the only side); 1: the back of a two-sided capture
    /// The side's refined domes (GeodesicDome::split_bits); empty before its pilot has run.
    std::vector<bool> reflection_splits, transmission_splits;
    int64_t round_block = 0;       ///< the first block of the round the checkpoint was taken in
    std::vector<uint32_t> active;  ///< the incidences that round traces, ascending
    int64_t merged = 0;            ///< items of that round merged into `tallies` and `open_blocks`
    std::vector<SavedTally> tallies;
    std::vector<SavedTally> open_blocks;  ///< per incidence, the chunks merged since its last block
    // side 1 only: the finished front
    std::vector<uint8_t> front_table;
    std::vector<SavedTally> front_tallies;
    std::vector<int> front_modes;        ///< PolarizationMode per front incidence
    std::vector<uint8_t> front_reached;  ///< per front incidence: it stopped at its target
    double front_dropped_energy = 0;
};

class StateWriter;
class StateReader;
/// The key in a state file (a checkpoint's, a shard's) and the check that refuses another's,
/// naming the file, what differs (the expected value called `expected_is`, e.g. "this run") and
/// what to do (`advice`).
void put_capture_key(StateWriter& w, const CheckpointKey& key);
CheckpointKey get_capture_key(StateReader& r);
void check_capture_key(const CheckpointKey& saved, const CheckpointKey& expected, const std::string& path,
                       const std::string& what, const std::string& expected_is, const std::string& advice);

void write_checkpoint(const Checkpoint& c, const std::string& path);
/// Reads and validates (magic, version, checksum, sizes) and refuses a checkpoint whose key
/// differs from `expected`, naming the file and what differs.
Checkpoint read_checkpoint(const std::string& path, const CheckpointKey& expected);

}  // namespace folio
