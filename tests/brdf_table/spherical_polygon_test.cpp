#include "folio/spherical_polygon.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/frame.h"
#include "folio/geodesic_dome.h"
#include "support/chi2.h"

namespace folio {
namespace {

TEST(SphericalPolygon, ProjectedSolidAngleOfAnOctantAndTheHemisphere) {
    EXPECT_NEAR(projected_solid_angle({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 1}), kPi / 4, 1e-15);
    // The upper hemisphere as a square on the equator.
    EXPECT_NEAR(projected_solid_angle({{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}, {0, 0, 1}), kPi, 1e-14);
}

TEST(SphericalPolygon, DomeLeavesTileTheHemisphereExactlyForAnyNormal) {
    // Facets straddling the horizon are clipped exactly: the leaves' projected solid angles
    // above any horizon sum to pi.
    const GeodesicDome dome(3);
    for (const Vec3& n :
         {Vec3{0, 0, 1}, normalize(Vec3{0.3, -0.2, 0.9}), Vec3{1, 0, 0}, normalize(Vec3{1, 1, 1e-9})}) {
        double total = 0;
        for (int32_t l = 0; l < dome.leaf_count(); ++l) {
            const auto& v = dome.leaf(l).v;
            total += projected_solid_angle_above(v[0], v[1], v[2], n);
        }
        EXPECT_NEAR(total, kPi, 1e-12);
    }
}

TEST(SphericalPolygon, ClippingKeepsThePartAbove) {
    const Vec3 a{1, 0, 0.2}, b{0, 1, 0.2}, c{0, 0, -1};
    const std::vector<Vec3> clipped = clip_to_hemisphere({normalize(a), normalize(b), c}, {0, 0, 1});
    ASSERT_EQ(clipped.size(), 4u);
    for (const Vec3& v : clipped)
        EXPECT_GE(v.z, -1e-15);
    EXPECT_TRUE(clip_to_hemisphere({{0, 0, -1}, {1, 0, -0.1}, {0, 1, -0.1}}, {0, 0, 1}).empty());
}

TEST(SphericalPolygon, TriangleSamplingIsUniform) {
    // Histogram samples over the triangle's 16 grandchildren: counts proportional to solid angle.
    GeodesicDome dome(0);
    const auto v = dome.leaf(3).v;
    const double area = spherical_triangle_solid_angle(v[0], v[1], v[2]);
    GeodesicDome local(0);
    std::mt19937_64 gen(5);
    std::uniform_real_distribution<double> u(0, 1);
    // Sub-triangles by two levels of 4-way splits of the same triangle.
    std::vector<std::array<Vec3, 3>> cells{v};
    for (int level = 0; level < 2; ++level) {
        std::vector<std::array<Vec3, 3>> next;
        for (const auto& t : cells) {
            const Vec3 ab = normalize(t[0] + t[1]), bc = normalize(t[1] + t[2]), ca = normalize(t[2] + t[0]);
            next.push_back({t[0], ab, ca});
            next.push_back({ab, t[1], bc});
            next.push_back({ca, bc, t[2]});
            next.push_back({ab, bc, ca});
        }
        cells = next;
    }
    const int n = 200000;
    std::vector<double> observed(cells.size(), 0), expected(cells.size(), 0);
    for (size_t c = 0; c < cells.size(); ++c)
        expected[c] = n * spherical_triangle_solid_angle(cells[c][0], cells[c][1], cells[c][2]) / area;
    for (int i = 0; i < n; ++i) {
        const Vec3 w = sample_spherical_triangle(v[0], v[1], v[2], area, u(gen), u(gen));
        ASSERT_NEAR(length(w), 1.0, 1e-12);
        for (size_t c = 0; c < cells.size(); ++c) {
            const auto& t = cells[c];
            if (dot(cross(t[0], t[1]), w) >= -1e-13 && dot(cross(t[1], t[2]), w) >= -1e-13 &&
                dot(cross(t[2], t[0]), w) >= -1e-13) {
                observed[c] += 1;
                break;
            }
        }
    }
    const test::Chi2Result r = test::chi2_test(observed, expected);
    EXPECT_GT(r.p_value, 0.001) << "chi2 " << r.statistic << " dof " << r.dof;
}

TEST(SpecularFrame, MirrorToPoleAndNoPoleSingularity) {
    for (double theta : {0.0, 1e-9, 20.0, 45.0, 89.9}) {
        for (double phi : {0.0, 90.0, 200.0, 359.999}) {
            const SpecularFrame m = SpecularFrame::reflection(radians(theta), radians(phi));
            const Vec3 mirror = direction_deg(theta, phi + 180);
            const Vec3 p = m.to_frame(mirror);
            EXPECT_NEAR(p.z, 1.0, 1e-12) << theta << " " << phi;
            const Vec3 back = m.to_sheet(p);
            EXPECT_NEAR(length(back - mirror), 0.0, 1e-12);
            const SpecularFrame t = SpecularFrame::transmission(radians(theta), radians(phi));
            EXPECT_NEAR(t.to_frame(-direction_deg(theta, phi)).z, -1.0, 1e-12);
            // The trigonometry-free construction is the same rotation.
            const SpecularFrame r = SpecularFrame::reflection_towards(direction_deg(theta, phi));
            const SpecularFrame rt = SpecularFrame::transmission_towards(direction_deg(theta, phi));
            for (const Vec3& w : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
                EXPECT_NEAR(length(r.to_frame(w) - m.to_frame(w)), 0.0, 1e-12);
                EXPECT_NEAR(length(rt.to_frame(w) - t.to_frame(w)), 0.0, 1e-12);
            }
        }
    }
    // At normal incidence the frame is the identity whatever phi.
    const Vec3 w = normalize(Vec3{0.3, 0.4, 0.8});
    for (double phi : {0.0, 73.0, 180.0})
        EXPECT_NEAR(length(SpecularFrame::reflection(0.0, radians(phi)).to_frame(w) - w), 0.0, 1e-15);
}

}  // namespace
}  // namespace folio
