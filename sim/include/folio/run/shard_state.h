#pragma once
// A share of one capture, as a process that traced it hands it on (folio-sim run --shard I/N,
// or one rank under mpirun). The main pass of each incidence is a row of blocks, each a fixed
// run of consecutive chunks (simulate.cpp says how many); a block's tally is the sum of its
// chunks in order, and the incidence's tally the sum of its blocks in order. Which process
// traced a block changes none of that arithmetic, so blocks from any split of the work, merged
// in (incidence, block) order, give the table of one process byte for byte. Block b of
// incidence i is unit u = i * blocks_per_incidence + b; of N shares, share s traces the units
// with u mod N == s.
#include <cstdint>
#include <string>
#include <vector>

namespace folio {

/// Share `index` (0-based) of `count`; count 0: not a share (the whole capture).
struct ShardSpec {
    int index = 0, count = 0;
};
/// "I/N" with 1 <= I <= N (the CLI counts shares from 1, as job arrays usually do); throws
/// folio::Error naming `where` otherwise.
ShardSpec parse_shard_spec(const std::string& text, const std::string& where);

/// A block's tally (IncidenceTally::save) and where it belongs.
struct ShardBlock {
    uint32_t incidence = 0, block = 0;
    std::vector<uint8_t> tally;
};

/// What a share captured of one side of the sheet: the domes its pilot refined (split bits,
/// GeodesicDome::split_bits), every incidence's polarisation mode, and its blocks.
struct ShardSide {
    std::vector<bool> reflection_splits, transmission_splits;
    std::vector<int32_t> modes;
    std::vector<ShardBlock> blocks;
};

struct ShardCapture {
    ShardSpec spec;
    int64_t blocks_per_incidence = 0;
    std::vector<ShardSide> sides;  ///< the front, and the back of a two-sided capture
};

}  // namespace folio
