#pragma once
// glTF 2.0 (.gltf with external or embedded buffers, and .glb) through tinygltf, into a
// SceneDesc. Meshes whose extras ask for it ("subdivide": N) are refined N levels by
// Catmull-Clark (subdivision.h). Errors name the file and what is wrong (missing buffer,
// index out of range, unsupported primitive) and throw folio::Error.
#include <string>

#include "folio/render/scene_desc.h"

namespace folio::render {

SceneDesc load_gltf(const std::string& path);

/// Dresses the scene's material `name` in the first material of the glTF file `path` (e.g. one
/// folio-fit --export-gltf wrote): its factors and extensions, its name kept, its table bindings
/// (extras.folio_bind) dropped. Errors name the material or the file: no such material in the
/// scene, none in the file, or a textured one (its textures belong to the other file).
void replace_material(SceneDesc& scene, const std::string& name, const std::string& path);

}  // namespace folio::render
