#pragma once
// One value per wavelength (or per colour channel), in a fixed-size array: what a BSDF returns,
// what a path carries, what a capture tallies per ray. kMaxWavelengths is Folio's one limit on
// the wavelengths of a model, a table and a render; every reader and parser refuses more with
// this constant in its message.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace folio {

inline constexpr int kMaxWavelengths = 64;

/// n values of T in [0, n). Only those are set, read and copied: the rest of the array is left
/// uninitialised, so a spectrum of a few wavelengths costs a few values, not 64.
template <class T> struct SpectrumOf {
    std::array<T, kMaxWavelengths> v;
    int n = 0;

    SpectrumOf() = default;
    explicit SpectrumOf(int count, T value = T(0)) : n(std::clamp(count, 0, kMaxWavelengths)) {
        std::fill(v.begin(), v.begin() + n, value);
    }
    SpectrumOf(const SpectrumOf& o) : n(o.n) { std::copy(o.v.begin(), o.v.begin() + n, v.begin()); }
    SpectrumOf& operator=(const SpectrumOf& o) {
        n = o.n;
        std::copy(o.v.begin(), o.v.begin() + n, v.begin());
        return *this;
    }

    T& operator[](int i) { return v[static_cast<size_t>(i)]; }
    T operator[](int i) const { return v[static_cast<size_t>(i)]; }
    T* data() { return v.data(); }
    const T* data() const { return v.data(); }
    int size() const { return n; }
    std::vector<T> to_vector() const { return std::vector<T>(v.begin(), v.begin() + n); }

    SpectrumOf& operator+=(const SpectrumOf& b) {
        for (int i = 0; i < n; ++i)
            v[i] += b.v[i];
        return *this;
    }
    SpectrumOf& operator*=(const SpectrumOf& b) {
        for (int i = 0; i < n; ++i)
            v[i] *= b.v[i];
        return *this;
    }
    SpectrumOf& operator*=(double s) {
        const T f = static_cast<T>(s);
        for (int i = 0; i < n; ++i)
            v[i] *= f;
        return *this;
    }
    SpectrumOf operator*(const SpectrumOf& b) const {
        SpectrumOf r = *this;
        r *= b;
        return r;
    }
    SpectrumOf operator*(double s) const {
        SpectrumOf r = *this;
        r *= s;
        return r;
    }
    SpectrumOf operator+(const SpectrumOf& b) const {
        SpectrumOf r = *this;
        r += b;
        return r;
    }

    T max() const {
        T m = 0;
        for (int i = 0; i < n; ++i)
            m = std::max(m, v[i]);
        return m;
    }
    T mean() const {
        T s = 0;
        for (int i = 0; i < n; ++i)
            s += v[i];
        return n ? s / static_cast<T>(n) : T(0);
    }
    bool is_black() const {
        for (int i = 0; i < n; ++i)
            if (v[i] != T(0)) return false;
        return true;
    }
    /// True when every value is finite and non-negative.
    bool is_valid() const {
        for (int i = 0; i < n; ++i)
            if (!(v[i] >= T(0)) || !std::isfinite(v[i])) return false;
        return true;
    }
};

/// Per-wavelength values in double: BSDFs, tables, the simulator's weights.
using Spectrum = SpectrumOf<double>;

}  // namespace folio
