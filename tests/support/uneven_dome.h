#pragma once
// Test domes with T-junctions, and a probe of a function's jumps across every leaf edge.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "folio/geodesic_dome.h"

namespace folio::test {

/// A dome refined unevenly (leaves split at random up to depth 5), so that leaves of several
/// depths meet and T-junctions hang vertices on coarse edges, some on edges of edges; leaves
/// numbered depth-first.
inline GeodesicDome uneven_dome(uint64_t seed) {
    GeodesicDome dome(1);
    std::mt19937_64 gen(seed);
    for (int round = 0; round < 4; ++round) {
        std::vector<int32_t> nodes = dome.leaves();
        for (int32_t node : nodes)
            if (std::uniform_real_distribution<double>(0, 1)(gen) < 0.3) dome.split(node);
    }
    dome.renumber_leaves_depth_first();
    return dome;
}

/// The largest |f(inside) - f(outside)| over nine points of every leaf edge, probed `offset` rad
/// either side of it; points with z <= min_z are skipped.
inline double largest_jump_across_edges(const GeodesicDome& dome, const std::function<double(const Vec3&)>& f,
                                        double offset, double min_z = -2) {
    double worst = 0;
    for (int32_t l = 0; l < dome.leaf_count(); ++l) {
        const auto& v = dome.leaf(l).v;
        for (size_t e = 0; e < 3; ++e) {
            const Vec3 a = v[e], b = v[(e + 1) % 3], side = normalize(cross(a, b));
            const double arc = std::acos(std::clamp(dot(a, b), -1.0, 1.0));
            for (int k = 1; k <= 9; ++k) {
                const double t = arc * k / 10;
                const Vec3 p = normalize(a * std::sin(arc - t) + b * std::sin(t));
                if (!(p.z > min_z)) continue;
                worst = std::max(
                    worst, std::fabs(f(normalize(p + side * offset)) - f(normalize(p - side * offset))));
            }
        }
    }
    return worst;
}

}  // namespace folio::test
