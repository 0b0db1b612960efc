#pragma once
// Scallan-Borch cell-wall layers: `count` walls of thickness t with gaps g of air between
// consecutive walls, none below the first or above the last. Shared by `layers` and `formation`.
#include <cstdint>

namespace folio {

struct LayerStackSpec {
    int32_t material = 0;  ///< medium index of the wall
    double thickness_um = 5;
    double gap_um = 5;
    /// Bottom of wall k (0-based) above a base.
    double bottom(double z_base, int64_t k) const {
        return z_base + static_cast<double>(k) * (thickness_um + gap_um);
    }
    double top(double z_base, int64_t k) const { return bottom(z_base, k) + thickness_um; }
    /// Height of a stack of n walls.
    double height(int64_t n) const {
        return n <= 0 ? 0.0 : static_cast<double>(n) * thickness_um + static_cast<double>(n - 1) * gap_um;
    }
};

}  // namespace folio
