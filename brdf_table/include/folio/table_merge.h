#pragma once
// Merging two tables of the same model simulated with different seeds, so long runs can be
// split: values weighted by ray counts on the union of the two subdivision trees,
//   f = (N_a f_a + N_b f_b) / (N_a + N_b),  sigma = sqrt(N_a^2 s_a^2 + N_b^2 s_b^2) / (N_a + N_b),
// per incidence and wavelength (a leaf of one tree that the other splits lends its value, a
// facet average, to each child).
#include "folio/gbrdf_format.h"

namespace folio {

/// Throws folio::Error when the tables are not of the same model (wavelengths, incidences,
/// polarisation, isotropy, transmission).
TableData merge_tables(const TableData& a, const TableData& b);

}  // namespace folio
