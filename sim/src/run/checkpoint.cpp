#include "folio/run/checkpoint.h"

#include <cstring>
#include <fstream>
#include <iterator>

#include "folio/byte_io.h"
#include "folio/crc32.h"
#include "folio/error.h"
#include "folio/output_file.h"

namespace folio {
namespace {

constexpr char kMagic[8] = {'F', 'O', 'L', 'I', 'O', 'C', 'K', 'P'};
constexpr uint32_t kVersion = 1;

void put_bytes(std::vector<uint8_t>& out, const std::vector<uint8_t>& b) {
    put_value<uint64_t>(out, b.size());
    out.insert(out.end(), b.begin(), b.end());
}

/// The checkpoint's values in order; running out of bytes is an error naming the file.
class Reader {
  public:
    Reader(const std::vector<uint8_t>& b, const std::string& path)
        : m_r(b.data(), b.size() - 4), m_path(path) {
        m_r.take(8);  // the magic, checked by the caller
    }
    template <class T> T get() {
        T v{};
        if (!m_r.get(v)) truncated();
        return v;
    }
    std::vector<uint8_t> bytes() {
        const uint64_t n = get<uint64_t>();
        const uint8_t* at = n <= m_r.remaining() ? m_r.take(static_cast<size_t>(n)) : nullptr;
        if (!at) truncated();
        return std::vector<uint8_t>(at, at + n);
    }

  private:
    [[noreturn]] void truncated() const {
        throw Error(m_path + ": checkpoint truncated at byte " + std::to_string(m_r.position()));
    }
    ByteReader m_r;
    const std::string& m_path;
};

void put_tallies(std::vector<uint8_t>& out, const std::vector<SavedTally>& t) {
    put_value<uint32_t>(out, static_cast<uint32_t>(t.size()));
    for (const SavedTally& s : t)
        put_bytes(out, s.bytes);
}
std::vector<SavedTally> get_tallies(Reader& r) {
    std::vector<SavedTally> t(r.get<uint32_t>());
    for (SavedTally& s : t)
        s.bytes = r.bytes();
    return t;
}

}  // namespace

void write_checkpoint(const Checkpoint& c, const std::string& path) {
    std::vector<uint8_t> out(kMagic, kMagic + sizeof(kMagic));
    put_value<uint32_t>(out, kVersion);
    put_bytes(out, std::vector<uint8_t>(c.key.version.begin(), c.key.version.end()));
    put_value<uint64_t>(out, c.key.model_hash);
    put_value<uint64_t>(out, c.key.seed);
    put_value<int64_t>(out, c.key.rays);
    put_value<uint8_t>(out, c.key.table ? 1 : 0);
    put_value<uint8_t>(out, static_cast<uint8_t>(c.side));
    put_value<int64_t>(out, c.merged);
    put_tallies(out, c.tallies);
    if (c.side == 1) {
        put_bytes(out, c.front_table);
        put_tallies(out, c.front_tallies);
        put_value<uint32_t>(out, static_cast<uint32_t>(c.front_modes.size()));
        for (int m : c.front_modes)
            put_value<int32_t>(out, m);
        put_value<double>(out, c.front_dropped_energy);
    }
    put_value<uint32_t>(out, crc32(out.data(), out.size()));
    write_output_bytes(path, out.data(), out.size());
}

Checkpoint read_checkpoint(const std::string& path, const CheckpointKey& expected) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the checkpoint");
    const std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (b.size() < 16 || std::memcmp(b.data(), kMagic, sizeof(kMagic)) != 0)
        throw Error(path + ": not a folio-sim checkpoint (expected \"FOLIOCKP\" at byte 0)");
    uint32_t stored = 0;
    std::memcpy(&stored, b.data() + b.size() - 4, 4);
    if (crc32(b.data(), b.size() - 4) != stored)
        throw Error(path + ": checkpoint checksum mismatch (damaged file)");
    Reader r(b, path);
    const uint32_t version = r.get<uint32_t>();
    if (version != kVersion)
        throw Error(path + ": checkpoint format " + std::to_string(version) + ", this folio-sim reads " +
                    std::to_string(kVersion));
    Checkpoint c;
    const std::vector<uint8_t> v = r.bytes();
    c.key.version.assign(v.begin(), v.end());
    c.key.model_hash = r.get<uint64_t>();
    c.key.seed = r.get<uint64_t>();
    c.key.rays = r.get<int64_t>();
    c.key.table = r.get<uint8_t>() != 0;
    const auto refuse = [&](const std::string& what, const std::string& saved, const std::string& now) {
        throw Error(path + ": the checkpoint is of another " + what + " (" + saved + ", this run " + now +
                    "); resume with the same model file, --seed, --rays and -o as the run that wrote it");
    };
    if (c.key.version != expected.version) refuse("folio-sim version", c.key.version, expected.version);
    if (c.key.model_hash != expected.model_hash) refuse("model", "a different model file", "this one");
    if (c.key.seed != expected.seed)
        refuse("seed", std::to_string(c.key.seed), std::to_string(expected.seed));
    if (c.key.rays != expected.rays)
        refuse("ray count", std::to_string(c.key.rays), std::to_string(expected.rays));
    if (c.key.table != expected.table)
        refuse("capture", c.key.table ? "with a table" : "without a table",
               expected.table ? "with" : "without");
    c.side = r.get<uint8_t>();
    c.merged = r.get<int64_t>();
    c.tallies = get_tallies(r);
    if (c.side == 1) {
        c.front_table = r.bytes();
        c.front_tallies = get_tallies(r);
        c.front_modes.resize(r.get<uint32_t>());
        for (int& m : c.front_modes)
            m = r.get<int32_t>();
        c.front_dropped_energy = r.get<double>();
    } else if (c.side != 0) {
        throw Error(path + ": checkpoint side " + std::to_string(c.side) + ", expected 0 or 1");
    }
    return c;
}

}  // namespace folio
