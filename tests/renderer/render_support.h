#pragma once
// Helpers for the renderer's tests: temporary files, rendering a built scene.
#include <filesystem>
#include <string>

#include "folio/render/gltf_loader.h"
#include "folio/render/renderer.h"
#include "support/gltf_writer.h"

namespace folio::test {

inline std::string temp_path(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "folio_render_tests";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

inline render::RenderResult render_built(GltfBuilder& b, const std::string& name,
                                         const render::RenderSceneOptions& so, render::RenderOptions ro) {
    const std::string path = temp_path(name + ".gltf");
    b.write(path);
    const render::RenderScene scene(render::load_gltf(path), so);
    return render::render(scene, ro);
}

}  // namespace folio::test
