#include "folio/state_file.h"

#include <cstring>
#include <fstream>
#include <iterator>

#include "folio/crc32.h"
#include "folio/output_file.h"

namespace folio {

StateWriter::StateWriter(const StateKind& kind) : m_out(kind.magic.begin(), kind.magic.end()) {
    put<uint32_t>(kind.version);
}

void StateWriter::put_bytes(const std::vector<uint8_t>& b) {
    put<uint64_t>(b.size());
    m_out.insert(m_out.end(), b.begin(), b.end());
}

void StateWriter::put_string(const std::string& s) {
    put<uint64_t>(s.size());
    m_out.insert(m_out.end(), s.begin(), s.end());
}

void StateWriter::put_bits(const std::vector<bool>& bits) {
    std::vector<uint8_t> packed((bits.size() + 7) / 8, 0);
    for (size_t k = 0; k < bits.size(); ++k)
        if (bits[k]) packed[k / 8] = static_cast<uint8_t>(packed[k / 8] | (1u << (k % 8)));
    put<uint64_t>(bits.size());
    put_bytes(packed);
}

void StateWriter::write(const std::string& path) {
    put<uint32_t>(crc32(m_out.data(), m_out.size()));
    write_output_bytes(path, m_out.data(), m_out.size());
}

StateReader::StateReader(const std::string& path, const StateKind& kind) : m_path(path), m_name(kind.name) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the " + kind.name);
    m_data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const std::string magic(kind.magic.begin(), kind.magic.end());
    if (m_data.size() < 16 || std::memcmp(m_data.data(), kind.magic.data(), 8) != 0)
        throw Error(path + ": not a " + kind.reader + " " + kind.name + " (expected \"" + magic +
                    "\" at byte 0)");
    uint32_t stored = 0;
    std::memcpy(&stored, m_data.data() + m_data.size() - 4, 4);
    if (crc32(m_data.data(), m_data.size() - 4) != stored)
        throw Error(path + ": " + kind.name + " checksum mismatch (damaged file)");
    m_r = ByteReader(m_data.data(), m_data.size() - 4);
    m_r.take(8);
    const uint32_t version = get<uint32_t>();
    if (version != kind.version)
        throw Error(path + ": " + kind.name + " format " + std::to_string(version) + ", this " + kind.reader +
                    " reads " + std::to_string(kind.version));
}

std::vector<uint8_t> StateReader::bytes() {
    const uint64_t n = get<uint64_t>();
    const uint8_t* at = n <= m_r.remaining() ? m_r.take(static_cast<size_t>(n)) : nullptr;
    if (!at) truncated();
    return std::vector<uint8_t>(at, at + n);
}

std::string StateReader::string() {
    const std::vector<uint8_t> b = bytes();
    return std::string(b.begin(), b.end());
}

std::vector<bool> StateReader::bits() {
    const uint64_t n = get<uint64_t>();
    const std::vector<uint8_t> packed = bytes();
    if (packed.size() != (n + 7) / 8)
        throw Error(m_path + ": the " + m_name + "'s bits do not match their count (" + std::to_string(n) +
                    " bits in " + std::to_string(packed.size()) + " bytes)");
    std::vector<bool> out(static_cast<size_t>(n));
    for (size_t k = 0; k < out.size(); ++k)
        out[k] = (packed[k / 8] >> (k % 8)) & 1u;
    return out;
}

void StateReader::truncated() const {
    throw Error(m_path + ": " + m_name + " truncated at byte " + std::to_string(m_r.position()));
}

bool is_state_file(const std::string& path, const StateKind& kind) {
    std::ifstream in(path, std::ios::binary);
    char magic[8] = {};
    return in.read(magic, 8) && std::memcmp(magic, kind.magic.data(), 8) == 0;
}

}  // namespace folio
