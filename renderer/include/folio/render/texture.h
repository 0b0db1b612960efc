#pragma once
// A texture in linear floats, looked up bilinearly at glTF texture coordinates (u right, v down
// from the image's top row), wrapping (repeat) in both directions.
#include <array>
#include <vector>

namespace folio::render {

class Texture {
  public:
    Texture() = default;
    /// rgba: width * height * 4 floats from the top row; `srgb` decodes the RGB channels.
    Texture(int width, int height, std::vector<float> rgba, bool srgb);

    std::array<double, 4> lookup(double u, double v) const;
    int width() const { return m_width; }
    int height() const { return m_height; }

  private:
    int m_width = 0, m_height = 0;
    std::vector<float> m_rgba;
};

}  // namespace folio::render
