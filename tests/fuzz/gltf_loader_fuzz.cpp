// libFuzzer target for the glTF loader: any bytes, as a .gltf (JSON) or a .glb (binary) file,
// give a scene -- loaded and built into Embree -- or a folio::Error, never a crash, a sanitizer
// report, another exception type or an unbounded allocation. Built with clang (FOLIO_FUZZ=ON):
//   cmake --build build/fuzz --target gltf_loader_fuzz
//   build/fuzz/bin/gltf_loader_fuzz -max_total_time=600 -rss_limit_mb=2048 -dict=tests/fuzz/gltf.dict \
//       corpus/ tests/data/gltf_corpus
// The first byte chooses the container (odd: .glb), the rest is the file. Every input kept in
// tests/data/gltf_corpus is loaded again by ctest (GltfRegression).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "folio/error.h"
#include "folio/render/gltf_loader.h"
#include "folio/render/render_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const std::string path =
        "/tmp/folio-gltf-fuzz-" + std::to_string(getpid()) + ((data[0] & 1) ? ".glb" : ".gltf");
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data + 1, 1, size - 1, f);
        std::fclose(f);
    } else {
        return 0;
    }
    try {
        folio::render::RenderSceneOptions options;
        options.default_bindings = false;
        const folio::render::RenderScene scene(folio::render::load_gltf(path), options);
    } catch (const folio::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}
