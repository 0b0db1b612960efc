#pragma once
// Compact storage of non-negative values (BRDF in 1/sr, standard errors) in 16 bits on a
// logarithmic scale:  code 0 is zero; otherwise  v = 2^((code - 32768) / 1024).
// Between 2^-32 (2.3e-10) and 2^32 the relative quantisation error is at most
// (2^(1/2048) - 1) = 3.4e-4, far below any Monte Carlo error a table stores; values below
// 2^-32 are stored as 0 (absolute error < 2.3e-10), values above 2^32 are refused by the writer.
#include <cmath>
#include <cstdint>

namespace folio {

struct LogQuantizer {
    static constexpr double kStepsPerOctave = 1024.0;
    static constexpr int kZeroCode = 0;
    static constexpr double kMinValue = 0x1p-32;
    static constexpr double kMaxValue = 0x1p32;
    /// Largest relative error of a stored value in [kMinValue, kMaxValue].
    static double max_relative_error() { return std::exp2(0.5 / kStepsPerOctave) - 1.0; }

    static uint16_t encode(double v) {
        if (!(v >= kMinValue)) return kZeroCode;  // also NaN -> 0; the writer rejects NaN first
        const double code = std::round(std::log2(std::fmin(v, kMaxValue)) * kStepsPerOctave) + 32768.0;
        return static_cast<uint16_t>(std::fmin(std::fmax(code, 1.0), 65535.0));
    }
    static double decode(uint16_t code) {
        if (code == kZeroCode) return 0.0;
        return std::exp2((static_cast<double>(code) - 32768.0) / kStepsPerOctave);
    }
};

}  // namespace folio
