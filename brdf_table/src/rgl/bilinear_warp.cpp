#include "folio/rgl/bilinear_warp.h"

#include <algorithm>
#include <cmath>

#include "folio/error.h"

namespace folio {
namespace {

/// z in [0, 1] solving a z^2 + b z = r, b >= 0 (see the header).
double solve_cell(double a, double b, double r) {
    const double disc = std::max(0.0, b * b + 4 * a * r);
    const double den = b + std::sqrt(disc);
    return den > 0 ? std::clamp(2 * r / den, 0.0, 1.0) : 0.0;
}

/// The largest i in [0, n - 2] with value(i) <= target (0 when none is).
template <typename F> int find_cell(int n, double target, const F& value) {
    int lo = 0, hi = n - 2;
    while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (value(mid) <= target)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

}  // namespace

BilinearWarp::BilinearWarp(int nx, int ny, const std::vector<float>& data,
                           std::vector<std::vector<double>> params, bool normalize, bool build_cdf)
    : m_nx(nx), m_ny(ny), m_params(std::move(params)) {
    if (nx < 2 || ny < 2) throw Error("bilinear warp: a grid needs at least 2 x 2 nodes");
    if (m_params.size() > kMaxParams) throw Error("bilinear warp: at most 3 parameters");
    if (build_cdf && !normalize) throw Error("bilinear warp: sampling needs a normalised density");
    size_t slices = 1;
    for (const std::vector<double>& p : m_params) {
        if (p.empty()) throw Error("bilinear warp: a parameter without nodes");
        for (size_t k = 1; k < p.size(); ++k)
            if (!(p[k] > p[k - 1])) throw Error("bilinear warp: a parameter's nodes must ascend");
        slices *= p.size();
    }
    const size_t per = static_cast<size_t>(nx) * ny;
    if (data.size() != slices * per)
        throw Error("bilinear warp: " + std::to_string(data.size()) + " values for " +
                    std::to_string(slices) + " grids of " + std::to_string(nx) + " x " + std::to_string(ny));
    m_hx = 1.0 / (nx - 1);
    m_hy = 1.0 / (ny - 1);
    m_data.assign(data.begin(), data.end());
    for (double v : m_data)
        if (!std::isfinite(v) || v < 0) throw Error("bilinear warp: values must be finite and non-negative");
    if (normalize)
        for (size_t s = 0; s < slices; ++s) {
            double* v = &m_data[s * per];
            double integral = 0;
            for (int y = 0; y + 1 < ny; ++y)
                for (int x = 0; x + 1 < nx; ++x)
                    integral += 0.25 * (v[y * nx + x] + v[y * nx + x + 1] + v[(y + 1) * nx + x] +
                                        v[(y + 1) * nx + x + 1]);
            integral *= m_hx * m_hy;
            // A grid with nothing in it samples uniformly rather than dividing by zero.
            for (size_t k = 0; k < per; ++k)
                v[k] = integral > 0 ? v[k] / integral : 1.0;
        }
    if (!build_cdf) return;
    m_conditional.resize(m_data.size());
    m_marginal.resize(slices * ny);
    for (size_t s = 0; s < slices; ++s) {
        const double* v = &m_data[s * per];
        double* c = &m_conditional[s * per];
        double* m = &m_marginal[s * ny];
        for (int y = 0; y < ny; ++y) {
            c[y * nx] = 0;
            for (int x = 0; x + 1 < nx; ++x)
                c[y * nx + x + 1] = c[y * nx + x] + m_hx * 0.5 * (v[y * nx + x] + v[y * nx + x + 1]);
        }
        m[0] = 0;
        for (int y = 0; y + 1 < ny; ++y)
            m[y + 1] = m[y] + m_hy * 0.5 * (c[y * nx + nx - 1] + c[(y + 1) * nx + nx - 1]);
    }
}

BilinearWarp::Blend BilinearWarp::blend(const double* params) const {
    Blend b;
    b.count = 1;
    b.slice[0] = 0;
    b.weight[0] = 1;
    for (const std::vector<double>& p : m_params) {
        const double q = params ? *params++ : p.front();
        size_t k = 0;
        double w1 = 0;
        if (p.size() > 1) {
            k = static_cast<size_t>(find_cell(static_cast<int>(p.size()), q, [&](int i) { return p[i]; }));
            w1 = std::isfinite(q) ? std::clamp((q - p[k]) / (p[k + 1] - p[k]), 0.0, 1.0) : 0.0;
        }
        // Every slice so far splits into its neighbours along this parameter.
        const int n = b.count;
        for (int c = 0; c < n; ++c) {
            const size_t base = b.slice[c] * p.size();
            const double w = b.weight[c];
            b.slice[c] = base + k;
            b.weight[c] = w * (1 - w1);
            if (w1 > 0) {
                b.slice[b.count] = base + k + 1;
                b.weight[b.count] = w * w1;
                ++b.count;
            }
        }
    }
    return b;
}

double BilinearWarp::at(const std::vector<double>& a, size_t per_slice, size_t index, const Blend& b) const {
    double v = 0;
    for (int c = 0; c < b.count; ++c)
        v += b.weight[c] * a[b.slice[c] * per_slice + index];
    return v;
}

double BilinearWarp::eval(double x, double y, const double* params) const {
    const Blend b = blend(params);
    const size_t per = static_cast<size_t>(m_nx) * m_ny;
    x = std::clamp(x, 0.0, 1.0) / m_hx;
    y = std::clamp(y, 0.0, 1.0) / m_hy;
    const int i = std::min(static_cast<int>(x), m_nx - 2), j = std::min(static_cast<int>(y), m_ny - 2);
    const double s = x - i, t = y - j;
    const size_t k = static_cast<size_t>(j) * m_nx + i;
    const double v00 = at(m_data, per, k, b), v10 = at(m_data, per, k + 1, b),
                 v01 = at(m_data, per, k + m_nx, b), v11 = at(m_data, per, k + m_nx + 1, b);
    return (1 - t) * ((1 - s) * v00 + s * v10) + t * ((1 - s) * v01 + s * v11);
}

WarpPoint BilinearWarp::sample(double ux, double uy, const double* params) const {
    if (m_marginal.empty()) throw Error("bilinear warp: sample() on a grid built without CDFs");
    const Blend b = blend(params);
    const size_t per = static_cast<size_t>(m_nx) * m_ny;
    const int nx = m_nx;
    ux = std::clamp(ux, 0.0, 1.0);
    uy = std::clamp(uy, 0.0, 1.0);
    auto row_integral = [&](int y) {
        return at(m_conditional, per, static_cast<size_t>(y) * nx + nx - 1, b);
    };
    const int j = find_cell(m_ny, uy, [&](int y) { return at(m_marginal, m_ny, y, b); });
    const double r0 = row_integral(j), r1 = row_integral(j + 1);
    const double t = solve_cell(m_hy * 0.5 * (r1 - r0), m_hy * r0, uy - at(m_marginal, m_ny, j, b));
    const double rt = (1 - t) * r0 + t * r1;
    const size_t row0 = static_cast<size_t>(j) * nx, row1 = row0 + nx;
    auto cdf = [&](int x) {
        return (1 - t) * at(m_conditional, per, row0 + x, b) + t * at(m_conditional, per, row1 + x, b);
    };
    const double target = ux * rt;
    const int i = find_cell(nx, target, cdf);
    const double c0 = (1 - t) * at(m_data, per, row0 + i, b) + t * at(m_data, per, row1 + i, b);
    const double c1 = (1 - t) * at(m_data, per, row0 + i + 1, b) + t * at(m_data, per, row1 + i + 1, b);
    const double s = solve_cell(m_hx * 0.5 * (c1 - c0), m_hx * c0, target - cdf(i));
    return {(i + s) * m_hx, (j + t) * m_hy, (1 - s) * c0 + s * c1};
}

WarpPoint BilinearWarp::invert(double x, double y, const double* params) const {
    if (m_marginal.empty()) throw Error("bilinear warp: invert() on a grid built without CDFs");
    const Blend b = blend(params);
    const size_t per = static_cast<size_t>(m_nx) * m_ny;
    const int nx = m_nx;
    x = std::clamp(x, 0.0, 1.0) / m_hx;
    y = std::clamp(y, 0.0, 1.0) / m_hy;
    const int i = std::min(static_cast<int>(x), m_nx - 2), j = std::min(static_cast<int>(y), m_ny - 2);
    const double s = x - i, t = y - j;
    const size_t row0 = static_cast<size_t>(j) * nx, row1 = row0 + nx;
    const double c0 = (1 - t) * at(m_data, per, row0 + i, b) + t * at(m_data, per, row1 + i, b);
    const double c1 = (1 - t) * at(m_data, per, row0 + i + 1, b) + t * at(m_data, per, row1 + i + 1, b);
    const double r0 = at(m_conditional, per, row0 + nx - 1, b), r1 = at(m_conditional, per, row1 + nx - 1, b);
    const double rt = (1 - t) * r0 + t * r1;
    const double cdf_i =
        (1 - t) * at(m_conditional, per, row0 + i, b) + t * at(m_conditional, per, row1 + i, b);
    const double ux = rt > 0 ? (cdf_i + m_hx * (c0 * s + 0.5 * (c1 - c0) * s * s)) / rt : x * m_hx;
    const double uy = at(m_marginal, m_ny, j, b) + m_hy * (r0 * t + 0.5 * (r1 - r0) * t * t);
    return {std::clamp(ux, 0.0, 1.0), std::clamp(uy, 0.0, 1.0), (1 - s) * c0 + s * c1};
}

}  // namespace folio
