#include "folio/rgl/tensor_file.h"

#include <cstring>
#include <fstream>
#include <iterator>

#include "folio/error.h"
#include "folio/output_file.h"

namespace folio {
namespace {

constexpr char kMagic[12] = {'t', 'e', 'n', 's', 'o', 'r', '_', 'f', 'i', 'l', 'e', '\0'};
constexpr uint8_t kVersionMajor = 1, kVersionMinor = 0;
constexpr size_t kAlignment = 8;

template <typename T> void put(std::vector<uint8_t>& out, T value) {
    // Little-endian, whatever the host: byte by byte.
    for (size_t b = 0; b < sizeof(T); ++b)
        out.push_back(static_cast<uint8_t>(static_cast<uint64_t>(value) >> (8 * b)));
}

/// Reads little-endian integers from a byte range, failing with the file's name past its end.
class Cursor {
  public:
    Cursor(const uint8_t* data, size_t size, const std::string& where)
        : m_data(data), m_size(size), m_where(where) {}
    template <typename T> T get(const char* what) {
        if (m_size - m_pos < sizeof(T))
            throw Error(m_where + ": not a tensor file: truncated in " + what + " at byte " +
                        std::to_string(m_pos) + " of " + std::to_string(m_size));
        uint64_t v = 0;
        for (size_t b = 0; b < sizeof(T); ++b)
            v |= static_cast<uint64_t>(m_data[m_pos + b]) << (8 * b);
        m_pos += sizeof(T);
        return static_cast<T>(v);
    }
    std::string text(size_t n, const char* what) {
        if (m_size - m_pos < n)
            throw Error(m_where + ": not a tensor file: truncated in " + what + " at byte " +
                        std::to_string(m_pos) + " of " + std::to_string(m_size));
        std::string s(reinterpret_cast<const char*>(m_data + m_pos), n);
        m_pos += n;
        return s;
    }

  private:
    const uint8_t* m_data;
    size_t m_size, m_pos = 0;
    const std::string& m_where;
};

}  // namespace

size_t tensor_type_size(uint8_t code) {
    switch (code) {
    case 1:
    case 2:
        return 1;
    case 3:
    case 4:
    case 9:
        return 2;
    case 5:
    case 6:
    case 10:
        return 4;
    case 7:
    case 8:
    case 11:
        return 8;
    default:
        return 0;
    }
}

std::string to_string(TensorType type) {
    static const char* names[] = {"uint8",  "int8",  "uint16",  "int16",   "uint32", "int32",
                                  "uint64", "int64", "float16", "float32", "float64"};
    const auto code = static_cast<uint8_t>(type);
    return code >= 1 && code <= 11 ? names[code - 1] : "invalid";
}

uint64_t TensorField::element_count() const {
    uint64_t n = 1;
    for (uint64_t s : shape)
        n *= s;
    return n;
}

std::vector<float> TensorField::floats(const std::string& where) const {
    if (type != TensorType::Float32)
        throw Error(where + ": field '" + name + "' is " + to_string(type) + ", expected float32");
    std::vector<float> v(bytes.size() / 4);
    for (size_t i = 0; i < v.size(); ++i) {
        uint32_t bits = 0;
        for (int b = 0; b < 4; ++b)
            bits |= static_cast<uint32_t>(bytes[4 * i + b]) << (8 * b);
        std::memcpy(&v[i], &bits, 4);
    }
    return v;
}

TensorFile TensorFile::decode(const uint8_t* data, size_t size, const std::string& where) {
    if (!looks_like_tensor_file(data, size))
        throw Error(where + ": not a tensor file (expected the magic \"tensor_file\" at byte 0)");
    Cursor in(data, size, where);
    in.text(sizeof(kMagic), "the magic");
    const auto major = in.get<uint8_t>("the version"), minor = in.get<uint8_t>("the version");
    if (major != kVersionMajor || minor != kVersionMinor)
        throw Error(where + ": tensor file version " + std::to_string(major) + "." + std::to_string(minor) +
                    ", expected 1.0");
    const auto count = in.get<uint32_t>("the field count");
    // Every field header takes at least 2 + 2 + 1 + 8 bytes.
    if (count > size / 13)
        throw Error(where + ": " + std::to_string(count) + " fields cannot fit in the file");
    TensorFile file;
    for (uint32_t i = 0; i < count; ++i) {
        TensorField f;
        const auto name_length = in.get<uint16_t>("a field name length");
        f.name = in.text(name_length, "a field name");
        const auto rank = in.get<uint16_t>("a field rank");
        const auto code = in.get<uint8_t>("a field dtype");
        const auto offset = in.get<uint64_t>("a field offset");
        const size_t element = tensor_type_size(code);
        if (element == 0)
            throw Error(where + ": field '" + f.name + "' has dtype code " + std::to_string(code) +
                        ", expected 1..11");
        f.type = static_cast<TensorType>(code);
        uint64_t bytes = element;
        for (uint16_t d = 0; d < rank; ++d) {
            const auto extent = in.get<uint64_t>("a field shape");
            if (extent != 0 && bytes > size / extent)
                throw Error(where + ": field '" + f.name + "' is larger than the file");
            bytes *= extent;
            f.shape.push_back(extent);
        }
        if (offset > size || bytes > size - offset)
            throw Error(where + ": field '" + f.name + "' (" + std::to_string(bytes) + " bytes at offset " +
                        std::to_string(offset) + ") runs past the end of the file (" + std::to_string(size) +
                        " bytes)");
        if (file.has(f.name)) throw Error(where + ": field '" + f.name + "' appears twice");
        f.bytes.assign(data + offset, data + offset + bytes);
        file.m_fields.push_back(std::move(f));
    }
    return file;
}

TensorFile TensorFile::read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open for reading");
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return decode(bytes.data(), bytes.size(), path);
}

std::vector<uint8_t> TensorFile::encode() const {
    size_t header = sizeof(kMagic) + 2 + 4;
    for (const TensorField& f : m_fields)
        header += 2 + f.name.size() + 2 + 1 + 8 + 8 * f.shape.size();
    std::vector<uint64_t> offsets;
    size_t at = header;
    for (const TensorField& f : m_fields) {
        at = (at + kAlignment - 1) / kAlignment * kAlignment;
        offsets.push_back(at);
        at += f.bytes.size();
    }
    std::vector<uint8_t> out(kMagic, kMagic + sizeof(kMagic));
    out.reserve(at);
    put<uint8_t>(out, kVersionMajor);
    put<uint8_t>(out, kVersionMinor);
    put<uint32_t>(out, static_cast<uint32_t>(m_fields.size()));
    for (size_t i = 0; i < m_fields.size(); ++i) {
        const TensorField& f = m_fields[i];
        put<uint16_t>(out, static_cast<uint16_t>(f.name.size()));
        out.insert(out.end(), f.name.begin(), f.name.end());
        put<uint16_t>(out, static_cast<uint16_t>(f.shape.size()));
        put<uint8_t>(out, static_cast<uint8_t>(f.type));
        put<uint64_t>(out, offsets[i]);
        for (uint64_t s : f.shape)
            put<uint64_t>(out, s);
    }
    for (size_t i = 0; i < m_fields.size(); ++i) {
        out.resize(offsets[i], 0);
        out.insert(out.end(), m_fields[i].bytes.begin(), m_fields[i].bytes.end());
    }
    return out;
}

void TensorFile::write(const std::string& path) const {
    const std::vector<uint8_t> bytes = encode();
    write_output_bytes(path, bytes.data(), bytes.size());
}

void TensorFile::add(TensorField field) {
    const size_t expected = tensor_type_size(static_cast<uint8_t>(field.type)) * field.element_count();
    if (field.bytes.size() != expected || field.name.empty() || field.name.size() > 0xffff || has(field.name))
        throw Error("tensor field '" + field.name + "': " + std::to_string(field.bytes.size()) +
                    " bytes for its shape's " + std::to_string(expected) + ", or a name empty or taken");
    m_fields.push_back(std::move(field));
}

void TensorFile::add_floats(const std::string& name, std::vector<uint64_t> shape,
                            const std::vector<float>& values) {
    TensorField f{name, TensorType::Float32, std::move(shape), {}};
    f.bytes.reserve(4 * values.size());
    for (float v : values) {
        uint32_t bits = 0;
        std::memcpy(&bits, &v, 4);
        put<uint32_t>(f.bytes, bits);
    }
    add(std::move(f));
}

void TensorFile::add_bytes(const std::string& name, const std::string& text) {
    add({name, TensorType::UInt8, {text.size()}, std::vector<uint8_t>(text.begin(), text.end())});
}

void TensorFile::add_u8(const std::string& name, std::vector<uint64_t> shape,
                        const std::vector<uint8_t>& values) {
    add({name, TensorType::UInt8, std::move(shape), values});
}

bool TensorFile::has(const std::string& name) const {
    for (const TensorField& f : m_fields)
        if (f.name == name) return true;
    return false;
}

const TensorField& TensorFile::field(const std::string& name, const std::string& where) const {
    for (const TensorField& f : m_fields)
        if (f.name == name) return f;
    throw Error(where + ": no field '" + name + "' (an RGL measured-BSDF file needs it)");
}

bool looks_like_tensor_file(const uint8_t* data, size_t size) {
    return size >= sizeof(kMagic) && std::memcmp(data, kMagic, sizeof(kMagic)) == 0;
}

bool file_is_tensor_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    uint8_t head[sizeof(kMagic)] = {};
    in.read(reinterpret_cast<char*>(head), sizeof(head));
    return in && looks_like_tensor_file(head, sizeof(head));
}

}  // namespace folio
