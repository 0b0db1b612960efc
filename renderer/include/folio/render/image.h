#pragma once
// Float RGBA images and their files: OpenEXR (32-bit float, linear), PNG previews (sRGB
// transfer curve, 8 bit) and 8-bit textures read with stb_image.
#include <string>
#include <vector>

namespace folio::render {

struct Image {
    int width = 0, height = 0;
    std::vector<float> rgba;  ///< row-major from the top row, 4 floats per pixel

    Image() = default;
    Image(int w, int h)
        : width(w), height(h), rgba(static_cast<size_t>(w) * static_cast<size_t>(h) * 4, 0.0f) {}
    float* pixel(int x, int y) {
        return &rgba[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4];
    }
    const float* pixel(int x, int y) const {
        return &rgba[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4];
    }
};

/// Reads R, G, B (and A, default 1) of an OpenEXR file as float. Throws folio::Error naming
/// the file when it cannot be read or has no R, G, B channels.
Image read_exr(const std::string& path);
/// Writes 32-bit float RGBA, through a temporary name and a rename.
void write_exr(const std::string& path, const Image& image);

/// sRGB transfer curve (IEC 61966-2-1) and its inverse, on [0, 1].
double srgb_encode(double linear);
double srgb_decode(double encoded);

/// Tone-mapped preview: linear * 2^exposure, clamped to [0, 1], sRGB-encoded, 8-bit RGB PNG.
void write_png(const std::string& path, const Image& image, double exposure_stops = 0.0);

/// An 8-bit image file (PNG, JPEG, ...) as floats in [0, 1], still encoded (no sRGB decoding);
/// `channels` is what the file holds (1..4), the data is always RGBA.
struct Texels {
    int width = 0, height = 0, channels = 0;
    std::vector<float> rgba;
};
Texels read_8bit_image(const std::string& path);

}  // namespace folio::render
