#pragma once
// What a ray query returns: where it meets a surface and the media on the surface's two sides.
#include <cstdint>

#include "folio/vec3.h"

namespace folio {

/// A ray-surface hit resolved in double precision.
struct SurfaceHit {
    double t = 0;       ///< distance along the unit direction (um)
    Vec3 normal;        ///< unit geometric normal, pointing into the `front` medium
    int32_t front = 0;  ///< medium on the side the normal points to
    int32_t back = 0;   ///< medium on the other side
    int32_t film = -1;  ///< index of the thin-film stack on this surface (SampleScene::films), -1: none
};

}  // namespace folio
