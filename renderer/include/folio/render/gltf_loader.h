#pragma once
// glTF 2.0 (.gltf with external or embedded buffers, and .glb) through tinygltf, into a
// SceneDesc. Meshes whose extras ask for it ("subdivide": N) are refined N levels by
// Catmull-Clark (subdivision.h). Errors name the file and what is wrong (missing buffer,
// index out of range, unsupported primitive) and throw folio::Error.
#include <string>

#include "folio/render/scene_desc.h"

namespace folio::render {

SceneDesc load_gltf(const std::string& path);

}  // namespace folio::render
