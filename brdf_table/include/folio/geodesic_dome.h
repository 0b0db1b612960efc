#pragma once
// The geodesic sphere of exit directions (Schramm & Meyer, "Computer Graphics Reflection
// Modeling"): an icosahedron whose spherical triangles are split 4-way recursively; each leaf
// facet collects the rays that leave through its range of directions.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "folio/vec3.h"

namespace folio {

class GeodesicDome {
  public:
    /// A spherical triangle; vertices are unit vectors in counter-clockwise order seen from
    /// outside the sphere. children[0] == -1 marks a leaf.
    struct Node {
        std::array<Vec3, 3> v;
        std::array<int32_t, 4> children{-1, -1, -1, -1};
        /// For a split node: w (inside the node) lies in corner child k iff dot(inner[k], w) >= 0,
        /// inner[k] the normal of child k's edge between the two midpoints; else in child 3.
        std::array<Vec3, 3> inner{};
        int32_t leaf_index = -1;
        uint8_t depth = 0;
    };

    /// The icosahedron (20 facets) refined uniformly to `depth` levels (20 * 4^depth leaves).
    explicit GeodesicDome(int depth = 0);

    /// Splits leaf node `node` into its four children (midpoints projected onto the sphere).
    void split(int32_t node);

    /// The tree as one split bit per node in depth-first pre-order over the 20 roots
    /// (1 = split into four children, visited in order).
    std::vector<bool> split_bits() const;
    /// Rebuilds a tree from split_bits(); throws folio::Error (naming `where`) when the bits
    /// do not describe a tree of depth <= max_depth or leave bits over.
    static GeodesicDome from_split_bits(const std::vector<bool>& bits, int max_depth,
                                        const std::string& where);
    /// Numbers the leaves in depth-first order (the order of the file format).
    void renumber_leaves_depth_first();
    int max_leaf_depth() const;

    /// Index (into leaves()) of the leaf facet containing the unit direction w.
    int32_t locate(const Vec3& w) const;
    /// The same, trying `hint` first (a leaf holding a nearby direction): w is in a leaf when it
    /// lies on the inner side of the great circles through each of its edges.
    int32_t locate(const Vec3& w, int32_t hint) const;
    /// The leaf below node `node` on w's side of each split (w assumed inside the node).
    int32_t descend(int32_t node, const Vec3& w) const;

    const std::vector<Node>& nodes() const { return m_nodes; }
    /// Node indices of the leaves, in leaf_index order.
    const std::vector<int32_t>& leaves() const { return m_leaves; }
    const Node& leaf(int32_t leaf_index) const { return m_nodes[m_leaves[leaf_index]]; }
    int32_t leaf_count() const { return static_cast<int32_t>(m_leaves.size()); }

    /// Solid angle of a leaf facet in sr (exact spherical triangle).
    double solid_angle(int32_t leaf_index) const;
    /// Unit vector through the centroid of a leaf facet.
    Vec3 centre(int32_t leaf_index) const;

  private:
    std::vector<Node> m_nodes;
    std::array<Vec3, 20> m_root_centres{};
    std::vector<int32_t> m_leaves;
};

/// Solid angle (sr) of the spherical triangle with unit-vector corners a, b, c
/// (Van Oosterom & Strackee 1983): tan(Omega/2) = |a.(b x c)| / (1 + a.b + b.c + c.a).
double spherical_triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace folio
