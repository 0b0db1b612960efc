// The .gbrdf reader rejects every malformed input with a clear error.
#include "folio/gbrdf_format.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "folio/crc32.h"
#include "folio/entry_coding.h"
#include "folio/error.h"
#include "folio/log_quantizer.h"
#include "support/analytic_table.h"
#include "support/dense_grid.h"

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

TableData plain(TableData t) {
    t.layout = GbrdfLayout::Plain;
    return t;
}

// Written plain, a two-sided table is version 2: the front exactly as version 1 and the back a
// whole version-1 encoding inside it; a one-sided table is version 1, byte for byte what a
// version-1 writer wrote, so version-1 readers keep reading every one-sided file.
TEST(GbrdfFormat, TwoSidedTablesRoundTripAsVersionTwo) {
    const TableData t = plain(two_sided_table());
    const std::vector<uint8_t> one = encode_gbrdf(plain(small_table())), two = encode_gbrdf(t);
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
    EXPECT_EQ(back.layout, GbrdfLayout::Plain);
}

void expect_same_entries(const TaggedDome& a, const TaggedDome& b) {
    EXPECT_EQ(a.dome.split_bits(), b.dome.split_bits());
    EXPECT_EQ(a.leaf_begin, b.leaf_begin);
    EXPECT_EQ(a.tag, b.tag);
    EXPECT_EQ(a.value, b.value);  // bit for bit: the same codes
    EXPECT_EQ(a.stderr_, b.stderr_);
}

// Version 3 codes the same 16-bit codes as versions 1 and 2 without loss (entry_coding.h): the
// decoded table is identical, the file smaller; writing a decoded table again gives the same bytes.
TEST(GbrdfFormat, VersionThreeIsTheSameTableInFewerBytes) {
    const TableData translucent = test::capture_translucent(0.5, 0.3, 0.4, {0, 30, 60}, 30000, 4);
    for (const TableData* t : {&small_table(), &translucent}) {
        const std::vector<uint8_t> one = encode_gbrdf(plain(*t)), three = encode_gbrdf(*t);
        const TableData a = decode_gbrdf(one.data(), one.size(), "plain");
        const TableData b = decode_gbrdf(three.data(), three.size(), "coded");
        EXPECT_EQ(a.format_version(), t->back ? 2u : 1u);
        EXPECT_EQ(b.format_version(), 3u);
        EXPECT_EQ(b.layout, GbrdfLayout::Coded);
        expect_same_entries(a.reflection, b.reflection);
        expect_same_entries(a.transmission, b.transmission);
        ASSERT_EQ(a.back != nullptr, b.back != nullptr);
        if (a.back) {
            expect_same_entries(a.back->reflection, b.back->reflection);
            expect_same_entries(a.back->transmission, b.back->transmission);
            EXPECT_EQ(b.back->format_version(), 3u);
        }
        EXPECT_EQ(b.incidences[1].albedo, a.incidences[1].albedo);
        EXPECT_LT(three.size(), one.size() * 7 / 10) << one.size() << " plain, " << three.size() << " coded";
        EXPECT_EQ(encode_gbrdf(b), three);
        TableData again = b;
        again.layout = GbrdfLayout::Plain;
        EXPECT_EQ(encode_gbrdf(again), one);
    }
}

// The 24-incidence anisotropic table of folio_table_bench (Lambert + GGX, 100 000 rays per
// incidence): version 3 is at least 10x smaller than a dense grid at its finest facet size
// holding the same codes, so the same error (10.3x measured; version 1 is 5.0x).
TEST(GbrdfFormat, VersionThreeIsTenTimesSmallerThanADenseGrid) {
    const TableData t =
        test::capture_analytic({0.3, 0.4, 0.3, 0.12}, {0, 15, 30, 45, 60, 75}, {0, 90, 180, 270}, 100000, 5);
    const double dense = test::dense_grid_bytes(t);
    EXPECT_GE(dense / static_cast<double>(encode_gbrdf(t).size()), 10.0);
    EXPECT_LT(dense / static_cast<double>(encode_gbrdf(plain(t)).size()), 5.5);
}

// The coder's hard cases: zero and extreme codes, codes that are pure noise (the escape), sparse
// and dense tags, many incidences and the most wavelengths, leaves of mixed depth.
TEST(GbrdfFormat, EntryCodingRoundTripsAnyCodes) {
    std::mt19937_64 gen(11);
    for (int round = 0; round < 6; ++round) {
        GeodesicDome dome(1);
        for (int s = 0; s < 3 * round; ++s)
            dome.split(dome.leaves()[gen() % dome.leaves().size()]);
        dome.renumber_leaves_depth_first();
        const size_t W = round == 5 ? static_cast<size_t>(kMaxWavelengths) : 1 + round,
                     I = round == 4 ? kGbrdfMaxIncidences : 3 + 7 * round;
        EntryCodes e;
        e.leaf_begin.push_back(0);
        for (int32_t l = 0; l < dome.leaf_count(); ++l) {
            const double density = round == 4 ? 0.002 : (l % 5 == 0 ? 0.0 : 0.8);
            for (size_t k = 0; k < I; ++k)
                if (std::uniform_real_distribution<double>(0, 1)(gen) < density)
                    e.tag.push_back(static_cast<uint16_t>(k));
            e.leaf_begin.push_back(static_cast<uint32_t>(e.tag.size()));
        }
        for (size_t i = 0; i < e.tag.size() * W; ++i) {
            const uint64_t r = gen();
            const uint16_t extreme[4] = {0, 1, 65535, 32768};
            e.value.push_back(round == 0   ? extreme[r % 4]
                              : round == 1 ? static_cast<uint16_t>(r)
                                           : static_cast<uint16_t>(30000 + r % 200));
            e.stderr_.push_back(round == 2 ? static_cast<uint16_t>(r >> 16)
                                           : static_cast<uint16_t>(e.value.back() / 2));
        }
        const std::vector<uint8_t> coded = encode_entry_codes(e, W, I, dome);
        const EntryCodes back = decode_entry_codes(coded.data(), coded.size(), dome, e.tag.size(), W, I, "t");
        EXPECT_EQ(back.leaf_begin, e.leaf_begin) << round;
        EXPECT_EQ(back.tag, e.tag) << round;
        EXPECT_EQ(back.value, e.value) << round;
        EXPECT_EQ(back.stderr_, e.stderr_) << round;
        // No code costs more than 42 bits, even pure noise.
        EXPECT_LE(coded.size() * 8, 42 * (dome.leaf_count() + e.tag.size() * (1 + 2 * W)) + 8) << round;
    }
}

TEST(GbrdfFormat, MalformedCodedInputsAreClearErrors) {
    const std::vector<uint8_t> good = encode_gbrdf(small_table());
    const TableData& t = small_table();
    // The reflection dome's stream: its u32 length right after the split bits.
    const size_t split_at = 68 + t.name.size() + 8 * t.wavelength_count() +
                            t.incidences.size() * (24 + 16 * t.wavelength_count());
    const size_t length_at = split_at + (t.reflection.dome.split_bits().size() + 7) / 8;
    uint32_t length = 0;
    std::memcpy(&length, good.data() + length_at, 4);
    ASSERT_EQ(length_at + 4 + length + 4, good.size());
    {  // a stream that claims to run past the file
        std::vector<uint8_t> b = good;
        const uint32_t huge = 0x7FFFFFFFu;
        std::memcpy(b.data() + length_at, &huge, 4);
        fix_crc(b);
        EXPECT_NE(error_of(b).find("truncated"), std::string::npos) << error_of(b);
    }
    {  // a stream too short for the entries the header names: refused before allocating
        std::vector<uint8_t> b = good;
        const uint32_t few = 3;
        std::memcpy(b.data() + length_at, &few, 4);
        fix_crc(b);
        EXPECT_NE(error_of(b).find("cannot hold"), std::string::npos) << error_of(b);
    }
    {  // a stream shorter than its codes, and one with bytes left over
        std::vector<uint8_t> b = good;
        const uint32_t shorter = length - 1;
        std::memcpy(b.data() + length_at, &shorter, 4);
        fix_crc(b);
        EXPECT_NE(error_of(b).find("entry stream"), std::string::npos) << error_of(b);
        std::vector<uint8_t> c(good.begin(), good.end() - 4);
        c.push_back(0);
        c.insert(c.end(), 4, 0);
        const uint32_t longer = length + 1;
        std::memcpy(c.data() + length_at, &longer, 4);
        fix_crc(c);
        EXPECT_NE(error_of(c).find("bytes left over"), std::string::npos) << error_of(c);
    }
    {  // bytes after the last dome
        std::vector<uint8_t> b(good.begin(), good.end() - 4);
        b.push_back(7);
        b.insert(b.end(), 4, 0);
        fix_crc(b);
        EXPECT_NE(error_of(b).find("the domes end at byte"), std::string::npos) << error_of(b);
    }
    {  // every single-byte corruption of the stream, checksum made right: an error or a table
        int errors = 0;
        for (size_t i = length_at + 4; i + 4 < good.size(); ++i) {
            std::vector<uint8_t> b = good;
            b[i] = static_cast<uint8_t>(b[i] ^ 0x24);
            fix_crc(b);
            errors += error_of(b).empty() ? 0 : 1;
        }
        EXPECT_GT(errors, 0);
    }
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
