#pragma once
// What a path carries: one value per colour channel. In RGB mode the three channels are linear
// sRGB; in spectral mode one channel per wavelength of the bound tables (color_system.h).
#include <array>

#include "folio/spectrum.h"

namespace folio::render {

/// The film's channels, in float (a path's throughput and radiance), at most kMaxWavelengths.
using Channels = SpectrumOf<float>;

/// Linear RGB triple (sRGB primaries, D65 white) as read from glTF and written to the film.
using Rgb = std::array<double, 3>;

}  // namespace folio::render
