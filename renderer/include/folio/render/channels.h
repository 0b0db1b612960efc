#pragma once
// What a path carries: one value per colour channel. In RGB mode the three channels are linear
// sRGB; in spectral mode one channel per wavelength of the bound tables (color_system.h).
#include <algorithm>
#include <array>
#include <cmath>

namespace folio::render {

inline constexpr int kMaxChannels = 64;

struct Channels {
    std::array<float, kMaxChannels> v{};
    int n = 3;

    Channels() = default;
    explicit Channels(int count, float value = 0.0f) : n(count) {
        std::fill(v.begin(), v.begin() + n, value);
    }

    float& operator[](int i) { return v[static_cast<size_t>(i)]; }
    float operator[](int i) const { return v[static_cast<size_t>(i)]; }

    Channels& operator+=(const Channels& b) {
        for (int i = 0; i < n; ++i)
            v[i] += b.v[i];
        return *this;
    }
    Channels& operator*=(const Channels& b) {
        for (int i = 0; i < n; ++i)
            v[i] *= b.v[i];
        return *this;
    }
    Channels& operator*=(double s) {
        const float f = static_cast<float>(s);
        for (int i = 0; i < n; ++i)
            v[i] *= f;
        return *this;
    }
    Channels operator*(const Channels& b) const {
        Channels r = *this;
        r *= b;
        return r;
    }
    Channels operator*(double s) const {
        Channels r = *this;
        r *= s;
        return r;
    }
    Channels operator+(const Channels& b) const {
        Channels r = *this;
        r += b;
        return r;
    }

    float max() const {
        float m = 0;
        for (int i = 0; i < n; ++i)
            m = std::max(m, v[i]);
        return m;
    }
    float mean() const {
        float s = 0;
        for (int i = 0; i < n; ++i)
            s += v[i];
        return n ? s / static_cast<float>(n) : 0.0f;
    }
    bool is_black() const {
        for (int i = 0; i < n; ++i)
            if (v[i] != 0.0f) return false;
        return true;
    }
    /// True when every channel is finite and non-negative.
    bool is_valid() const {
        for (int i = 0; i < n; ++i)
            if (!(v[i] >= 0.0f) || !std::isfinite(v[i])) return false;
        return true;
    }
};

/// Linear RGB triple (sRGB primaries, D65 white) as read from glTF and written to the film.
using Rgb = std::array<double, 3>;

}  // namespace folio::render
