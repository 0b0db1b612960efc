#pragma once
// The tests build their glTF scenes with the library's builder (folio/fit/gltf_builder.h).
#include "folio/fit/gltf_builder.h"

namespace folio::test {
using folio::base64;
using folio::GltfBuilder;
using folio::MeshData;
using folio::quad_xz;
using folio::uv_sphere;
}  // namespace folio::test
