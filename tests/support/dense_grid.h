#pragma once
// What a dense (theta_i, phi_i, theta_o, phi_o) grid holding a table's data takes: the same
// incidences, an exit grid as fine as the table's finest facet everywhere, and the same 16-bit
// value and 16-bit error per wavelength (4 bytes per cell and wavelength).
#include <cmath>

#include "folio/gbrdf_format.h"

namespace folio::test {

/// Edge of a facet at the table's finest depth (deg): the icosahedron's edge (63.43 deg) halved
/// per level.
inline double finest_facet_deg(const TableData& d) {
    return 63.4349 / std::pow(2.0, d.reflection.dome.max_leaf_depth());
}

inline double dense_grid_bytes(const TableData& d) {
    const double step_deg = finest_facet_deg(d);
    const double cells = std::ceil(90.0 / step_deg) * std::ceil(360.0 / step_deg);
    return static_cast<double>(d.incidences.size()) * cells * 4.0 * static_cast<double>(d.wavelength_count());
}

}  // namespace folio::test
