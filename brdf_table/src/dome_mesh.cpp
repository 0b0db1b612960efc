#include "folio/dome_mesh.h"

#include <algorithm>
#include <cstring>
#include <map>

namespace folio {
namespace {

double det(const Vec3& a, const Vec3& b, const Vec3& c) {
    return dot(a, cross(b, c));
}

// A vertex's identity: its exact bits. The dome computes every midpoint as normalize(a + b)
// from the same corners on both sides of an edge, so a shared vertex has the same bits in
// every leaf that has it.
using Key = std::array<uint64_t, 3>;
Key key_of(const Vec3& v) {
    Key k;
    std::memcpy(&k[0], &v.x, 8);
    std::memcpy(&k[1], &v.y, 8);
    std::memcpy(&k[2], &v.z, 8);
    return k;
}

}  // namespace

std::array<double, 3> spherical_barycentric(const Vec3& w, const std::array<Vec3, 3>& v) {
    const double d = det(v[0], v[1], v[2]);
    return {det(w, v[1], v[2]) / d, det(v[0], w, v[2]) / d, det(v[0], v[1], w) / d};
}

DomeMesh::DomeMesh(const GeodesicDome& dome) {
    std::map<Key, int32_t> id;
    const auto vertex_id = [&](const Vec3& v) {
        const auto [it, inserted] = id.emplace(key_of(v), static_cast<int32_t>(m_vertices.size()));
        if (inserted) m_vertices.push_back(v);
        return it->second;
    };
    m_corners.resize(static_cast<size_t>(dome.leaf_count()));
    for (int32_t l = 0; l < dome.leaf_count(); ++l)
        for (size_t c = 0; c < 3; ++c)
            m_corners[static_cast<size_t>(l)][c] = vertex_id(dome.leaf(l).v[c]);
    m_leaves_at.resize(m_vertices.size());
    for (int32_t l = 0; l < dome.leaf_count(); ++l)
        for (int32_t v : m_corners[static_cast<size_t>(l)])
            m_leaves_at[static_cast<size_t>(v)].push_back(l);

    // A leaf edge whose arc midpoint is a vertex (made by finer leaves across it) hangs that
    // vertex; so may the midpoints of its halves, recursively.
    m_is_hanging.assign(m_vertices.size(), false);
    const auto find = [&](const Vec3& v) {
        const auto it = id.find(key_of(v));
        return it == id.end() ? -1 : it->second;
    };
    const auto resolve = [&](auto&& self, int32_t a, int32_t b) -> void {
        const int32_t m =
            find(normalize(m_vertices[static_cast<size_t>(a)] + m_vertices[static_cast<size_t>(b)]));
        if (m < 0) return;
        if (!m_is_hanging[static_cast<size_t>(m)]) {
            m_is_hanging[static_cast<size_t>(m)] = true;
            m_hanging.push_back({m, a, b});
        }
        self(self, a, m);
        self(self, m, b);
    };
    for (const auto& c : m_corners)
        for (size_t e = 0; e < 3; ++e)
            resolve(resolve, c[e], c[(e + 1) % 3]);
    // Coarse edges first: a hanging vertex's ends are made on longer arcs than its own edge.
    std::sort(m_hanging.begin(), m_hanging.end(), [&](const Hanging& x, const Hanging& y) {
        const auto arc = [&](const Hanging& h) {
            return length(m_vertices[static_cast<size_t>(h.a)] - m_vertices[static_cast<size_t>(h.b)]);
        };
        return arc(x) > arc(y);
    });
}

void DomeMesh::constrain_hanging(std::vector<double>& values, size_t stride) const {
    for (const Hanging& h : m_hanging) {
        const double scale =
            1.0 / length(m_vertices[static_cast<size_t>(h.a)] + m_vertices[static_cast<size_t>(h.b)]);
        const size_t m = static_cast<size_t>(h.vertex) * stride, a = static_cast<size_t>(h.a) * stride,
                     b = static_cast<size_t>(h.b) * stride;
        for (size_t s = 0; s < stride; ++s)
            values[m + s] = (values[a + s] + values[b + s]) * scale;
    }
}

}  // namespace folio
