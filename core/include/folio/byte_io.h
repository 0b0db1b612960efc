#pragma once
// Plain values to bytes and back, in the machine's order (little-endian on every platform Folio
// builds for): what checkpoints, saved films and tallies are written in. ByteReader reads them
// in order and says (false) when the bytes run out, so a reader can name the file and place.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace folio {

template <class T> void put_value(std::vector<uint8_t>& out, T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
}

class ByteReader {
  public:
    ByteReader(const uint8_t* data, size_t size) : m_p(data), m_end(data + size), m_begin(data) {}
    template <class T> bool get(T& v) {
        if (remaining() < sizeof(T)) return false;
        std::memcpy(&v, m_p, sizeof(T));
        m_p += sizeof(T);
        return true;
    }
    /// The next n bytes (nullptr when fewer remain), skipped over.
    const uint8_t* take(size_t n) {
        if (remaining() < n) return nullptr;
        const uint8_t* at = m_p;
        m_p += n;
        return at;
    }
    size_t remaining() const { return static_cast<size_t>(m_end - m_p); }
    size_t position() const { return static_cast<size_t>(m_p - m_begin); }

  private:
    const uint8_t* m_p;
    const uint8_t* m_end;
    const uint8_t* m_begin;
};

}  // namespace folio
