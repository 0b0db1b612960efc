#pragma once
// PCG32 (O'Neill 2014, pcg-random.org, "XSH RR" output) with independent streams: every chunk
// of rays gets its own stream, so estimates do not depend on how chunks are spread over threads.
#include <cmath>
#include <cstdint>

namespace folio {

/// SplitMix64 (Steele et al. 2014): scrambles seeds and stream ids.
constexpr uint64_t splitmix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

class Rng {
  public:
    explicit Rng(uint64_t seed, uint64_t stream = 0) {
        m_inc = (splitmix64(stream) << 1u) | 1u;
        m_state = 0;
        next_u32();
        m_state += splitmix64(seed);
        next_u32();
    }

    uint32_t next_u32() {
        const uint64_t old = m_state;
        m_state = old * 6364136223846793005ull + m_inc;
        const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

    /// Uniform double in [0, 1) with 53 random bits.
    double uniform() {
        const uint64_t hi = next_u32(), lo = next_u32();
        return static_cast<double>(((hi << 21) ^ lo) & ((1ull << 53) - 1)) * 0x1p-53;
    }

    /// Uniform double in [0, 1) with 32 random bits, from one step: for a value that only sets an
    /// angle or a cosine (resolution 2^-32, far below any tally's), never for a tail such as an
    /// exponential's -log(1 - u), which 32 bits would cut at 22 mean free paths.
    double uniform32() { return static_cast<double>(next_u32()) * 0x1p-32; }

    /// Standard normal deviate (Box-Muller).
    double normal() {
        const double u1 = 1.0 - uniform();  // (0, 1]
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }

  private:
    uint64_t m_state = 0, m_inc = 1;
};

}  // namespace folio
