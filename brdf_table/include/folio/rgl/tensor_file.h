#pragma once
// The tensor-file container of the RGL measured-BSDF files (Dupuy & Jakob 2018, "An Adaptive
// Parameterization for Efficient Material Acquisition and Rendering"; the format that pbrt-v4's
// `measured` material and Mitsuba 3's `measured` BSDF read). Little-endian:
//   "tensor_file\0" (12 bytes), u8 version major 1, u8 minor 0, u32 field count F,
//   F field headers: u16 name length, name (no terminator), u16 rank R, u8 dtype,
//     u64 offset of the data from the start of the file, u64 shape[R] (first index slowest),
//   then each field's data, row-major, at its offset.
// dtype codes: 1 u8, 2 i8, 3 u16, 4 i16, 5 u32, 6 i32, 7 u64, 8 i64, 9 f16, 10 f32, 11 f64.
// This writer aligns every field's data to 8 bytes (readers follow the offsets, so any alignment
// reads).
#include <cstdint>
#include <string>
#include <vector>

namespace folio {

enum class TensorType : uint8_t {
    UInt8 = 1,
    Int8,
    UInt16,
    Int16,
    UInt32,
    Int32,
    UInt64,
    Int64,
    Float16,
    Float32,
    Float64
};
/// Bytes per element of a dtype code; 0 for a code that is none.
size_t tensor_type_size(uint8_t code);
std::string to_string(TensorType type);

struct TensorField {
    std::string name;
    TensorType type = TensorType::Float32;
    std::vector<uint64_t> shape;
    std::vector<uint8_t> bytes;  ///< the elements, row-major, little-endian

    uint64_t element_count() const;
    /// A float32 field's elements; throws folio::Error (naming `where` and the field) otherwise.
    std::vector<float> floats(const std::string& where) const;
};

class TensorFile {
  public:
    TensorFile() = default;
    /// Parses and validates bytes (`where` names them in errors): the magic, the version, every
    /// header and every field's extent checked against the bytes present.
    static TensorFile decode(const uint8_t* data, size_t size, const std::string& where);
    static TensorFile read(const std::string& path);
    std::vector<uint8_t> encode() const;
    /// Writes to a temporary beside `path` and renames it into place.
    void write(const std::string& path) const;

    void add(TensorField field);
    void add_floats(const std::string& name, std::vector<uint64_t> shape, const std::vector<float>& values);
    void add_bytes(const std::string& name, const std::string& text);  ///< a u8 field of the text
    void add_u8(const std::string& name, std::vector<uint64_t> shape, const std::vector<uint8_t>& values);

    bool has(const std::string& name) const;
    /// The field; throws folio::Error naming `where` and the missing field.
    const TensorField& field(const std::string& name, const std::string& where) const;
    const std::vector<TensorField>& fields() const { return m_fields; }

  private:
    std::vector<TensorField> m_fields;
};

/// Whether the bytes start as a tensor file does ("tensor_file\0").
bool looks_like_tensor_file(const uint8_t* data, size_t size);
bool file_is_tensor_file(const std::string& path);

}  // namespace folio
