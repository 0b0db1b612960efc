// The fuzzer's corpus and every crash or slow input it found, decoded as ctest regressions.
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "folio/brdf_table.h"
#include "folio/crc32.h"
#include "folio/error.h"

namespace folio {
namespace {

TEST(GbrdfRegression, EveryCorpusFileDecodesOrFailsCleanly) {
    const char* dir = std::getenv("FOLIO_GBRDF_CORPUS");
    const std::filesystem::path corpus =
        dir ? dir : std::string(FOLIO_SOURCE_DIR) + "/tests/data/gbrdf_corpus";
    ASSERT_TRUE(std::filesystem::is_directory(corpus)) << corpus;
    int files = 0, valid = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        std::ifstream in(entry.path(), std::ios::binary);
        std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        ++files;
        // As stored, then with the checksum made right (the fuzzer runs without the checksum
        // test, so its inputs reach the parser behind it).
        for (int pass = 0; pass < 2; ++pass) {
            if (pass == 1 && bytes.size() >= 4) {
                const uint32_t c = crc32(bytes.data(), bytes.size() - 4);
                std::memcpy(bytes.data() + bytes.size() - 4, &c, 4);
            }
            try {
                const BrdfTable table(decode_gbrdf(bytes.data(), bytes.size(), entry.path().string()));
                const Spectrum f = table.f(direction_deg(30, 10), direction_deg(40, 200));
                const std::optional<ExitSample> s = table.sample_exit(direction_deg(30, 10), 0.3, 0.6, 0.2);
                EXPECT_TRUE(f.is_valid() && (!s || s->pdf > 0));
                valid += pass;
            } catch (const Error& e) {
                EXPECT_NE(std::string(e.what()), "");
            }
        }
    }
    EXPECT_GT(files, 0);
    std::printf("%d corpus files, %d valid tables\n", files, valid);
}

}  // namespace
}  // namespace folio
