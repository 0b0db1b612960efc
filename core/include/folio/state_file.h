#pragma once
// Saved state files -- a capture's checkpoint, a shard of a capture, a render's film: an 8-byte
// magic, u32 format version, the body in the machine's (little-endian) order (byte_io.h), and a
// u32 CRC-32 (crc32.h) of every byte before it. Written atomically (output_file.h), so a kill
// while writing leaves the previous file; read whole and checked (magic, checksum, version)
// before any value is taken, every error naming the file.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "folio/byte_io.h"
#include "folio/error.h"

namespace folio {

/// What a kind of state file is called and how it starts.
struct StateKind {
    std::array<char, 8> magic;
    uint32_t version;
    std::string name;    ///< in messages: "checkpoint", "film", "shard"
    std::string reader;  ///< the tool that reads it: "folio-sim", "folio-render"
};

class StateWriter {
  public:
    explicit StateWriter(const StateKind& kind);
    template <class T> void put(T v) { put_value<T>(m_out, v); }
    /// u64 length, then the bytes.
    void put_bytes(const std::vector<uint8_t>& b);
    void put_string(const std::string& s);
    /// u64 bit count, then the bits packed eight to a byte (bit k in byte k / 8, 1 << k % 8).
    void put_bits(const std::vector<bool>& bits);
    void reserve(size_t bytes) { m_out.reserve(bytes); }
    /// Appends the checksum and writes the file atomically.
    void write(const std::string& path);

  private:
    std::vector<uint8_t> m_out;
};

class StateReader {
  public:
    /// Reads and checks `path`; throws folio::Error naming it when it cannot be opened, is not
    /// of this kind, is damaged or of another format version.
    StateReader(const std::string& path, const StateKind& kind);
    template <class T> T get() {
        T v{};
        if (!m_r.get(v)) truncated();
        return v;
    }
    std::vector<uint8_t> bytes();
    std::string string();
    std::vector<bool> bits();
    size_t remaining() const { return m_r.remaining(); }
    const std::string& path() const { return m_path; }

  private:
    [[noreturn]] void truncated() const;
    std::vector<uint8_t> m_data;
    ByteReader m_r{nullptr, 0};
    std::string m_path, m_name;
};

/// The file exists and starts with the kind's magic.
bool is_state_file(const std::string& path, const StateKind& kind);

}  // namespace folio
