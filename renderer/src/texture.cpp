#include "folio/render/texture.h"

#include <cmath>

#include "folio/error.h"
#include "folio/render/image.h"

namespace folio::render {

Texture::Texture(int width, int height, std::vector<float> rgba, bool srgb)
    : m_width(width), m_height(height), m_rgba(std::move(rgba)) {
    if (width <= 0 || height <= 0 ||
        m_rgba.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 4)
        throw Error("texture: " + std::to_string(width) + "x" + std::to_string(height) +
                    " does not match its data");
    if (srgb)
        for (size_t i = 0; i < m_rgba.size(); ++i)
            if (i % 4 != 3) m_rgba[i] = static_cast<float>(srgb_decode(m_rgba[i]));
}

std::array<double, 4> Texture::lookup(double u, double v) const {
    if (m_width == 0) return {1, 1, 1, 1};
    if (!std::isfinite(u) || !std::isfinite(v)) u = v = 0;
    const double x = (u - std::floor(u)) * m_width - 0.5, y = (v - std::floor(v)) * m_height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double tx = x - fx, ty = y - fy;
    const auto wrap = [](long i, int n) {
        const long m = i % n;
        return static_cast<size_t>(m < 0 ? m + n : m);
    };
    const size_t x0 = wrap(static_cast<long>(fx), m_width), x1 = wrap(static_cast<long>(fx) + 1, m_width);
    const size_t y0 = wrap(static_cast<long>(fy), m_height), y1 = wrap(static_cast<long>(fy) + 1, m_height);
    const size_t w = static_cast<size_t>(m_width);
    std::array<double, 4> out{};
    for (size_t c = 0; c < 4; ++c) {
        const double a = m_rgba[(y0 * w + x0) * 4 + c], b = m_rgba[(y0 * w + x1) * 4 + c];
        const double d = m_rgba[(y1 * w + x0) * 4 + c], e = m_rgba[(y1 * w + x1) * 4 + c];
        out[c] = (1 - ty) * ((1 - tx) * a + tx * b) + ty * ((1 - tx) * d + tx * e);
    }
    return out;
}

}  // namespace folio::render
