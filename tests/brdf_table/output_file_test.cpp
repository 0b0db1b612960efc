// Outputs that cannot be written are clear errors that leave no partial file behind.
#include "folio/output_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "support/errors.h"

namespace folio {
namespace {

namespace fs = std::filesystem;

using test::error_of;

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

TEST(OutputFile, WritesAndReplaces) {
    const fs::path dir = fs::temp_directory_path() / "folio_output_test";
    fs::create_directories(dir);
    const std::string path = (dir / "a.txt").string();
    write_output_text(path, "first");
    write_output_text(path, "second");
    EXPECT_EQ(read(path), "second");
    EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(OutputFile, AFullDiskIsAClearErrorAndTheDeviceStays) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
    const std::string msg = error_of([] { write_output_text("/dev/full", std::string(1 << 16, 'x')); });
    EXPECT_NE(msg.find("/dev/full: cannot write: No space left on device"), std::string::npos) << msg;
    EXPECT_TRUE(fs::is_character_file("/dev/full"));  // written in place, never replaced
    EXPECT_FALSE(fs::exists("/dev/full.tmp"));
}

TEST(OutputFile, MissingDirectoryOrADirectoryIsAClearError) {
    EXPECT_NE(error_of([] {
                  write_output_text("/no/such/dir/t.gbrdf", "x");
              }).find("/no/such/dir/t.gbrdf: cannot write: no such directory '/no/such/dir'"),
              std::string::npos);
    const fs::path dir = fs::temp_directory_path() / "folio_output_test";
    fs::create_directories(dir / "sub");
    EXPECT_NE(error_of([&] { write_output_text((dir / "sub").string(), "x"); }).find("it is a directory"),
              std::string::npos);
}

// A writer that fails half way leaves the old file as it was and no temporary.
TEST(OutputFile, AFailedWriteKeepsTheOldFile) {
    const fs::path dir = fs::temp_directory_path() / "folio_output_test";
    fs::create_directories(dir);
    const std::string path = (dir / "keep.txt").string();
    write_output_text(path, "good");
    const std::string msg = error_of([&] {
        write_output(path, [&](const std::string& target) {
            std::ofstream(target) << "half";
            throw Error(path + ": cannot write: simulated failure");
        });
    });
    EXPECT_NE(msg.find("simulated failure"), std::string::npos);
    EXPECT_EQ(read(path), "good");
    EXPECT_FALSE(fs::exists(path + ".tmp"));
}

}  // namespace
}  // namespace folio
