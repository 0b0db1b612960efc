#include "folio/run/checkpoint.h"

#include "folio/error.h"
#include "folio/state_file.h"

namespace folio {
namespace {

const StateKind kCheckpoint{{'F', 'O', 'L', 'I', 'O', 'C', 'K', 'P'}, 5, "checkpoint", "folio-sim"};

void put_tallies(StateWriter& w, const std::vector<SavedTally>& t) {
    w.put<uint32_t>(static_cast<uint32_t>(t.size()));
    for (const SavedTally& s : t)
        w.put_bytes(s.bytes);
}
std::vector<SavedTally> get_tallies(StateReader& r) {
    std::vector<SavedTally> t(r.get<uint32_t>());
    for (SavedTally& s : t)
        s.bytes = r.bytes();
    return t;
}

}  // namespace

void put_capture_key(StateWriter& w, const CheckpointKey& key) {
    w.put_string(key.version);
    w.put<uint64_t>(key.model_hash);
    w.put<uint64_t>(key.seed);
    w.put<uint64_t>(key.ray_seed);
    w.put<int64_t>(key.rays);
    w.put<uint8_t>(key.table ? 1 : 0);
}

CheckpointKey get_capture_key(StateReader& r) {
    CheckpointKey k;
    k.version = r.string();
    k.model_hash = r.get<uint64_t>();
    k.seed = r.get<uint64_t>();
    k.ray_seed = r.get<uint64_t>();
    k.rays = r.get<int64_t>();
    k.table = r.get<uint8_t>() != 0;
    return k;
}

void check_capture_key(const CheckpointKey& saved, const CheckpointKey& expected, const std::string& path,
                       const std::string& what, const std::string& expected_is, const std::string& advice) {
    const auto refuse = [&](const std::string& of, const std::string& a, const std::string& b) {
        throw Error(path + ": the " + what + " is of another " + of + " (" + a + ", " + expected_is + " " +
                    b + "); " + advice);
    };
    if (saved.version != expected.version) refuse("folio-sim version", saved.version, expected.version);
    if (saved.model_hash != expected.model_hash) refuse("model", "a different model file", "this one");
    if (saved.seed != expected.seed)
        refuse("seed", std::to_string(saved.seed), std::to_string(expected.seed));
    if (saved.ray_seed != expected.ray_seed)
        refuse("ray seed", std::to_string(saved.ray_seed), std::to_string(expected.ray_seed));
    if (saved.rays != expected.rays)
        refuse("ray count", std::to_string(saved.rays), std::to_string(expected.rays));
    if (saved.table != expected.table)
        refuse("capture", saved.table ? "with a table" : "without a table",
               expected.table ? "with" : "without");
}

void write_checkpoint(const Checkpoint& c, const std::string& path) {
    StateWriter w(kCheckpoint);
    put_capture_key(w, c.key);
    w.put<uint8_t>(static_cast<uint8_t>(c.side));
    w.put_bits(c.reflection_splits);
    w.put_bits(c.transmission_splits);
    w.put<int64_t>(c.round_block);
    w.put<uint32_t>(static_cast<uint32_t>(c.active.size()));
    for (uint32_t i : c.active)
        w.put<uint32_t>(i);
    w.put<int64_t>(c.merged);
    put_tallies(w, c.tallies);
    put_tallies(w, c.open_blocks);
    if (c.side == 1) {
        w.put_bytes(c.front_table);
        put_tallies(w, c.front_tallies);
        w.put<uint32_t>(static_cast<uint32_t>(c.front_modes.size()));
        for (int m : c.front_modes)
            w.put<int32_t>(m);
        for (size_t i = 0; i < c.front_modes.size(); ++i)
            w.put<uint8_t>(i < c.front_reached.size() ? c.front_reached[i] : 0);
        w.put<double>(c.front_dropped_energy);
    }
    w.write(path);
}

Checkpoint read_checkpoint(const std::string& path, const CheckpointKey& expected) {
    StateReader r(path, kCheckpoint);
    Checkpoint c;
    c.key = get_capture_key(r);
    check_capture_key(
        c.key, expected, path, "checkpoint", "this run",
        "resume with the same model file, --seed, --ray-seed, --rays and -o as the run that wrote it");
    c.side = r.get<uint8_t>();
    c.reflection_splits = r.bits();
    c.transmission_splits = r.bits();
    c.round_block = r.get<int64_t>();
    c.active.resize(r.get<uint32_t>());
    for (uint32_t& i : c.active)
        i = r.get<uint32_t>();
    c.merged = r.get<int64_t>();
    c.tallies = get_tallies(r);
    c.open_blocks = get_tallies(r);
    if (c.side == 1) {
        c.front_table = r.bytes();
        c.front_tallies = get_tallies(r);
        c.front_modes.resize(r.get<uint32_t>());
        for (int& m : c.front_modes)
            m = r.get<int32_t>();
        c.front_reached.resize(c.front_modes.size());
        for (uint8_t& reached : c.front_reached)
            reached = r.get<uint8_t>();
        c.front_dropped_energy = r.get<double>();
    } else if (c.side != 0) {
        throw Error(path + ": checkpoint side " + std::to_string(c.side) + ", expected 0 or 1");
    }
    return c;
}

}  // namespace folio
