#include "folio/render/distribution.h"

#include <algorithm>
#include <cmath>

namespace folio::render {

Distribution1D::Distribution1D(const std::vector<double>& weights)
    : m_weights(weights), m_cdf(weights.size() + 1, 0.0) {
    for (double& w : m_weights)
        if (!(w > 0) || !std::isfinite(w)) w = 0;
    for (size_t i = 0; i < m_weights.size(); ++i)
        m_cdf[i + 1] = m_cdf[i] + m_weights[i];
    m_total = m_cdf.back();
    if (!(m_total > 0)) {  // nothing to prefer: uniform
        std::fill(m_weights.begin(), m_weights.end(), 1.0);
        for (size_t i = 0; i < m_weights.size(); ++i)
            m_cdf[i + 1] = static_cast<double>(i + 1);
        m_total = 0;
    }
    const double last = m_cdf.back();
    for (double& c : m_cdf)
        c /= last > 0 ? last : 1.0;
}

int Distribution1D::sample_discrete(double u, double& probability) const {
    const int n = size();
    if (n == 0) {
        probability = 0;
        return -1;
    }
    int i = static_cast<int>(std::upper_bound(m_cdf.begin(), m_cdf.end(), u) - m_cdf.begin()) - 1;
    i = std::clamp(i, 0, n - 1);
    while (i < n - 1 && !(m_cdf[static_cast<size_t>(i) + 1] > m_cdf[static_cast<size_t>(i)]))
        ++i;  // skip empty bins
    probability = probability_of(i);
    return i;
}

double Distribution1D::probability(int i) const {
    return probability_of(i);
}

double Distribution1D::probability_of(int i) const {
    if (i < 0 || i >= size()) return 0;
    return m_cdf[static_cast<size_t>(i) + 1] - m_cdf[static_cast<size_t>(i)];
}

double Distribution1D::sample(double u, double& pdf, int& index) const {
    double p = 0;
    index = sample_discrete(u, p);
    if (index < 0 || !(p > 0)) {
        pdf = 0;
        return 0;
    }
    const double lo = m_cdf[static_cast<size_t>(index)];
    const double t = std::clamp((u - lo) / p, 0.0, std::nextafter(1.0, 0.0));
    pdf = p * size();
    return (index + t) / size();
}

double Distribution1D::pdf(double x) const {
    const int n = size();
    if (n == 0 || !(x >= 0) || !(x < 1)) return 0;
    return probability_of(std::min(n - 1, static_cast<int>(x * n))) * n;
}

Distribution2D::Distribution2D(const std::vector<double>& weights, int width, int height) {
    std::vector<double> row_sums(static_cast<size_t>(height));
    m_rows.reserve(static_cast<size_t>(height));
    for (int y = 0; y < height; ++y) {
        std::vector<double> row(weights.begin() + static_cast<long>(y) * width,
                                weights.begin() + static_cast<long>(y + 1) * width);
        m_rows.emplace_back(row);
        row_sums[static_cast<size_t>(y)] = m_rows.back().total();
    }
    m_marginal = Distribution1D(row_sums);
}

void Distribution2D::sample(double u1, double u2, double& x, double& y, double& pdf) const {
    double py = 0, px = 0;
    int row = 0, col = 0;
    y = m_marginal.sample(u2, py, row);
    x = m_rows[static_cast<size_t>(row)].sample(u1, px, col);
    pdf = px * py;
}

double Distribution2D::pdf(double x, double y) const {
    if (m_rows.empty() || !(y >= 0) || !(y < 1)) return 0;
    const int row = std::min(static_cast<int>(m_rows.size()) - 1,
                             static_cast<int>(y * static_cast<double>(m_rows.size())));
    return m_marginal.pdf(y) * m_rows[static_cast<size_t>(row)].pdf(x);
}

}  // namespace folio::render
