#pragma once
// Constant-time location of a direction in a geodesic dome's leaves, for lookups that locate
// many directions in one fixed dome (the table's reconstruction, eight times per f).
//
// GeodesicDome::locate compares w with the 20 root centres and then descends one level per
// split (up to three plane tests each). Here the sphere is cut into an octahedral grid
// (Praun & Hoppe 2003, "Spherical parametrization and remeshing": w / |w|_1, the lower half
// folded over the diagonals), and each cell remembers the deepest node that holds the cell's
// corners and centre. A lookup descends from that node and accepts the leaf only when w lies
// strictly inside all three of its edge planes; otherwise (w outside the start node, a cell's
// curved edge bulging out of it, or w on an edge) it falls back to the root. The answer is
// therefore the dome's own for every direction strictly inside a leaf.
#include <cstdint>
#include <vector>

#include "folio/geodesic_dome.h"

namespace folio {

class DomeLocator {
  public:
    DomeLocator() = default;
    /// Indexes a copy of `dome` (the locator stays valid when the dome moves; it answers for the
    /// dome as it was).
    explicit DomeLocator(const GeodesicDome& dome, int cells_per_side = 128);

    /// Index of the leaf containing the unit direction w (as GeodesicDome::locate).
    int32_t locate(const Vec3& w) const;
    /// The same, trying leaf `hint` first.
    int32_t locate(const Vec3& w, int32_t hint) const;
    /// Whether w lies strictly inside leaf `leaf`'s three edge planes.
    bool inside(int32_t leaf, const Vec3& w) const;

  private:
    int cell(const Vec3& w) const;

    GeodesicDome m_dome{0};
    int m_side = 0;
    std::vector<int32_t> m_start;  // per cell: the node to descend from
    std::vector<Vec3> m_edge;      // per leaf: cross(v_i, v_i+1), three in a row
};

}  // namespace folio
