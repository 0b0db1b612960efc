// The dome's shared vertices and T-junctions, and the continuity of interpolation across every
// edge that they make possible.
#include "folio/dome_mesh.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/uneven_dome.h"

namespace folio {
namespace {

double interpolate(const GeodesicDome& dome, const DomeMesh& mesh, const std::vector<double>& values,
                   const Vec3& w) {
    const int32_t leaf = dome.locate(w);
    const std::array<double, 3> b = spherical_barycentric(w, dome.leaf(leaf).v);
    double f = 0;
    for (size_t c = 0; c < 3; ++c)
        f += b[c] * values[static_cast<size_t>(mesh.corners(leaf)[c])];
    return f;
}

// The largest jump of the interpolant across any leaf edge, probed 1e-7 rad either side of
// nine points of every edge.
double largest_jump(const GeodesicDome& dome, const DomeMesh& mesh, const std::vector<double>& values) {
    return test::largest_jump_across_edges(
        dome, [&](const Vec3& w) { return interpolate(dome, mesh, values, w); }, 1e-7);
}

TEST(DomeMesh, UniformDomeSharesEveryVertexAndHangsNone) {
    for (int depth = 0; depth <= 3; ++depth) {
        const GeodesicDome dome(depth);
        const DomeMesh mesh(dome);
        EXPECT_EQ(mesh.vertex_count(), 10 * (1 << (2 * depth)) + 2) << depth;  // Euler: V = F / 2 + 2
        EXPECT_TRUE(mesh.hanging().empty());
        for (int32_t v = 0; v < mesh.vertex_count(); ++v) {
            const size_t n = mesh.leaves_at(v).size();
            EXPECT_TRUE(n == 5 || n == 6) << "vertex " << v << " has " << n << " leaves";
        }
    }
}

TEST(DomeMesh, HangingVerticesAreArcMidpointsOfCoarseEdges) {
    const GeodesicDome dome = test::uneven_dome(4);
    const DomeMesh mesh(dome);
    ASSERT_GT(mesh.hanging().size(), 20u);
    for (const DomeMesh::Hanging& h : mesh.hanging()) {
        const Vec3 m = normalize(mesh.vertex(h.a) + mesh.vertex(h.b));
        EXPECT_EQ(mesh.vertex(h.vertex).x, m.x);
        EXPECT_EQ(mesh.vertex(h.vertex).y, m.y);
        EXPECT_EQ(mesh.vertex(h.vertex).z, m.z);
        // The leaf just across the coarse edge from the fine ones does not have it as a corner.
        const Vec3 probe = normalize(m + normalize(cross(mesh.vertex(h.a), mesh.vertex(h.b))) * 1e-6);
        const Vec3 other = normalize(m - normalize(cross(mesh.vertex(h.a), mesh.vertex(h.b))) * 1e-6);
        const auto& c1 = mesh.corners(dome.locate(probe));
        const auto& c2 = mesh.corners(dome.locate(other));
        const bool corner1 = std::find(c1.begin(), c1.end(), h.vertex) != c1.end();
        const bool corner2 = std::find(c2.begin(), c2.end(), h.vertex) != c2.end();
        EXPECT_NE(corner1, corner2) << "a hanging vertex is a corner on exactly one side of its edge";
    }
}

TEST(DomeMesh, InterpolationIsContinuousAcrossEveryEdge) {
    for (uint64_t seed : {4u, 9u, 21u}) {
        const GeodesicDome dome = test::uneven_dome(seed);
        const DomeMesh mesh(dome);
        std::mt19937_64 gen(seed);
        std::vector<double> values(static_cast<size_t>(mesh.vertex_count()));
        for (double& x : values)
            x = std::uniform_real_distribution<double>(0.5, 2.0)(gen);
        // Without the constraint the hanging vertices break the surface.
        EXPECT_GT(largest_jump(dome, mesh, values), 0.05) << seed;
        mesh.constrain_hanging(values, 1);
        EXPECT_LT(largest_jump(dome, mesh, values), 1e-5) << seed;
    }
}

TEST(DomeMesh, SphericalBarycentricsAreOneAtCornersAndSlerpOnEdges) {
    const GeodesicDome dome(2);
    const auto& v = dome.leaf(7).v;
    for (size_t c = 0; c < 3; ++c) {
        const std::array<double, 3> b = spherical_barycentric(v[c], v);
        for (size_t i = 0; i < 3; ++i)
            EXPECT_NEAR(b[i], i == c ? 1.0 : 0.0, 1e-12);
    }
    const double arc = std::acos(dot(v[0], v[1]));
    const Vec3 p = normalize(v[0] * std::sin(0.7 * arc) + v[1] * std::sin(0.3 * arc));
    const std::array<double, 3> b = spherical_barycentric(p, v);
    EXPECT_NEAR(b[0], std::sin(0.7 * arc) / std::sin(arc), 1e-12);
    EXPECT_NEAR(b[1], std::sin(0.3 * arc) / std::sin(arc), 1e-12);
    EXPECT_NEAR(b[2], 0.0, 1e-12);
}

}  // namespace
}  // namespace folio
