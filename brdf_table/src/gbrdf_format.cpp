#include "folio/gbrdf_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "folio/crc32.h"
#include "folio/entry_coding.h"
#include "folio/error.h"
#include "folio/log_quantizer.h"
#include "folio/output_file.h"

namespace folio {

namespace {

constexpr char kMagic[8] = {'F', 'O', 'L', 'I', 'O', 'G', 'B', 'R'};
constexpr size_t kHeaderBytes = 68;
constexpr uint32_t kMaxNameBytes = 1024;

class Writer {
  public:
    template <class T> void put(T v) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        bytes.insert(bytes.end(), b, b + sizeof(T));
    }
    std::vector<uint8_t> bytes;
};

class Reader {
  public:
    Reader(const uint8_t* d, size_t n, const std::string& name) : m_data(d), m_size(n), m_name(name) {}
    template <class T> T get() {
        need(sizeof(T));
        T v;
        std::memcpy(&v, m_data + m_pos, sizeof(T));
        m_pos += sizeof(T);
        return v;
    }
    void need(uint64_t n) const {
        if (n > m_size - m_pos)
            fail("truncated file (needs " + std::to_string(n) + " more bytes at offset " +
                 std::to_string(m_pos) + ")");
    }
    const uint8_t* here() const { return m_data + m_pos; }
    void skip(size_t n) {
        need(n);
        m_pos += n;
    }
    size_t pos() const { return m_pos; }
    [[noreturn]] void fail(const std::string& what) const { throw Error(m_name + ": " + what); }

  private:
    const uint8_t* m_data;
    size_t m_size, m_pos = 0;
    const std::string& m_name;
};

// The header's polarisation code (flags bits 8-9): 0 unpolarised, 1 s, 2 p.
uint32_t polarization_code(Polarization p) {
    return p == Polarization::S ? 1u : p == Polarization::P ? 2u : 0u;
}

bool finite_non_negative(double v) {
    return std::isfinite(v) && v >= 0;
}

void check_dome_consistency(const TaggedDome& d, size_t W, size_t incidences, const std::string& where) {
    const size_t leaves = static_cast<size_t>(d.dome.leaf_count());
    if (d.leaf_begin.size() != leaves + 1 || d.leaf_begin.back() != d.tag.size() ||
        d.value.size() != d.tag.size() * W || d.stderr_.size() != d.tag.size() * W)
        throw Error(where + ": inconsistent entry arrays");
    for (size_t l = 0; l < leaves; ++l) {
        if (d.leaf_begin[l + 1] < d.leaf_begin[l] || d.leaf_begin[l + 1] - d.leaf_begin[l] > incidences)
            throw Error(where + ": leaf " + std::to_string(l) + " has an impossible number of entries");
        for (uint32_t e = d.leaf_begin[l]; e < d.leaf_begin[l + 1]; ++e) {
            if (d.tag[e] >= incidences)
                throw Error(where + ": tag " + std::to_string(d.tag[e]) + " names no incidence");
            if (e > d.leaf_begin[l] && d.tag[e] <= d.tag[e - 1])
                throw Error(where + ": tags of a leaf must increase");
        }
    }
    for (size_t i = 0; i < d.value.size(); ++i) {
        if (!finite_non_negative(d.value[i]) || !finite_non_negative(d.stderr_[i]))
            throw Error(where + ": NaN, infinite or negative BRDF value");
        if (d.value[i] > LogQuantizer::kMaxValue)
            throw Error(where + ": BRDF value above 2^32 per sr cannot be stored");
    }
}

std::vector<uint16_t> codes_of(const std::vector<double>& values) {
    std::vector<uint16_t> out(values.size());
    std::transform(values.begin(), values.end(), out.begin(), LogQuantizer::encode);
    return out;
}
std::vector<double> values_of(const std::vector<uint16_t>& codes) {
    std::vector<double> out(codes.size());
    std::transform(codes.begin(), codes.end(), out.begin(), LogQuantizer::decode);
    return out;
}

void put_dome(Writer& w, const TaggedDome& d, size_t W, size_t incidences, GbrdfLayout layout) {
    const std::vector<bool> bits = d.dome.split_bits();
    std::vector<uint8_t> packed((bits.size() + 7) / 8, 0);
    for (size_t i = 0; i < bits.size(); ++i)
        if (bits[i]) packed[i / 8] = static_cast<uint8_t>(packed[i / 8] | (1u << (i % 8)));
    w.bytes.insert(w.bytes.end(), packed.begin(), packed.end());
    std::vector<uint16_t> value = codes_of(d.value), error = codes_of(d.stderr_);
    if (layout == GbrdfLayout::Coded) {
        const std::vector<uint8_t> coded = encode_entry_codes(
            {d.leaf_begin, d.tag, std::move(value), std::move(error)}, W, incidences, d.dome);
        w.put<uint32_t>(static_cast<uint32_t>(coded.size()));
        w.bytes.insert(w.bytes.end(), coded.begin(), coded.end());
        return;
    }
    for (int32_t l = 0; l < d.dome.leaf_count(); ++l)
        w.put<uint16_t>(static_cast<uint16_t>(d.leaf_begin[l + 1] - d.leaf_begin[l]));
    const auto put_codes = [&](const std::vector<uint16_t>& codes) {
        for (uint16_t c : codes)
            w.put<uint16_t>(c);
    };
    put_codes(d.tag);
    put_codes(value);
    put_codes(error);
}

TaggedDome get_dome(Reader& r, uint32_t nodes, uint32_t leaves, uint32_t entries, size_t W, size_t incidences,
                    int max_depth, const std::string& where, GbrdfLayout layout) {
    // Sizes were checked against the file length by the caller (Plain), or are checked against
    // the coded stream's length before anything is allocated (Coded).
    const size_t packed = (static_cast<size_t>(nodes) + 7) / 8;
    r.need(packed);
    std::vector<bool> bits(nodes);
    for (uint32_t i = 0; i < nodes; ++i)
        bits[i] = (r.here()[i / 8] >> (i % 8)) & 1u;
    r.skip(packed);
    TaggedDome d;
    d.dome = GeodesicDome::from_split_bits(bits, max_depth, where);
    if (static_cast<uint32_t>(d.dome.leaf_count()) != leaves)
        r.fail(where + ": the tree has " + std::to_string(d.dome.leaf_count()) + " leaves, the header says " +
               std::to_string(leaves));
    EntryCodes codes;
    if (layout == GbrdfLayout::Coded) {
        const uint32_t bytes = r.get<uint32_t>();
        r.need(bytes);
        codes = decode_entry_codes(r.here(), bytes, d.dome, entries, W, incidences, where);
        r.skip(bytes);
    } else {
        codes.leaf_begin.assign(leaves + 1, 0);
        for (uint32_t l = 0; l < leaves; ++l) {
            const uint16_t n = r.get<uint16_t>();
            if (n > incidences)
                r.fail(where + ": leaf " + std::to_string(l) + " has more entries than incidences");
            codes.leaf_begin[l + 1] = codes.leaf_begin[l] + n;
        }
        if (codes.leaf_begin[leaves] != entries)
            r.fail(where + ": the leaves hold " + std::to_string(codes.leaf_begin[leaves]) +
                   " entries, the header says " + std::to_string(entries));
        codes.tag.resize(entries);
        for (uint32_t e = 0; e < entries; ++e)
            codes.tag[e] = r.get<uint16_t>();
        for (auto* c : {&codes.value, &codes.stderr_}) {
            c->resize(static_cast<size_t>(entries) * W);
            for (uint16_t& x : *c)
                x = r.get<uint16_t>();
        }
    }
    d.leaf_begin = std::move(codes.leaf_begin);
    d.tag = std::move(codes.tag);
    d.value = values_of(codes.value);
    d.stderr_ = values_of(codes.stderr_);
    check_dome_consistency(d, W, incidences, where);
    return d;
}

uint64_t dome_bytes(uint64_t nodes, uint64_t leaves, uint64_t entries, uint64_t W) {
    return (nodes + 7) / 8 + 2 * leaves + 2 * entries + 4 * entries * W;
}

}  // namespace

int64_t TaggedDome::find(int32_t leaf, uint16_t incidence) const {
    uint32_t lo = leaf_begin[leaf], hi = leaf_begin[leaf + 1];
    while (lo < hi) {
        const uint32_t mid = (lo + hi) / 2;
        if (tag[mid] < incidence)
            lo = mid + 1;
        else
            hi = mid;
    }
    return (lo < leaf_begin[leaf + 1] && tag[lo] == incidence) ? static_cast<int64_t>(lo) : -1;
}

namespace {

std::vector<uint8_t> encode(const TableData& t, GbrdfLayout layout) {
    const size_t W = t.wavelength_count();
    const std::string where = t.name.empty() ? "table" : t.name;
    if (W < 1 || W > static_cast<size_t>(kMaxWavelengths))
        throw Error(where + ": 1 to " + std::to_string(kMaxWavelengths) + " wavelengths");
    if (t.incidences.empty() || t.incidences.size() > kGbrdfMaxIncidences)
        throw Error(where + ": 1 to " + std::to_string(kGbrdfMaxIncidences) + " incidences");
    if (t.name.size() > kMaxNameBytes)
        throw Error(where + ": name longer than " + std::to_string(kMaxNameBytes) + " bytes");
    if (t.max_depth < 0 || t.max_depth > kGbrdfMaxDepth)
        throw Error(where + ": max_depth must lie in [0, " + std::to_string(kGbrdfMaxDepth) + "]");
    for (const TableIncidence& inc : t.incidences) {
        if (inc.albedo.size() != W || inc.albedo_stderr.size() != W || inc.transmittance.size() != W ||
            inc.transmittance_stderr.size() != W)
            throw Error(where + ": an incidence needs one albedo and transmittance per wavelength");
        for (size_t l = 0; l < W; ++l)
            if (!finite_non_negative(inc.albedo[l]) || !finite_non_negative(inc.albedo_stderr[l]) ||
                !finite_non_negative(inc.transmittance[l]) ||
                !finite_non_negative(inc.transmittance_stderr[l]))
                throw Error(where + ": NaN or negative albedo");
    }
    check_dome_consistency(t.reflection, W, t.incidences.size(), where + " (reflection)");
    if (t.has_transmission)
        check_dome_consistency(t.transmission, W, t.incidences.size(), where + " (transmission)");
    std::vector<uint8_t> back;
    if (t.back) {
        if (t.back->back) throw Error(where + ": the back side of a table cannot have a back side");
        if (t.back->wavelengths_nm != t.wavelengths_nm || t.back->polarization != t.polarization)
            throw Error(where + ": the back side needs the front's wavelengths and polarisation");
        back = encode(*t.back, layout);
    }

    Writer w;
    w.bytes.insert(w.bytes.end(), kMagic, kMagic + 8);
    w.put<uint32_t>(gbrdf_version(layout, t.back != nullptr));
    w.put<uint32_t>((t.isotropic ? 1u : 0u) | (t.has_transmission ? 2u : 0u) |
                    (t.isotropy_assumed ? 4u : 0u) | (t.back ? 8u : 0u) |
                    (polarization_code(t.polarization) << 8));
    w.put<uint32_t>(static_cast<uint32_t>(W));
    w.put<uint32_t>(static_cast<uint32_t>(t.incidences.size()));
    for (const TaggedDome* d : {&t.reflection, &t.transmission}) {
        const bool present = d == &t.reflection || t.has_transmission;
        w.put<uint32_t>(present ? static_cast<uint32_t>(d->dome.split_bits().size()) : 0u);
        w.put<uint32_t>(present ? static_cast<uint32_t>(d->dome.leaf_count()) : 0u);
        w.put<uint32_t>(present ? static_cast<uint32_t>(d->entries()) : 0u);
    }
    w.put<uint32_t>(static_cast<uint32_t>(t.name.size()));
    w.put<uint32_t>(static_cast<uint32_t>(t.max_depth));
    w.put<uint64_t>(t.seed);
    w.put<uint32_t>(0);
    w.bytes.insert(w.bytes.end(), t.name.begin(), t.name.end());
    for (double nm : t.wavelengths_nm)
        w.put<double>(nm);
    for (const TableIncidence& inc : t.incidences) {
        w.put<double>(inc.theta_deg);
        w.put<double>(inc.phi_deg);
        w.put<uint64_t>(inc.rays);
        for (const auto* v : {&inc.albedo, &inc.albedo_stderr, &inc.transmittance, &inc.transmittance_stderr})
            for (double x : *v)
                w.put<float>(static_cast<float>(x));
    }
    put_dome(w, t.reflection, W, t.incidences.size(), layout);
    if (t.has_transmission) put_dome(w, t.transmission, W, t.incidences.size(), layout);
    if (t.back) {
        w.put<uint64_t>(back.size());
        w.bytes.insert(w.bytes.end(), back.begin(), back.end());
    }
    w.put<uint32_t>(crc32(w.bytes.data(), w.bytes.size()));
    return w.bytes;
}

}  // namespace

std::vector<uint8_t> encode_gbrdf(const TableData& t) {
    return encode(t, t.layout);
}

void write_gbrdf(const TableData& table, const std::string& path) {
    const std::vector<uint8_t> bytes = encode_gbrdf(table);
    write_output_bytes(path, bytes.data(), bytes.size());
}

TableData decode_gbrdf(const uint8_t* data, size_t size, const std::string& name) {
    Reader r(data, size, name);
    if (size < kHeaderBytes + 4)
        r.fail("truncated file (" + std::to_string(size) + " bytes, smaller than a header)");
    if (std::memcmp(data, kMagic, 8) != 0) r.fail("not a .gbrdf file (wrong magic)");
    r.skip(8);
    const uint32_t version = r.get<uint32_t>();
    if (version < 1 || version > kGbrdfVersion)
        r.fail("unknown format version " + std::to_string(version) + " (this reader knows versions 1 to " +
               std::to_string(kGbrdfVersion) + ")");
    const uint32_t flags = r.get<uint32_t>();
    if (flags & ~0x30Fu) r.fail("unknown flags");
    const bool has_back = flags & 8u;
    const GbrdfLayout layout = version == 3 ? GbrdfLayout::Coded : GbrdfLayout::Plain;
    if (version != 3 && has_back != (version == 2))
        r.fail(has_back ? "a back side in a version-1 file" : "a version-2 file without a back side");
    if ((flags & 4u) && !(flags & 1u)) r.fail("isotropy assumed on an anisotropic table");
    const uint32_t W = r.get<uint32_t>(), I = r.get<uint32_t>();
    uint32_t counts[2][3];
    for (auto& c : counts)
        for (uint32_t& x : c)
            x = r.get<uint32_t>();
    const uint32_t name_bytes = r.get<uint32_t>(), max_depth = r.get<uint32_t>();
    const uint64_t seed = r.get<uint64_t>();
    r.get<uint32_t>();
    if (W < 1 || W > static_cast<uint32_t>(kMaxWavelengths))
        r.fail("wavelength count " + std::to_string(W) + " outside [1, " + std::to_string(kMaxWavelengths) +
               "]");
    if (I < 1 || I > kGbrdfMaxIncidences)
        r.fail("incidence count " + std::to_string(I) + " outside [1, " +
               std::to_string(kGbrdfMaxIncidences) + "]");
    if (name_bytes > kMaxNameBytes) r.fail("name longer than " + std::to_string(kMaxNameBytes) + " bytes");
    if (max_depth > static_cast<uint32_t>(kGbrdfMaxDepth))
        r.fail("max_depth " + std::to_string(max_depth) + " above " + std::to_string(kGbrdfMaxDepth));
    const bool transmission = flags & 2u;
    if (!transmission && (counts[1][0] || counts[1][1] || counts[1][2]))
        r.fail("transmission counts without the transmission flag");
    // Plain: the whole size follows from the header, compared before allocating anything. Coded:
    // the least it can be (each dome's stream its own length, checked as it is read).
    uint64_t expected = kHeaderBytes + name_bytes + 8ull * W + static_cast<uint64_t>(I) * (24ull + 16ull * W);
    for (int d = 0; d < (transmission ? 2 : 1); ++d) {
        const uint64_t nodes = counts[d][0], leaves = counts[d][1], entries = counts[d][2];
        if (nodes < 20 || leaves < 20 || leaves > nodes || entries > leaves * static_cast<uint64_t>(I))
            r.fail("impossible tree counts (nodes " + std::to_string(nodes) + ", leaves " +
                   std::to_string(leaves) + ")");
        expected +=
            layout == GbrdfLayout::Coded ? (nodes + 7) / 8 + 4 : dome_bytes(nodes, leaves, entries, W);
    }
    uint64_t back_bytes = 0;
    if (has_back && layout == GbrdfLayout::Plain) {
        if (expected + 8 > size) r.fail("truncated before the back side");
        std::memcpy(&back_bytes, data + expected, 8);
        if (back_bytes > size) r.fail("the back side is longer than the file");
        expected += 8 + back_bytes;
    }
    expected += 4;
    if (layout == GbrdfLayout::Plain ? expected != size : expected > size)
        r.fail("the header describes " + std::string(layout == GbrdfLayout::Coded ? "at least " : "") +
               std::to_string(expected) + " bytes but the file has " + std::to_string(size));
    uint32_t stored_crc;
    std::memcpy(&stored_crc, data + size - 4, 4);
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // the fuzzer explores past the checksum
    if (crc32(data, size - 4) != stored_crc) r.fail("checksum mismatch (the file is damaged)");
#else
    (void)stored_crc;
#endif

    TableData t;
    t.layout = layout;
    t.isotropic = flags & 1u;
    t.isotropy_assumed = flags & 4u;
    t.has_transmission = transmission;
    const uint32_t polarization = (flags >> 8) & 3u;
    if (polarization == 3) r.fail("unknown polarisation code 3");
    t.polarization = polarization == 1   ? Polarization::S
                     : polarization == 2 ? Polarization::P
                                         : Polarization::Unpolarized;
    t.max_depth = static_cast<int>(max_depth);
    t.seed = seed;
    t.name.assign(reinterpret_cast<const char*>(r.here()), name_bytes);
    r.skip(name_bytes);
    for (uint32_t l = 0; l < W; ++l) {
        const double nm = r.get<double>();
        if (!(nm > 0 && nm < 1e6))
            r.fail("wavelength " + std::to_string(l) + " is not a positive number of nm");
        if (l > 0 && !(nm > t.wavelengths_nm.back())) r.fail("wavelengths must increase");
        t.wavelengths_nm.push_back(nm);
    }
    for (uint32_t i = 0; i < I; ++i) {
        TableIncidence inc;
        inc.theta_deg = r.get<double>();
        inc.phi_deg = r.get<double>();
        inc.rays = r.get<uint64_t>();
        if (!(inc.theta_deg >= 0 && inc.theta_deg < 90) || !(inc.phi_deg >= 0 && inc.phi_deg < 360))
            r.fail("incidence " + std::to_string(i) + " outside theta [0, 90), phi [0, 360)");
        for (auto* v : {&inc.albedo, &inc.albedo_stderr, &inc.transmittance, &inc.transmittance_stderr}) {
            for (uint32_t l = 0; l < W; ++l) {
                const double x = r.get<float>();
                if (!finite_non_negative(x))
                    r.fail("NaN or negative albedo of incidence " + std::to_string(i));
                v->push_back(x);
            }
        }
        t.incidences.push_back(std::move(inc));
    }
    t.reflection = get_dome(r, counts[0][0], counts[0][1], counts[0][2], W, I, t.max_depth,
                            name + " (reflection dome)", layout);
    if (transmission)
        t.transmission = get_dome(r, counts[1][0], counts[1][1], counts[1][2], W, I, t.max_depth,
                                  name + " (transmission dome)", layout);
    if (has_back) {
        if (layout == GbrdfLayout::Coded) {
            back_bytes = r.get<uint64_t>();
            if (r.pos() + 4 > size || back_bytes > size - 4 - r.pos())
                r.fail("the back side is longer than the file");
        } else {
            r.skip(8);
        }
        const size_t back_at = r.pos();
        r.skip(static_cast<size_t>(back_bytes));
        auto back = std::make_shared<TableData>(
            decode_gbrdf(data + back_at, static_cast<size_t>(back_bytes), name + " (back side)"));
        if (back->back) r.fail("the back side has a back side");
        if (back->wavelengths_nm != t.wavelengths_nm || back->polarization != t.polarization)
            r.fail("the back side's wavelengths or polarisation differ from the front's");
        t.back = std::move(back);
    }
    if (r.pos() + 4 != size)
        r.fail("the domes end at byte " + std::to_string(r.pos()) + " but the file has " +
               std::to_string(size) + " (4 of them the checksum)");
    return t;
}

TableData read_gbrdf(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open file");
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) throw Error(path + ": cannot read");
    if (size > (int64_t(1) << 32)) throw Error(path + ": larger than 4 GiB, not a table");
    in.seekg(0);
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), size);
    if (!in) throw Error(path + ": cannot read");
    return decode_gbrdf(bytes.data(), bytes.size(), path);
}

}  // namespace folio
