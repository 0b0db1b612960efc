#pragma once
// The fitted lobes in GLSL (the formulas of brdf_table/include/folio/lobes/lobe_math.h, line by
// line) and the preview's shaders: a sphere and a tilted page drawn as impostors over their
// viewports, lit by one directional light, tone-mapped to sRGB.
namespace folio::view {

extern const char* const kVertexShader;
extern const char* const kFragmentShader;

}  // namespace folio::view
