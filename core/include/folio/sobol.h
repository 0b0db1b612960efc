#pragma once
// Owen-scrambled Sobol' points: randomised quasi-Monte Carlo for the first decisions of a path.
//
// Sobol' (1967): the i-th point's coordinate in dimension d is the XOR of the direction numbers
// v_{d,k} of the bits k set in i,  x_d(i) = XOR_{k: bit k of i} v_{d,k+1}  (32-bit fractions).
// Dimension 0 has v_k = 2^(32-k) (van der Corput); the others come from a primitive polynomial of
// degree s with coefficient bits a and initial numbers m_1..m_s (Joe & Kuo 2008, "Constructing
// Sobol sequences with better two-dimensional projections", SIAM J. Sci. Comput. 30; the table
// new-joe-kuo-6.21201, dimensions 2-8):
//   v_k = m_k 2^(32-k)  (k <= s),
//   v_k = v_{k-s} ^ (v_{k-s} >> s) ^ XOR_{j=1}^{s-1} a_j v_{k-j}   (k > s).
// The first 2^m points of dimensions 0 and 1 form a (0, m, 2)-net: every dyadic box of area 2^-m
// holds exactly one point.
//
// Owen (1995) scrambling permutes, for every bit, the two halves of each dyadic interval at
// random given the bits above it; each scrambled point is then uniform on [0, 1)^D (so every
// estimate stays unbiased) while the net's stratification is kept. Implemented as Burley's
// (2020, "Practical hash-based Owen scrambling", JCGT 9(4)) hash of the bit-reversed value: a
// Laine-Karras style permutation in which each bit depends only on the bits below it, which in
// reversed order are the bits above it in the fraction -- a nested uniform scramble.
#include <array>
#include <cstdint>

#include "folio/rng.h"

namespace folio {

class OwenSobol {
  public:
    static constexpr int kDimensions = 8;

    /// A randomisation: seed selects the scramble of every dimension.
    explicit OwenSobol(uint64_t seed) {
        for (int d = 0; d < kDimensions; ++d)
            m_scramble[static_cast<size_t>(d)] =
                static_cast<uint32_t>(splitmix64(seed ^ (0x50B01ull + d)) >> 32);
    }

    /// Coordinate d (0 <= d < kDimensions) of point i, in [0, 1).
    double at(uint32_t i, int d) const {
        const uint32_t x = nested_uniform_scramble(sobol(i, d), m_scramble[static_cast<size_t>(d)]);
        return static_cast<double>(x) * 0x1p-32;
    }

    /// The unscrambled Sobol' coordinate as a 32-bit fraction.
    static uint32_t sobol(uint32_t i, int d) {
        const auto& v = directions()[static_cast<size_t>(d)];
        uint32_t x = 0;
        for (int k = 0; i != 0; i >>= 1, ++k)
            if (i & 1u) x ^= v[static_cast<size_t>(k)];
        return x;
    }

    /// Owen scrambling of a 32-bit fraction under `seed` (Burley 2020).
    static uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
        x = reverse_bits(x);
        x += seed;
        x ^= x * 0x6c50b47cu;
        x ^= x * 0xb82f1e52u;
        x ^= x * 0xc7afe638u;
        x ^= x * 0x8d22f6e6u;
        return reverse_bits(x);
    }

  private:
    using Directions = std::array<std::array<uint32_t, 32>, kDimensions>;

    static uint32_t reverse_bits(uint32_t x) {
        x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
        x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
        x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
        x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
        return (x >> 16) | (x << 16);
    }

    static const Directions& directions() {
        static const Directions v = [] {
            // Joe & Kuo: degree s, coefficient bits a, initial m_1..m_s (dimension 0 is special).
            struct Poly {
                int s;
                uint32_t a;
                std::array<uint32_t, 5> m;
            };
            constexpr std::array<Poly, kDimensions - 1> polys{{{1, 0, {1}},
                                                               {2, 1, {1, 3}},
                                                               {3, 1, {1, 3, 1}},
                                                               {3, 2, {1, 1, 1}},
                                                               {4, 1, {1, 1, 3, 3}},
                                                               {4, 4, {1, 3, 5, 13}},
                                                               {5, 2, {1, 1, 5, 5, 17}}}};
            Directions out{};
            for (int k = 0; k < 32; ++k)
                out[0][static_cast<size_t>(k)] = 1u << (31 - k);
            for (int d = 1; d < kDimensions; ++d) {
                const Poly& p = polys[static_cast<size_t>(d - 1)];
                auto& vd = out[static_cast<size_t>(d)];
                for (int k = 0; k < 32; ++k) {
                    if (k < p.s) {
                        vd[static_cast<size_t>(k)] = p.m[static_cast<size_t>(k)] << (31 - k);
                        continue;
                    }
                    uint32_t x = vd[static_cast<size_t>(k - p.s)];
                    x ^= x >> p.s;
                    for (int j = 1; j < p.s; ++j)
                        if ((p.a >> (p.s - 1 - j)) & 1u) x ^= vd[static_cast<size_t>(k - j)];
                    vd[static_cast<size_t>(k)] = x;
                }
            }
            return out;
        }();
        return v;
    }

    std::array<uint32_t, kDimensions> m_scramble{};
};

}  // namespace folio
