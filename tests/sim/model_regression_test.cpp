// The model-file fuzzer's corpus and every input it found, parsed again as ctest regressions:
// a model or a folio::Error that names the file, nothing else.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/model/json_reader.h"
#include "folio/model/model_spec.h"

namespace folio {
namespace {

TEST(ModelRegression, EveryCorpusFileParsesOrFailsCleanly) {
    const std::filesystem::path corpus = std::string(FOLIO_SOURCE_DIR) + "/tests/data/model_corpus";
    ASSERT_TRUE(std::filesystem::is_directory(corpus)) << corpus;
    int files = 0, valid = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        std::ifstream in(entry.path(), std::ios::binary);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        ++files;
        try {
            const ModelSpec m = parse_model(parse_json_text(text, "corpus.model.json"), "corpus.model.json");
            EXPECT_FALSE(m.incidences().empty());
            ++valid;
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind("corpus.model.json", 0), 0u)
                << entry.path() << ": " << e.what();
        }
    }
    EXPECT_GT(files, 0);
    std::printf("%d corpus files, %d valid models\n", files, valid);
}

}  // namespace
}  // namespace folio
