#include "folio/geodesic_dome.h"

#include <algorithm>
#include <cmath>

#include "folio/error.h"

namespace folio {

double spherical_triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const double numerator = std::fabs(dot(a, cross(b, c)));
    const double denominator = 1.0 + dot(a, b) + dot(b, c) + dot(c, a);
    return 2.0 * std::atan2(numerator, denominator);
}

GeodesicDome::GeodesicDome(int depth) {
    // Icosahedron: the 12 vertices (0, +-1, +-g), (+-1, +-g, 0), (+-g, 0, +-1), g the golden ratio.
    const double g = (1.0 + std::sqrt(5.0)) / 2.0;
    const std::array<Vec3, 12> p = {Vec3{-1, g, 0}, Vec3{1, g, 0}, Vec3{-1, -g, 0}, Vec3{1, -g, 0},
                                    Vec3{0, -1, g}, Vec3{0, 1, g}, Vec3{0, -1, -g}, Vec3{0, 1, -g},
                                    Vec3{g, 0, -1}, Vec3{g, 0, 1}, Vec3{-g, 0, -1}, Vec3{-g, 0, 1}};
    static constexpr int kFaces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    // Turn the icosahedron so that the centre of face 0 is the pole (0, 0, 1), and by central
    // symmetry a face centre the south pole too: a specular peak at the pole then lies inside
    // one facet (the middle child at every level) instead of on an edge.
    const Vec3 c = normalize(normalize(p[0]) + normalize(p[11]) + normalize(p[5]));
    const Vec3 z{0, 0, 1};
    const Vec3 axis = normalize(cross(c, z));
    const double cos_a = dot(c, z), sin_a = length(cross(c, z));
    const auto turn = [&](const Vec3& v) {  // Rodrigues: v cos + (k x v) sin + k (k.v)(1 - cos)
        return normalize(v * cos_a + cross(axis, v) * sin_a + axis * (dot(axis, v) * (1 - cos_a)));
    };
    for (const auto& f : kFaces) {
        Node n;
        n.v = {turn(normalize(p[f[0]])), turn(normalize(p[f[1]])), turn(normalize(p[f[2]]))};
        // Orient counter-clockwise seen from outside.
        if (dot(cross(n.v[1] - n.v[0], n.v[2] - n.v[0]), n.v[0]) < 0) std::swap(n.v[1], n.v[2]);
        n.leaf_index = static_cast<int32_t>(m_leaves.size());
        m_root_centres[m_leaves.size()] = normalize(n.v[0] + n.v[1] + n.v[2]);
        m_leaves.push_back(static_cast<int32_t>(m_nodes.size()));
        m_nodes.push_back(n);
    }
    for (int d = 0; d < depth; ++d) {
        const std::vector<int32_t> current = m_leaves;
        for (int32_t node : current)
            split(node);
    }
    renumber_leaves_depth_first();
}

void GeodesicDome::split(int32_t node_index) {
    const Node parent = m_nodes[node_index];
    if (parent.children[0] >= 0) return;
    const Vec3 a = parent.v[0], b = parent.v[1], c = parent.v[2];
    const Vec3 ab = normalize(a + b), bc = normalize(b + c), ca = normalize(c + a);
    m_nodes[node_index].inner = {cross(ab, ca), cross(bc, ab), cross(ca, bc)};
    const std::array<std::array<Vec3, 3>, 4> kids = {
        std::array<Vec3, 3>{a, ab, ca}, std::array<Vec3, 3>{ab, b, bc}, std::array<Vec3, 3>{ca, bc, c},
        std::array<Vec3, 3>{ab, bc, ca}};
    // The parent's leaf slot goes to its first child; the others are appended.
    const int32_t parent_leaf = parent.leaf_index;
    for (int k = 0; k < 4; ++k) {
        Node child;
        child.v = kids[k];
        child.depth = static_cast<uint8_t>(parent.depth + 1);
        const int32_t child_index = static_cast<int32_t>(m_nodes.size());
        if (k == 0) {
            child.leaf_index = parent_leaf;
            m_leaves[parent_leaf] = child_index;
        } else {
            child.leaf_index = static_cast<int32_t>(m_leaves.size());
            m_leaves.push_back(child_index);
        }
        m_nodes.push_back(child);
        m_nodes[node_index].children[k] = child_index;
    }
    m_nodes[node_index].leaf_index = -1;
}

int32_t GeodesicDome::locate(const Vec3& w) const {
    // The spherical faces of a regular icosahedron are the Voronoi cells of their centres, so
    // the root is the face whose centre is nearest; then one plane test per corner child.
    int32_t node = 0;
    double best = -2;
    for (int32_t i = 0; i < 20; ++i) {
        const double d = dot(m_root_centres[i], w);
        if (d > best) {
            best = d;
            node = i;
        }
    }
    return descend(node, w);
}

int32_t GeodesicDome::descend(int32_t node, const Vec3& w) const {
    while (m_nodes[node].children[0] >= 0) {
        const Node& n = m_nodes[node];
        int k = 3;
        if (dot(n.inner[0], w) >= 0)
            k = 0;
        else if (dot(n.inner[1], w) >= 0)
            k = 1;
        else if (dot(n.inner[2], w) >= 0)
            k = 2;
        node = n.children[k];
    }
    return m_nodes[node].leaf_index;
}

int32_t GeodesicDome::locate(const Vec3& w, int32_t hint) const {
    if (hint >= 0 && hint < leaf_count()) {
        const auto& v = leaf(hint).v;
        if (dot(cross(v[0], v[1]), w) > 0 && dot(cross(v[1], v[2]), w) > 0 && dot(cross(v[2], v[0]), w) > 0)
            return hint;
    }
    return locate(w);
}

std::vector<bool> GeodesicDome::split_bits() const {
    std::vector<bool> bits;
    std::vector<int32_t> stack;
    for (int32_t r = 19; r >= 0; --r)
        stack.push_back(r);
    while (!stack.empty()) {
        const int32_t n = stack.back();
        stack.pop_back();
        const bool split = m_nodes[n].children[0] >= 0;
        bits.push_back(split);
        if (split)
            for (int k = 3; k >= 0; --k)
                stack.push_back(m_nodes[n].children[k]);
    }
    return bits;
}

GeodesicDome GeodesicDome::from_split_bits(const std::vector<bool>& bits, int max_depth,
                                           const std::string& where) {
    GeodesicDome dome(0);
    size_t next = 0;
    std::vector<int32_t> stack;
    for (int32_t r = 19; r >= 0; --r)
        stack.push_back(r);
    while (!stack.empty()) {
        const int32_t n = stack.back();
        stack.pop_back();
        if (next >= bits.size()) throw Error(where + ": the subdivision tree ends early");
        if (bits[next++]) {
            if (dome.m_nodes[n].depth >= max_depth)
                throw Error(where + ": the subdivision tree is deeper than its stated max_depth " +
                            std::to_string(max_depth));
            dome.split(n);
            for (int k = 3; k >= 0; --k)
                stack.push_back(dome.m_nodes[n].children[k]);
        }
    }
    if (next != bits.size())
        throw Error(where + ": the subdivision tree has " + std::to_string(bits.size() - next) +
                    " bits too many");
    dome.renumber_leaves_depth_first();
    return dome;
}

void GeodesicDome::renumber_leaves_depth_first() {
    m_leaves.clear();
    std::vector<int32_t> stack;
    for (int32_t r = 19; r >= 0; --r)
        stack.push_back(r);
    while (!stack.empty()) {
        const int32_t n = stack.back();
        stack.pop_back();
        if (m_nodes[n].children[0] >= 0) {
            for (int k = 3; k >= 0; --k)
                stack.push_back(m_nodes[n].children[k]);
        } else {
            m_nodes[n].leaf_index = static_cast<int32_t>(m_leaves.size());
            m_leaves.push_back(n);
        }
    }
}

int GeodesicDome::max_leaf_depth() const {
    int d = 0;
    for (int32_t n : m_leaves)
        d = std::max(d, static_cast<int>(m_nodes[n].depth));
    return d;
}

double GeodesicDome::solid_angle(int32_t leaf_index) const {
    const Node& n = leaf(leaf_index);
    return spherical_triangle_solid_angle(n.v[0], n.v[1], n.v[2]);
}

Vec3 GeodesicDome::centre(int32_t leaf_index) const {
    const Node& n = leaf(leaf_index);
    return normalize(n.v[0] + n.v[1] + n.v[2]);
}

}  // namespace folio
