// The .gbrdf reader rejects every malformed input with a clear error.
#include "folio/gbrdf_format.h"

#include <cmath>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "folio/crc32.h"
#include "folio/error.h"
#include "folio/log_quantizer.h"
#include "support/analytic_table.h"

namespace folio {
namespace {

const TableData& small_table() {
    static const TableData t = test::capture_analytic({}, {0, 40}, {0}, 20000, 3);
    return t;
}

std::string error_of(const std::vector<uint8_t>& bytes) {
    try {
        decode_gbrdf(bytes.data(), bytes.size(), "t.gbrdf");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

void fix_crc(std::vector<uint8_t>& b) {
    const uint32_t c = crc32(b.data(), b.size() - 4);
    std::memcpy(b.data() + b.size() - 4, &c, 4);
}

TEST(LogQuantizer, ErrorIsBounded) {
    EXPECT_NEAR(LogQuantizer::max_relative_error(), 3.385e-4, 1e-6);
    for (double v = 1e-9; v < 1e9; v *= 1.37) {
        const double back = LogQuantizer::decode(LogQuantizer::encode(v));
        EXPECT_LE(std::fabs(back - v) / v, LogQuantizer::max_relative_error() * (1 + 1e-9)) << v;
    }
    EXPECT_EQ(LogQuantizer::decode(LogQuantizer::encode(0.0)), 0.0);
    EXPECT_EQ(LogQuantizer::decode(LogQuantizer::encode(1e-12)), 0.0);
}

TEST(GbrdfFormat, RoundTripWithinTheStatedQuantisation) {
    const TableData& t = small_table();
    const std::vector<uint8_t> bytes = encode_gbrdf(t);
    const TableData back = decode_gbrdf(bytes.data(), bytes.size(), "rt");
    ASSERT_EQ(back.reflection.entries(), t.reflection.entries());
    EXPECT_EQ(back.reflection.dome.leaf_count(), t.reflection.dome.leaf_count());
    EXPECT_EQ(back.reflection.tag, t.reflection.tag);
    for (size_t i = 0; i < t.reflection.value.size(); ++i) {
        EXPECT_NEAR(back.reflection.value[i], t.reflection.value[i],
                    t.reflection.value[i] * LogQuantizer::max_relative_error() * 1.0001 + 1e-9);
        // The quantisation is far below the Monte Carlo error of every value.
        EXPECT_LT(t.reflection.value[i] * LogQuantizer::max_relative_error(),
                  0.05 * t.reflection.stderr_[i] + 1e-9);
    }
    EXPECT_EQ(back.incidences.size(), 2u);
    EXPECT_NEAR(back.incidences[1].albedo[0], t.incidences[1].albedo[0], 1e-6);
    // Writing goes through a temporary file renamed into place.
    const std::string path = (std::filesystem::temp_directory_path() / "folio_rt_test.gbrdf").string();
    write_gbrdf(t, path);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    EXPECT_EQ(read_gbrdf(path).reflection.entries(), t.reflection.entries());
    std::filesystem::remove(path);
}

TEST(GbrdfFormat, MalformedInputsAreClearErrors) {
    const std::vector<uint8_t> good = encode_gbrdf(small_table());
    EXPECT_EQ(error_of(good), "");
    {  // truncated, everywhere
        for (size_t n : {size_t(0), size_t(10), size_t(67), size_t(100), good.size() - 1}) {
            std::vector<uint8_t> b(good.begin(), good.begin() + static_cast<long>(n));
            EXPECT_NE(error_of(b), "") << n;
        }
        std::vector<uint8_t> b(good.begin(), good.begin() + 40);
        EXPECT_NE(error_of(b).find("truncated"), std::string::npos) << error_of(b);
    }
    {  // wrong magic
        std::vector<uint8_t> b = good;
        b[0] = 'X';
        EXPECT_NE(error_of(b).find("wrong magic"), std::string::npos);
    }
    {  // unknown version
        std::vector<uint8_t> b = good;
        b[8] = 9;
        fix_crc(b);
        EXPECT_NE(error_of(b).find("unknown format version 9"), std::string::npos) << error_of(b);
    }
    {  // counts that do not fit the file: a huge incidence or entry count must not allocate
        std::vector<uint8_t> b = good;
        const uint32_t huge = 0xFFFFFFF0u;
        std::memcpy(b.data() + 32, &huge, 4);  // reflection entries
        fix_crc(b);
        EXPECT_NE(error_of(b).find("impossible tree counts"), std::string::npos) << error_of(b);
        std::vector<uint8_t> c = good;
        const uint32_t many = 4000;
        std::memcpy(c.data() + 20, &many, 4);  // incidences
        fix_crc(c);
        EXPECT_NE(error_of(c).find("bytes but the file has"), std::string::npos) << error_of(c);
    }
    {  // checksum mismatch
        std::vector<uint8_t> b = good;
        b[b.size() / 2] ^= 0x40;
        EXPECT_NE(error_of(b).find("checksum mismatch"), std::string::npos);
    }
    {  // NaN albedo (with a valid checksum)
        std::vector<uint8_t> b = good;
        const float nan = std::nanf("");
        const size_t name = small_table().name.size();
        std::memcpy(b.data() + 68 + name + 8 + 24, &nan, 4);
        fix_crc(b);
        EXPECT_NE(error_of(b).find("NaN or negative albedo"), std::string::npos) << error_of(b);
    }
    {  // every single-byte corruption with a valid checksum: an error or a valid table, never a crash
        for (size_t i = 0; i + 4 < good.size(); i += 7) {
            std::vector<uint8_t> b = good;
            b[i] = static_cast<uint8_t>(b[i] + 0x5B);
            fix_crc(b);
            (void)error_of(b);
        }
    }
}

/// small_table() with a back side: another capture (other incidences and seed) of the same light.
TableData two_sided_table() {
    TableData t = small_table();
    TableData back = test::capture_analytic({0.5, 0.2, 0.1, 0.3}, {0, 25, 70}, {0}, 20000, 9);
    back.name = t.name;
    t.back = std::make_shared<const TableData>(std::move(back));
    return t;
}

// A two-sided table is version 2: the front exactly as version 1 and the back a whole version-1
// encoding inside it; a one-sided table stays version 1, byte for byte what a version-1 writer
// wrote, so version-1 readers keep reading every one-sided file.
TEST(GbrdfFormat, TwoSidedTablesRoundTripAsVersionTwo) {
    const TableData t = two_sided_table();
    const std::vector<uint8_t> one = encode_gbrdf(small_table()), two = encode_gbrdf(t);
    uint32_t version = 0;
    std::memcpy(&version, one.data() + 8, 4);
    EXPECT_EQ(version, 1u);
    std::memcpy(&version, two.data() + 8, 4);
    EXPECT_EQ(version, 2u);
    // The front of the version-2 file is the version-1 file up to its checksum (flags and version
    // aside).
    for (size_t i = 16; i + 4 < one.size(); ++i)
        ASSERT_EQ(one[i], two[i]) << i;
    const TableData back = decode_gbrdf(two.data(), two.size(), "two");
    ASSERT_TRUE(back.back);
    EXPECT_FALSE(decode_gbrdf(one.data(), one.size(), "one").back);
    EXPECT_EQ(back.reflection.entries(), t.reflection.entries());
    EXPECT_EQ(back.back->incidences.size(), 3u);
    EXPECT_EQ(back.back->reflection.tag, t.back->reflection.tag);
    for (size_t i = 0; i < t.back->reflection.value.size(); ++i)
        EXPECT_NEAR(back.back->reflection.value[i], t.back->reflection.value[i],
                    t.back->reflection.value[i] * LogQuantizer::max_relative_error() * 1.0001 + 1e-9);
    EXPECT_EQ(back.format_version(), 2u);
}

TEST(GbrdfFormat, MalformedTwoSidedInputsAreClearErrors) {
    const std::vector<uint8_t> two = encode_gbrdf(two_sided_table());
    EXPECT_EQ(error_of(two), "");
    {  // the back flag in a version-1 file, and a version-2 file without it
        std::vector<uint8_t> b = two;
        b[8] = 1;
        fix_crc(b);
        EXPECT_NE(error_of(b).find("a back side in a version-1 file"), std::string::npos) << error_of(b);
        std::vector<uint8_t> c = encode_gbrdf(small_table());
        c[8] = 2;
        fix_crc(c);
        EXPECT_NE(error_of(c).find("a version-2 file without a back side"), std::string::npos) << error_of(c);
    }
    {  // a back length beyond the file must not be read past it
        std::vector<uint8_t> b = two;
        const std::vector<uint8_t> one = encode_gbrdf(small_table());
        const uint64_t huge = uint64_t(1) << 40;
        std::memcpy(b.data() + one.size() - 4, &huge, 8);
        fix_crc(b);
        EXPECT_NE(error_of(b).find("longer than the file"), std::string::npos) << error_of(b);
    }
    {  // truncated anywhere in the back side
        for (size_t cut : {size_t(1), size_t(50), size_t(500)}) {
            std::vector<uint8_t> b(two.begin(), two.end() - static_cast<long>(cut));
            EXPECT_NE(error_of(b), "") << cut;
        }
    }
    {  // the back's own damage is named as the back's
        std::vector<uint8_t> b = two;
        const std::vector<uint8_t> one = encode_gbrdf(small_table());
        b[one.size() + 4 + 8] = 'X';  // the back's magic
        fix_crc(b);
        EXPECT_NE(error_of(b).find("(back side)"), std::string::npos) << error_of(b);
    }
    {  // every single-byte corruption with a valid checksum: an error or a valid table
        for (size_t i = 0; i + 4 < two.size(); i += 11) {
            std::vector<uint8_t> b = two;
            b[i] = static_cast<uint8_t>(b[i] + 0x5B);
            fix_crc(b);
            (void)error_of(b);
        }
    }
    {  // the writer refuses a back side of other wavelengths, or with its own back
        TableData t = two_sided_table();
        TableData other = *t.back;
        other.wavelengths_nm[0] += 1;
        t.back = std::make_shared<const TableData>(other);
        EXPECT_THROW(encode_gbrdf(t), Error);
        TableData nested = two_sided_table();
        TableData inner = *nested.back;
        inner.back = nested.back;
        nested.back = std::make_shared<const TableData>(inner);
        EXPECT_THROW(encode_gbrdf(nested), Error);
    }
}

TEST(GbrdfFormat, WriterRefusesImpossibleContent) {
    TableData t = small_table();
    t.reflection.value[0] = std::nan("");
    EXPECT_THROW(encode_gbrdf(t), Error);
    t = small_table();
    t.incidences[0].albedo[0] = -1;
    EXPECT_THROW(encode_gbrdf(t), Error);
}

}  // namespace
}  // namespace folio
