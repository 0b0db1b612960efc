#include "folio/entry_coding.h"

#include <algorithm>

#include "folio/dome_mesh.h"
#include "folio/error.h"

namespace folio {

namespace {

constexpr int kEscapeQuotient = 24;  // a quotient this large is written raw
constexpr int kRawBits = 18;         // holds any zigzag residual of two 16-bit codes
constexpr int kMaxRiceParameter = 16;
constexpr uint32_t kHalveAt = 64;     // LOCO-I's reset: the running mean forgets its oldest half
constexpr int32_t kUnitCode = 32768;  // LogQuantizer's code of 1

uint32_t zigzag(int32_t e) {
    return e >= 0 ? 2u * static_cast<uint32_t>(e) : 2u * static_cast<uint32_t>(-e) - 1u;
}
int32_t unzigzag(uint32_t u) {
    return (u & 1u) ? -static_cast<int32_t>(u >> 1) - 1 : static_cast<int32_t>(u >> 1);
}
/// sum / count rounded half up (count > 0), exactly in integers, as reader and writer must agree.
int64_t rounded_mean(int64_t sum, int64_t count) {
    const int64_t twice = 2 * sum + count;
    const int64_t q = twice / (2 * count);
    return (twice % (2 * count) < 0) ? q - 1 : q;  // floor division
}
int32_t clamp_code(int32_t c) {
    return std::clamp<int32_t>(c, 0, 65535);
}

/// The adaptive Rice parameter of one kind of residual: k with N 2^k >= A, A the sum of the
/// coded magnitudes over the N most recent (halved every kHalveAt).
struct RiceState {
    uint32_t a, n = 1;
    explicit RiceState(uint32_t initial_mean) : a(initial_mean) {}
    int parameter() const {
        int k = 0;
        while ((n << k) < a && k < kMaxRiceParameter)
            ++k;
        return k;
    }
    void update(uint32_t magnitude) {
        a += magnitude;
        if (++n == kHalveAt) {
            a = (a + 1) / 2;
            n /= 2;
        }
    }
};

// The six kinds of residual, each with its own state.
enum Kind { kCount, kGap, kValue, kValueShifted, kError, kErrorShifted, kKinds };
constexpr uint32_t kInitialMean[kKinds] = {1, 1, 64, 16, 64, 16};

class BitWriter {
  public:
    void put(uint32_t bits, int count) {
        for (int i = 0; i < count; ++i)
            bit((bits >> i) & 1u);
    }
    void bit(uint32_t b) {
        if (m_used == 0) bytes.push_back(0);
        bytes.back() = static_cast<uint8_t>(bytes.back() | (b << m_used));
        m_used = (m_used + 1) % 8;
    }
    std::vector<uint8_t> bytes;

  private:
    int m_used = 0;
};

class BitReader {
  public:
    BitReader(const uint8_t* d, size_t n, const std::string& where)
        : m_data(d), m_bits(8 * n), m_where(where) {}
    uint32_t bit() {
        if (m_pos >= m_bits) fail("truncated");
        const uint32_t b = (m_data[m_pos / 8] >> (m_pos % 8)) & 1u;
        ++m_pos;
        return b;
    }
    uint32_t get(int count) {
        uint32_t v = 0;
        for (int i = 0; i < count; ++i)
            v |= bit() << i;
        return v;
    }
    size_t bits_read() const { return m_pos; }
    [[noreturn]] void fail(const std::string& what) const { throw Error(m_where + ": entry stream " + what); }

  private:
    const uint8_t* m_data;
    size_t m_bits, m_pos = 0;
    const std::string& m_where;
};

/// Writes Rice symbols, each kind with its own adaptive parameter.
class Encoder {
  public:
    void put(Kind kind, uint32_t u) {
        const int k = m_state[kind].parameter();
        const uint32_t q = u >> k;
        if (q >= static_cast<uint32_t>(kEscapeQuotient)) {
            out.put((1u << kEscapeQuotient) - 1, kEscapeQuotient);
            out.put(u, kRawBits);
        } else {
            for (uint32_t i = 0; i < q; ++i)
                out.bit(1);
            out.bit(0);
            out.put(u & ((1u << k) - 1), k);
        }
    }
    void update(Kind kind, uint32_t magnitude) { m_state[kind].update(magnitude); }
    void check(bool, const char*) const {}
    BitWriter out;

  private:
    RiceState m_state[kKinds] = {RiceState(kInitialMean[0]), RiceState(kInitialMean[1]),
                                 RiceState(kInitialMean[2]), RiceState(kInitialMean[3]),
                                 RiceState(kInitialMean[4]), RiceState(kInitialMean[5])};
};

/// Reads them back.
class Decoder {
  public:
    Decoder(const uint8_t* d, size_t n, const std::string& where) : in(d, n, where) {}
    uint32_t get(Kind kind) {
        const int k = m_state[kind].parameter();
        uint32_t q = 0;
        while (q < static_cast<uint32_t>(kEscapeQuotient) && in.bit())
            ++q;
        if (q == static_cast<uint32_t>(kEscapeQuotient)) return in.get(kRawBits);
        return (q << k) | in.get(k);
    }
    void update(Kind kind, uint32_t magnitude) { m_state[kind].update(magnitude); }
    void check(bool ok, const char* what) const {
        if (!ok) in.fail(what);
    }
    BitReader in;

  private:
    RiceState m_state[kKinds] = {RiceState(kInitialMean[0]), RiceState(kInitialMean[1]),
                                 RiceState(kInitialMean[2]), RiceState(kInitialMean[3]),
                                 RiceState(kInitialMean[4]), RiceState(kInitialMean[5])};
};

uint32_t magnitude(int32_t e) {
    return static_cast<uint32_t>(e >= 0 ? e : -e);
}

/// A signed integer x against its prediction: written (Encoder) or read into x (Decoder).
void code_signed(Encoder& c, Kind kind, int32_t prediction, int32_t& x) {
    c.put(kind, zigzag(x - prediction));
    c.update(kind, magnitude(x - prediction));
}
void code_signed(Decoder& c, Kind kind, int32_t prediction, int32_t& x) {
    const int32_t e = unzigzag(c.get(kind));
    x = prediction + e;
    c.update(kind, magnitude(e));
}
/// A non-negative integer.
void code_unsigned(Encoder& c, Kind kind, uint32_t& x) {
    c.put(kind, x);
    c.update(kind, x);
}
void code_unsigned(Decoder& c, Kind kind, uint32_t& x) {
    x = c.get(kind);
    c.update(kind, x);
}
/// A 16-bit code against its prediction. Symbol 0 is the code 0 (zero: no ray of that wavelength
/// reached the leaf, common where ink absorbs), which predicts nothing and leaves the parameter
/// alone; any other code is zigzag(x - prediction) + 1.
void code16(Encoder& c, Kind kind, int32_t prediction, uint16_t& x) {
    if (x == 0) {
        c.put(kind, 0);
        return;
    }
    const int32_t e = x - clamp_code(prediction);
    c.put(kind, zigzag(e) + 1);
    c.update(kind, magnitude(e));
}
void code16(Decoder& c, Kind kind, int32_t prediction, uint16_t& x) {
    const uint32_t u = c.get(kind);
    if (u == 0) {
        x = 0;
        return;
    }
    const int32_t e = unzigzag(u - 1), v = clamp_code(prediction) + e;
    c.check(v > 0 && v <= 65535, "holds a code outside 16 bits");
    x = static_cast<uint16_t>(v);
    c.update(kind, magnitude(e));
}

/// One entry's codes (value and error per wavelength) and its leaf's depth.
struct Codes {
    uint16_t* value;
    uint16_t* error;
    int32_t depth;
};
struct Prediction {
    int32_t code = kUnitCode;
    bool shifted = false;  // from another wavelength of the same entry
};

/// The last wavelength before l with a non-zero code (-1: none).
int last_nonzero(const uint16_t* codes, size_t l) {
    for (size_t m = l; m-- > 0;)
        if (codes[m] != 0) return static_cast<int>(m);
    return -1;
}

/// The value code c[e][l] from the neighbours' codes n (entry_coding.h): the last non-zero
/// wavelength l' of e shifted by the neighbours' mean step from l' to l, or without l' the
/// neighbours' mean at l; zero codes left out.
Prediction value_prediction(const EntryCodes& e, size_t W, const Codes& here,
                            const std::vector<uint32_t>& near, size_t l) {
    Prediction p;
    const int from = last_nonzero(here.value, l);
    int64_t sum = 0, count = 0;
    for (uint32_t n : near) {
        const uint16_t* nv = &e.value[static_cast<size_t>(n) * W];
        if (nv[l] == 0 || (from >= 0 && nv[from] == 0)) continue;
        sum += from >= 0 ? nv[l] - nv[from] : nv[l];
        ++count;
    }
    if (from >= 0) {
        p.shifted = true;
        p.code = here.value[from] + static_cast<int32_t>(count > 0 ? rounded_mean(sum, count) : 0);
    } else if (count > 0) {
        p.code = static_cast<int32_t>(rounded_mean(sum, count));
    }
    return p;
}

/// The error code s[e][l] (after c[e][l]) from the neighbours': each neighbour's relative error
/// carried over by sigma ~ sqrt(f / Omega), in half steps; without one, this entry's relative
/// error at its last non-zero wavelength.
Prediction error_prediction(const EntryCodes& e, size_t W, const std::vector<uint32_t>& leaf_of,
                            const std::vector<int32_t>& depth, const Codes& here,
                            const std::vector<uint32_t>& near, size_t l) {
    Prediction p;
    const int32_t v = here.value[l];
    int64_t sum = 0, count = 0;
    for (uint32_t n : near) {
        const uint16_t nv = e.value[static_cast<size_t>(n) * W + l],
                       ns = e.stderr_[static_cast<size_t>(n) * W + l];
        if (v == 0 || nv == 0 || ns == 0) continue;
        sum += 2 * ns + (v - nv) + 2 * 1024 * (here.depth - depth[leaf_of[n]]);
        ++count;
    }
    if (count > 0) {
        p.code = static_cast<int32_t>(rounded_mean(sum, 2 * count));
        return p;
    }
    const int from = last_nonzero(here.error, l);
    if (from >= 0 && v != 0 && here.value[from] != 0) {
        p.shifted = true;
        p.code = here.error[from] + v - here.value[from];
    }
    return p;
}

/// The stream's order (entry_coding.h), shared by writing and reading: e's arrays are read by the
/// Encoder and filled by the Decoder (sized beforehand).
template <class Codec>
void traverse(Codec& c, EntryCodes& e, size_t leaves, size_t entries, size_t W, size_t I,
              const std::vector<std::vector<int32_t>>& earlier, const std::vector<int32_t>& depth) {
    int32_t previous_count = 0;
    for (size_t l = 0; l < leaves; ++l) {
        int32_t n = static_cast<int32_t>(e.leaf_begin[l + 1] - e.leaf_begin[l]);
        code_signed(c, kCount, previous_count, n);
        c.check(n >= 0 && static_cast<size_t>(n) <= I, "gives a leaf more entries than incidences");
        c.check(e.leaf_begin[l] + static_cast<size_t>(n) <= entries, "holds more entries than the header");
        e.leaf_begin[l + 1] = e.leaf_begin[l] + static_cast<uint32_t>(n);
        previous_count = n;
        int64_t previous_tag = -1;
        for (uint32_t x = e.leaf_begin[l]; x < e.leaf_begin[l + 1]; ++x) {
            uint32_t gap = static_cast<uint32_t>(e.tag[x] - previous_tag - 1);
            code_unsigned(c, kGap, gap);
            const int64_t tag = previous_tag + 1 + gap;
            c.check(tag < static_cast<int64_t>(I), "holds a tag that names no incidence");
            e.tag[x] = static_cast<uint16_t>(tag);
            previous_tag = tag;
        }
    }
    c.check(e.leaf_begin[leaves] == entries, "holds fewer entries than the header");

    // The entries of each incidence in leaf order (counting sort on the tags).
    std::vector<uint32_t> begin(I + 1, 0), order(entries);
    for (uint16_t t : e.tag)
        ++begin[t + 1u];
    for (size_t k = 0; k < I; ++k)
        begin[k + 1] += begin[k];
    std::vector<uint32_t> fill(begin.begin(), begin.end() - 1);
    for (uint32_t x = 0; x < entries; ++x)
        order[fill[e.tag[x]]++] = x;

    // The entries of incidence k so far, per leaf (-1: none), and each entry's leaf.
    std::vector<int64_t> entry_of(leaves, -1);
    std::vector<uint32_t> leaf_of(entries);
    for (size_t l = 0; l < leaves; ++l)
        for (uint32_t x = e.leaf_begin[l]; x < e.leaf_begin[l + 1]; ++x)
            leaf_of[x] = static_cast<uint32_t>(l);
    std::vector<uint32_t> near;
    for (size_t k = 0; k < I; ++k) {
        int64_t previous = -1;  // the previous entry of k
        for (uint32_t i = begin[k]; i < begin[k + 1]; ++i) {
            const uint32_t x = order[i];
            const uint32_t leaf = leaf_of[x];
            near.clear();
            for (int32_t n : earlier[leaf])
                if (entry_of[static_cast<size_t>(n)] >= 0)
                    near.push_back(static_cast<uint32_t>(entry_of[static_cast<size_t>(n)]));
            if (near.empty() && previous >= 0) near.push_back(static_cast<uint32_t>(previous));
            const Codes here{&e.value[static_cast<size_t>(x) * W], &e.stderr_[static_cast<size_t>(x) * W],
                             depth[leaf]};
            for (size_t l = 0; l < W; ++l) {
                const Prediction v = value_prediction(e, W, here, near, l);
                code16(c, v.shifted ? kValueShifted : kValue, v.code, here.value[l]);
                const Prediction s = error_prediction(e, W, leaf_of, depth, here, near, l);
                code16(c, s.shifted ? kErrorShifted : kError, s.code, here.error[l]);
            }
            entry_of[leaf] = x;
            previous = x;
        }
        for (uint32_t i = begin[k]; i < begin[k + 1]; ++i)
            entry_of[leaf_of[order[i]]] = -1;
    }
}

/// Per leaf: the leaves before it that share a corner with it, and its depth.
struct Neighbourhood {
    std::vector<std::vector<int32_t>> earlier;
    std::vector<int32_t> depth;
    explicit Neighbourhood(const GeodesicDome& dome) {
        const DomeMesh mesh(dome);
        earlier.resize(static_cast<size_t>(dome.leaf_count()));
        depth.resize(static_cast<size_t>(dome.leaf_count()));
        for (int32_t l = 0; l < dome.leaf_count(); ++l) {
            depth[static_cast<size_t>(l)] = dome.leaf(l).depth;
            std::vector<int32_t>& out = earlier[static_cast<size_t>(l)];
            for (int32_t v : mesh.corners(l))
                for (int32_t n : mesh.leaves_at(v))
                    if (n < l) out.push_back(n);  // once per shared corner: edge neighbours twice
            std::sort(out.begin(), out.end());
        }
    }
};

}  // namespace

std::vector<uint8_t> encode_entry_codes(EntryCodes e, size_t W, size_t incidences, const GeodesicDome& dome) {
    Encoder c;
    const Neighbourhood n(dome);
    traverse(c, e, e.leaf_begin.size() - 1, e.tag.size(), W, incidences, n.earlier, n.depth);
    return std::move(c.out.bytes);
}

EntryCodes decode_entry_codes(const uint8_t* data, size_t bytes, const GeodesicDome& dome, size_t entries,
                              size_t W, size_t incidences, const std::string& where) {
    const size_t leaves = static_cast<size_t>(dome.leaf_count());
    // Every leaf costs at least one bit (its count), every entry one per tag, value and error.
    const uint64_t least_bits = leaves + static_cast<uint64_t>(entries) * (1 + 2 * static_cast<uint64_t>(W));
    if (least_bits > 8 * static_cast<uint64_t>(bytes))
        throw Error(where + ": entry stream of " + std::to_string(bytes) + " bytes cannot hold " +
                    std::to_string(entries) + " entries");
    EntryCodes e;
    e.leaf_begin.assign(leaves + 1, 0);
    e.tag.assign(entries, 0);
    e.value.assign(entries * W, 0);
    e.stderr_.assign(entries * W, 0);
    Decoder c(data, bytes, where);
    const Neighbourhood n(dome);
    traverse(c, e, leaves, entries, W, incidences, n.earlier, n.depth);
    if ((c.in.bits_read() + 7) / 8 != bytes) c.in.fail("has bytes left over");
    return e;
}

}  // namespace folio
