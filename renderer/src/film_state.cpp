#include "folio/render/film_state.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "folio/byte_io.h"
#include "folio/crc32.h"
#include "folio/error.h"
#include "folio/output_file.h"

namespace folio::render {
namespace {

constexpr char kMagic[8] = {'F', 'O', 'L', 'I', 'O', 'F', 'L', 'M'};
constexpr uint32_t kVersion = 1;

/// The first line of `a` that `b` does not have at the same place, or "" when they agree.
std::string first_difference(const std::string& a, const std::string& b) {
    std::istringstream x(a), y(b);
    std::string la, lb;
    while (true) {
        const bool ga = static_cast<bool>(std::getline(x, la)), gb = static_cast<bool>(std::getline(y, lb));
        if (!ga && !gb) return "";
        if (!ga || !gb || la != lb)
            return (ga ? la : "(nothing)") + " against this render's " + (gb ? lb : "(nothing)");
    }
}

}  // namespace

void write_film_state(const FilmState& f, const std::string& path) {
    std::vector<uint8_t> out(kMagic, kMagic + sizeof(kMagic));
    out.reserve(f.stats.size() * 24 + f.key.size() + 64);
    put_value<uint32_t>(out, kVersion);
    put_value<uint64_t>(out, f.key.size());
    out.insert(out.end(), f.key.begin(), f.key.end());
    put_value<int32_t>(out, f.width);
    put_value<int32_t>(out, f.height);
    put_value<int32_t>(out, f.spp);
    for (const RunningStats& s : f.stats) {
        put_value<int64_t>(out, s.n);
        put_value<double>(out, s.mean);
        put_value<double>(out, s.m2);
    }
    put_value<uint32_t>(out, crc32(out.data(), out.size()));
    write_output_bytes(path, out.data(), out.size());
}

FilmState read_film_state(const std::string& path, const std::string& expected) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the saved film");
    const std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (b.size() < 36 || std::memcmp(b.data(), kMagic, sizeof(kMagic)) != 0)
        throw Error(path + ": not a folio-render film (expected \"FOLIOFLM\" at byte 0)");
    uint32_t stored = 0;
    std::memcpy(&stored, b.data() + b.size() - 4, 4);
    if (crc32(b.data(), b.size() - 4) != stored)
        throw Error(path + ": film checksum mismatch (damaged file)");
    ByteReader r(b.data(), b.size() - 4);
    r.take(8);  // the magic
    auto get = [&](auto& v) {
        if (!r.get(v)) throw Error(path + ": saved film truncated at byte " + std::to_string(r.position()));
    };
    uint32_t version = 0;
    get(version);
    if (version != kVersion)
        throw Error(path + ": film format " + std::to_string(version) + ", this folio-render reads " +
                    std::to_string(kVersion));
    FilmState f;
    uint64_t key_size = 0;
    get(key_size);
    const uint8_t* key = key_size <= r.remaining() ? r.take(static_cast<size_t>(key_size)) : nullptr;
    if (!key) throw Error(path + ": saved film truncated in its key");
    f.key.assign(reinterpret_cast<const char*>(key), static_cast<size_t>(key_size));
    const std::string diff = first_difference(f.key, expected);
    if (!diff.empty())
        throw Error(path + ": the saved film is of another render (" + diff +
                    "); resume with the scene, options and bindings that made it");
    get(f.width);
    get(f.height);
    get(f.spp);
    const uint64_t count = static_cast<uint64_t>(f.width) * static_cast<uint64_t>(f.height) * 3;
    if (f.width < 1 || f.height < 1 || f.spp < 1 || r.remaining() != count * 24)
        throw Error(path + ": the saved film's size does not match its pixels");
    f.stats.resize(count);
    for (RunningStats& s : f.stats) {
        get(s.n);
        get(s.mean);
        get(s.m2);
    }
    return f;
}

}  // namespace folio::render
