#pragma once
// Gauss-Legendre quadrature on [0, 1], shared by the radiative-transfer oracles.
#include <vector>

namespace folio::theory {

struct Quadrature {
    std::vector<double> x, w;  ///< nodes in (0, 1) and their weights (summing to 1)
};

/// n Gauss-Legendre nodes and weights on [0, 1], by Newton's method on P_n from the usual
/// cosine estimates; exact for polynomials of degree 2n - 1.
Quadrature gauss_legendre_unit(int n);

}  // namespace folio::theory
