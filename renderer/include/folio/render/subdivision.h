#pragma once
// Catmull-Clark refinement of a triangle mesh with OpenSubdiv (Far, uniform refinement).
// glTF stores only triangles, so consecutive triangle pairs that share an edge and form a
// convex quad are merged back into quads first (how exporters split quads); the rest stay
// triangles. Boundaries keep their edges and corners (a page keeps its corners); positions
// use vertex interpolation, texture coordinates varying (bilinear) interpolation, and normals
// are recomputed from the refined surface.
#include "folio/render/scene_desc.h"

namespace folio::render {

/// The most Catmull-Clark steps a mesh may ask for (each quadruples its faces).
inline constexpr int kMaxSubdivisionLevels = 6;

/// Refines `mesh` in place by `levels` (1..kMaxSubdivisionLevels) Catmull-Clark steps.
void subdivide_catmull_clark(MeshDesc& mesh, int levels);

}  // namespace folio::render
