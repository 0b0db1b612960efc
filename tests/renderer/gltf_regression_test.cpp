// The glTF fuzzer's corpus and every input it found, loaded again as ctest regressions: a scene
// built into Embree, or a folio::Error, nothing else. The first byte of each file chose the
// container in the fuzzer (odd: .glb); the rest is the file.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/render/gltf_loader.h"
#include "folio/render/render_scene.h"
#include "render_support.h"

namespace folio::render {
namespace {

TEST(GltfRegression, EveryCorpusFileLoadsOrFailsCleanly) {
    const std::filesystem::path corpus = std::string(FOLIO_SOURCE_DIR) + "/tests/data/gltf_corpus";
    ASSERT_TRUE(std::filesystem::is_directory(corpus)) << corpus;
    int files = 0, valid = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        std::ifstream in(entry.path(), std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (bytes.empty()) continue;
        ++files;
        const std::string path = test::temp_path(std::string("corpus") + ((bytes[0] & 1) ? ".glb" : ".gltf"));
        std::ofstream(path, std::ios::binary) << bytes.substr(1);
        try {
            RenderSceneOptions options;
            options.default_bindings = false;
            const RenderScene scene(load_gltf(path), options);
            ++valid;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()), "") << entry.path();
        }
    }
    EXPECT_GT(files, 0);
    std::printf("%d corpus files, %d valid scenes\n", files, valid);
}

}  // namespace
}  // namespace folio::render
