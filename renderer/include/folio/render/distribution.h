#pragma once
// Piecewise-constant distributions for importance sampling (pbrt-v3 13.3 and 13.6.7): a 1-D
// one over [0, 1) by inverting its CDF, and a 2-D one as a marginal over rows times a
// conditional per row.
#include <vector>

namespace folio::render {

class Distribution1D {
  public:
    Distribution1D() = default;
    /// Non-negative weights (negative or non-finite ones count as 0); all zero gives uniform.
    explicit Distribution1D(const std::vector<double>& weights);
    /// x in [0, 1) with density pdf(x); `index` is the bin.
    double sample(double u, double& pdf, int& index) const;
    /// The discrete choice alone: bin with probability weight / total.
    int sample_discrete(double u, double& probability) const;
    double pdf(double x) const;           ///< continuous density on [0, 1)
    double probability(int index) const;  ///< discrete probability of a bin
    double total() const { return m_total; }
    int size() const { return static_cast<int>(m_weights.size()); }

  private:
    double probability_of(int index) const;
    std::vector<double> m_weights, m_cdf;
    double m_total = 0;
};

class Distribution2D {
  public:
    Distribution2D() = default;
    /// weights row-major, `width` per row, `height` rows.
    Distribution2D(const std::vector<double>& weights, int width, int height);
    /// (x, y) in [0, 1)^2 with density pdf(x, y) with respect to dx dy.
    void sample(double u1, double u2, double& x, double& y, double& pdf) const;
    double pdf(double x, double y) const;

  private:
    std::vector<Distribution1D> m_rows;
    Distribution1D m_marginal;
};

}  // namespace folio::render
