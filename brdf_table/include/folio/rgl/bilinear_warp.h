#pragma once
// A density on the unit square that interpolates a grid bilinearly, and the warp that samples
// it by inversion -- the interpolant and warp every field of an RGL measured-BSDF file is read
// through (Dupuy & Jakob 2018, section 5; the "Marginal2D" of the format's readers), written
// here from that description.
//
// The grid has nx x ny nodes at x = i / (nx - 1), y = j / (ny - 1) (x the fastest index), and
// optionally belongs to a family over up to three parameters: the data are then P0 x .. x Pk
// grids, and a query between the parameters' nodes blends the grids of the neighbouring nodes
// linearly (clamped at the ends; a parameter with one node is ignored).
//
// Warp (inversion method, marginal in y then conditional in x). With v the normalised node
// values (the bilinear interpolant integrates to 1), h = 1 / (n - 1), the conditional CDF along
// row j C_j(i) = sum_{i' < i} h_x (v_{j,i'} + v_{j,i'+1}) / 2, the row integral R_j = C_j(nx - 1)
// and the marginal M(j) = sum_{j' < j} h_y (R_j' + R_j'+1) / 2:
//   y: find the cell j with M(j) <= u_y < M(j + 1); inside it the marginal density is linear,
//      R_j (1 - t) + R_j+1 t, so t solves h_y (R_j t + (R_j+1 - R_j) t^2 / 2) = u_y - M(j);
//   x: the row at y = (j + t) h_y is the linear blend of rows j and j + 1, its CDF
//      (1 - t) C_j + t C_j+1 and its integral R_t; find the cell i with CDF(i) <= u_x R_t, and s
//      from the same quadratic with the cell's end values c0, c1 (the blend of the two rows);
//   the point is ((i + s) h_x, (j + t) h_y), its density the bilinear value (1 - s) c0 + s c1.
// The quadratic a z^2 + b z = r (b >= 0) is solved as z = 2 r / (b + sqrt(b^2 + 4 a r)): no
// cancellation, and it holds as a -> 0 and b -> 0. invert() is the exact inverse of sample().
#include <array>
#include <cstddef>
#include <vector>

namespace folio {

struct WarpPoint {
    double x = 0, y = 0;
    double pdf = 0;  ///< density on the unit square (1 = uniform)
};

class BilinearWarp {
  public:
    static constexpr int kMaxParams = 3;
    BilinearWarp() = default;
    /// data: the grids row-major, parameters slowest (the first parameter slowest of all), then y,
    /// then x; params: each parameter's node values, ascending. normalize: scale each grid so its
    /// interpolant integrates to 1 (sample() and invert() need it and the CDFs: build_cdf).
    BilinearWarp(int nx, int ny, const std::vector<float>& data, std::vector<std::vector<double>> params,
                 bool normalize, bool build_cdf);

    /// The interpolated (normalised, when asked) value at (x, y) in [0, 1]^2.
    double eval(double x, double y, const double* params = nullptr) const;
    /// The point of the unit-square sample (ux, uy) and its density.
    WarpPoint sample(double ux, double uy, const double* params = nullptr) const;
    /// The sample whose warp is the point (x, y), and the point's density.
    WarpPoint invert(double x, double y, const double* params = nullptr) const;

    int nx() const { return m_nx; }
    int ny() const { return m_ny; }

  private:
    /// The grids a query blends: up to 2^3 slices and their weights.
    struct Blend {
        std::array<size_t, 8> slice{};
        std::array<double, 8> weight{};
        int count = 0;
    };
    Blend blend(const double* params) const;
    double at(const std::vector<double>& a, size_t per_slice, size_t index, const Blend& b) const;

    int m_nx = 0, m_ny = 0;
    double m_hx = 1, m_hy = 1;
    std::vector<std::vector<double>> m_params;
    std::vector<double> m_data;         // [slice][y][x]
    std::vector<double> m_conditional;  // [slice][y][x]: C_y(x)
    std::vector<double> m_marginal;     // [slice][y]: M(y)
};

}  // namespace folio
