#pragma once
// Exact Exp(1) deviates by the ziggurat method (Marsaglia & Tsang 2000, "The ziggurat method for
// generating random variables", J. Stat. Softw. 5(8)), 256 layers: 97.8 % of draws cost one
// 64-bit random number, a multiply and a comparison, against a logarithm for -ln(1 - u).
//
// The density f(x) = exp(-x) on [0, inf) is covered by 256 layers of equal area v: the base, a
// rectangle [0, r] x [0, f(r)] with the tail beyond r (area r f(r) + f(r) = v), and above it
// rectangles k = 1 .. 255 of width x_k spanning f(x_k) <= y <= f(x_{k+1}), where
//   x_1 = r,  x_{k+1} = -ln(f(x_k) + v / x_k),  x_256 = 0,
// and the base's pseudo-width x_0 = v / f(r). A layer k drawn uniformly and a point X = u x_k in
// it: for X < x_{k+1} the point lies under the curve whatever its height (the core: accept X).
// Otherwise, for k = 0, X is in the tail: by the exponential's lack of memory, r + Exp(1)
// (r - ln u); for k >= 1, a height y uniform on [f(x_k), f(x_{k+1})] accepts X when y < f(X)
// and a fresh draw starts over when not. Each accepted X has density f exactly (the method's
// standard argument: every point under the curve is equally likely).
//
// r = 7.69711747013104972 and v = 3.949659822581572e-3 make x_256 vanish (Marsaglia & Tsang's
// constants for 256 layers); the layer's index and the position in it come from separate bits
// of one 64-bit number (8 and 53), so they are independent (Doornik 2005's remark on the
// original's shared bits).
#include <array>
#include <cmath>
#include <cstdint>

#include "folio/rng.h"

namespace folio {

class ExponentialZiggurat {
  public:
    static constexpr int kLayers = 256;
    static constexpr double kR = 7.69711747013104972;
    static constexpr double kV = 3.949659822581572e-3;

    ExponentialZiggurat() {
        m_x[0] = kV / std::exp(-kR);
        m_x[1] = kR;
        for (int k = 1; k < kLayers - 1; ++k)
            m_x[static_cast<size_t>(k) + 1] =
                -std::log(std::exp(-m_x[static_cast<size_t>(k)]) + kV / m_x[static_cast<size_t>(k)]);
        m_x[kLayers] = 0;
        for (size_t k = 0; k <= kLayers; ++k)
            m_f[k] = std::exp(-m_x[k]);
        for (size_t k = 0; k < kLayers; ++k)
            m_core[k] = m_x[k + 1] / m_x[k];
    }

    /// The layer edges x_0 .. x_256 (x_0 the base's pseudo-width), for tests.
    double edge(int k) const { return m_x[static_cast<size_t>(k)]; }

    /// One Exp(1) deviate, finite and >= 0.
    double operator()(Rng& rng) const {
        for (;;) {
            const uint64_t bits = (static_cast<uint64_t>(rng.next_u32()) << 32) | rng.next_u32();
            const size_t k = static_cast<size_t>(bits & 0xFF);
            const double u = static_cast<double>(bits >> 11) * 0x1p-53;  // bits 11..63
            if (u < m_core[k]) return u * m_x[k];
            if (k == 0) return kR - std::log(1 - rng.uniform());  // 1 - u in (0, 1]
            const double x = u * m_x[k];
            const double y = m_f[k] + rng.uniform() * (m_f[k + 1] - m_f[k]);
            if (y < std::exp(-x)) return x;
        }
    }

  private:
    std::array<double, kLayers + 1> m_x{}, m_f{};
    std::array<double, kLayers> m_core{};  // x_{k+1} / x_k: the share of layer k under the curve
};

/// The shared tables (built once, on first use).
inline const ExponentialZiggurat& exponential_ziggurat() {
    static const ExponentialZiggurat z;
    return z;
}

}  // namespace folio
