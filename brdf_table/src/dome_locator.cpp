#include "folio/dome_locator.h"

#include <algorithm>
#include <cmath>

namespace folio {

namespace {

/// The octahedral map of a unit vector onto [-1, 1]^2.
void octahedral(const Vec3& w, double& x, double& y) {
    const double n = std::fabs(w.x) + std::fabs(w.y) + std::fabs(w.z);
    x = w.x / n;
    y = w.y / n;
    if (w.z < 0) {
        const double fx = (1 - std::fabs(y)) * (x >= 0 ? 1 : -1);
        const double fy = (1 - std::fabs(x)) * (y >= 0 ? 1 : -1);
        x = fx;
        y = fy;
    }
}

/// Its inverse.
Vec3 from_octahedral(double x, double y) {
    Vec3 w{x, y, 1 - std::fabs(x) - std::fabs(y)};
    if (w.z < 0) {
        w.x = (1 - std::fabs(y)) * (x >= 0 ? 1 : -1);
        w.y = (1 - std::fabs(x)) * (y >= 0 ? 1 : -1);
    }
    return normalize(w);
}

}  // namespace

DomeLocator::DomeLocator(const GeodesicDome& dome, int cells_per_side)
    : m_dome(dome), m_side(std::max(1, cells_per_side)) {
    const auto& nodes = dome.nodes();
    std::vector<int32_t> parent(nodes.size(), -1);
    for (size_t n = 0; n < nodes.size(); ++n)
        for (int32_t c : nodes[n].children)
            if (c >= 0) parent[static_cast<size_t>(c)] = static_cast<int32_t>(n);
    const auto path = [&](const Vec3& w) {  // root .. leaf node of w
        std::vector<int32_t> p;
        for (int32_t n = dome.leaves()[static_cast<size_t>(dome.locate(w))]; n >= 0;
             n = parent[static_cast<size_t>(n)])
            p.push_back(n);
        std::reverse(p.begin(), p.end());
        return p;
    };
    m_start.assign(static_cast<size_t>(m_side) * static_cast<size_t>(m_side), -1);
    const double h = 2.0 / m_side;
    for (int j = 0; j < m_side; ++j)
        for (int i = 0; i < m_side; ++i) {
            const double x0 = -1 + i * h, y0 = -1 + j * h;
            const double xs[5] = {x0, x0 + h, x0, x0 + h, x0 + 0.5 * h};
            const double ys[5] = {y0, y0, y0 + h, y0 + h, y0 + 0.5 * h};
            std::vector<int32_t> common = path(from_octahedral(xs[4], ys[4]));
            for (int c = 0; c < 4 && !common.empty(); ++c) {
                const std::vector<int32_t> p = path(from_octahedral(xs[c], ys[c]));
                size_t k = 0;
                while (k < common.size() && k < p.size() && common[k] == p[k])
                    ++k;
                common.resize(k);
            }
            m_start[static_cast<size_t>(j * m_side + i)] = common.empty() ? -1 : common.back();
        }
    m_edge.resize(3 * static_cast<size_t>(dome.leaf_count()));
    for (int32_t l = 0; l < dome.leaf_count(); ++l) {
        const auto& v = dome.leaf(l).v;
        for (size_t e = 0; e < 3; ++e)
            m_edge[3 * static_cast<size_t>(l) + e] = cross(v[e], v[(e + 1) % 3]);
    }
}

int DomeLocator::cell(const Vec3& w) const {
    double x = 0, y = 0;
    octahedral(w, x, y);
    const int i = std::clamp(static_cast<int>((x + 1) * 0.5 * m_side), 0, m_side - 1);
    const int j = std::clamp(static_cast<int>((y + 1) * 0.5 * m_side), 0, m_side - 1);
    return j * m_side + i;
}

bool DomeLocator::inside(int32_t leaf, const Vec3& w) const {
    const Vec3* e = &m_edge[3 * static_cast<size_t>(leaf)];
    return dot(e[0], w) > 0 && dot(e[1], w) > 0 && dot(e[2], w) > 0;
}

int32_t DomeLocator::locate(const Vec3& w) const {
    if (m_start.empty()) return m_dome.locate(w);
    const int32_t start = m_start[static_cast<size_t>(cell(w))];
    if (start >= 0) {
        const int32_t leaf = m_dome.descend(start, w);
        if (inside(leaf, w)) return leaf;
    }
    return m_dome.locate(w);
}

int32_t DomeLocator::locate(const Vec3& w, int32_t hint) const {
    if (hint >= 0 && hint < m_dome.leaf_count() && inside(hint, w)) return hint;
    return locate(w);
}

}  // namespace folio
