#include "folio/geometry/particle_deposition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/geometry/column_grid.h"
#include "folio/rng_streams.h"

namespace folio {

namespace {

// A hexagonal prism of diameter D across corners and thickness D / A:
// V = (3 sqrt 3 / 2) (D / 2)^2 (D / A) = (3 sqrt 3 / 8) D^3 / A.
double prism_volume_per_cubed_diameter(double aspect_ratio) {
    return 3 * std::sqrt(3.0) / 8 / aspect_ratio;
}

RadiusDistribution diameters(const PlateletDistribution& d) {
    RadiusDistribution r;
    r.median_um = d.median_diameter_um;
    r.sigma = d.sigma;
    return r;
}

/// A particle of the mix: a sphere or a platelet, and its bounding radius.
struct Body {
    bool plate = false;
    Sphere sphere{{0, 0, 0}, 0};
    Platelet platelet;
    double bound = 0;        ///< bounding radius
    double half_height = 0;  ///< half the vertical extent: the lowest centre height above the base
    Vec3 centre() const { return plate ? platelet.centre : sphere.centre; }
    void move_to(const Vec3& c) { (plate ? platelet.centre : sphere.centre) = c; }
};

Body sphere_body(double r) {
    Body b;
    b.sphere.radius = r;
    b.bound = b.half_height = r;
    return b;
}

Body platelet_body(const Platelet& p) {
    Body b;
    b.plate = true;
    b.platelet = p;
    b.bound = p.bounding_radius_um();
    b.half_height = p.half_extent_along({0, 0, 1});
    return b;
}

/// The open interval of shifts z of `m` along +z at which it overlaps `n`; only its top matters
/// to a falling body (lo >= hi: none).
std::pair<double, double> shifts(const Body& m, const Body& n) {
    if (!m.plate && !n.plate) {
        const Vec3 e = n.sphere.centre - m.sphere.centre;
        const double reach = m.sphere.radius + n.sphere.radius, h2 = e.x * e.x + e.y * e.y;
        if (h2 >= reach * reach) return {0, 0};
        const double s = std::sqrt(reach * reach - h2);
        return {e.z - s, e.z + s};
    }
    if (!m.plate) return overlap_shifts_z(m.sphere, n.platelet);
    if (n.plate) return overlap_shifts_z(m.platelet, n.platelet);
    // A platelet shifted by z meets the sphere where the sphere shifted by -z meets the platelet.
    const auto [lo, hi] = overlap_shifts_z(n.sphere, m.platelet);
    return {-hi, -lo};
}

bool bodies_overlap(const Body& a, const Body& b) {
    if (!a.plate && !b.plate) {
        const Vec3 e = a.sphere.centre - b.sphere.centre;
        const double reach = a.sphere.radius + b.sphere.radius;
        return dot(e, e) < reach * reach;
    }
    if (a.plate && b.plate) return overlaps(a.platelet, b.platelet);
    return a.plate ? overlaps(b.sphere, a.platelet) : overlaps(a.sphere, b.platelet);
}

class Deposit {
  public:
    /// bound_max, half_height_max: the largest bounding radius and half height of the mix.
    Deposit(double tile_x, double tile_y, double z0, double bound_max, double half_height_max)
        : m_tx(tile_x), m_ty(tile_y), m_z0(z0), m_bound_max(bound_max), m_half_height_max(half_height_max),
          m_grid(tile_x, tile_y, 2 * bound_max) {}

    /// The centre height at which `body`, dropped with its centre over (x, y), comes to rest.
    double rest_height(const Body& body, double x, double y) {
        ++m_evaluations;
        Body m = body;
        m.move_to({x, y, 0});
        double h = m_z0 + m.half_height;
        const double reach = m.bound + m_bound_max;
        // A neighbour can hold the body up to its centre height plus both half heights.
        m_grid.near_from_top({x, y, 0}, m_grid.cells_within(reach), [&](uint32_t j, double zj) {
            if (zj + m_half_height_max + m.half_height <= h) return false;  // all lower in this column
            const Body& n = m_bodies[j];
            if (zj + n.half_height + m.half_height <= h) return true;
            const Vec3 c = nearest_image_centre(n, x, y);
            const double ex = c.x - x, ey = c.y - y, r = m.bound + n.bound;
            if (ex * ex + ey * ey >= r * r) return true;
            Body image = n;
            image.move_to(c);
            const auto [lo, hi] = shifts(m, image);
            if (lo < hi) h = std::max(h, hi);
            return true;
        });
        return h;
    }

    /// True when `body` (in the tile) overlaps no settled particle.
    bool clear_of_all(const Body& body) const {
        const Vec3 c = body.centre();
        bool clear = true;
        m_grid.near(c, m_grid.cells_within(body.bound + m_bound_max), c.z - body.bound - m_bound_max,
                    c.z + body.bound + m_bound_max, [&](uint32_t j) {
                        if (clear && bodies_overlap(body, nearest_image(m_bodies[j], c.x, c.y)))
                            clear = false;
                    });
        return clear;
    }

    void add(const Body& b) {
        m_grid.add(static_cast<uint32_t>(m_bodies.size()), b.centre());
        m_bodies.push_back(b);
    }
    const std::vector<Body>& bodies() const { return m_bodies; }
    int64_t evaluations() const { return m_evaluations; }

  private:
    Body nearest_image(const Body& n, double x, double y) const {
        Body image = n;
        image.move_to(nearest_image_centre(n, x, y));
        return image;
    }
    /// The centre of n's periodic image nearest to (x, y).
    Vec3 nearest_image_centre(const Body& n, double x, double y) const {
        Vec3 c = n.centre();
        c.x = x + (c.x - x) - m_tx * round_half_away((c.x - x) / m_tx);
        c.y = y + (c.y - y) - m_ty * round_half_away((c.y - y) / m_ty);
        return c;
    }
    /// std::round (halves away from zero, the sign of a zero kept) without the library call
    /// (the deposition asks it twice for every neighbour it looks at): below 2^52 the cast
    /// truncates exactly and v - trunc(v) is exact.
    static double round_half_away(double v) {
        if (!(std::fabs(v) < 0x1p52)) return std::round(v);
        double t = static_cast<double>(static_cast<int64_t>(v));
        if (std::fabs(v - t) >= 0.5) t += std::copysign(1.0, v);
        return t == 0 ? std::copysign(0.0, v) : t;
    }

    double m_tx, m_ty, m_z0, m_bound_max, m_half_height_max;
    ColumnGrid m_grid;
    std::vector<Body> m_bodies;
    int64_t m_evaluations = 0;
};

/// Drop at a random place, then the pattern search down the rest height: four directions (turned
/// by a random angle, and by 45 degrees whenever the step halves), from a step of the particle's
/// bounding radius down to 1 % of it, at most 64 evaluations.
Vec3 settle(Deposit& deposit, const Body& body, double x, double y, Rng& rng) {
    double h = deposit.rest_height(body, x, y);
    double step = body.bound, angle = 2 * kPi * rng.uniform();
    for (int evaluations = 1; step > 0.01 * body.bound && evaluations < 64;) {
        double best = h, bx = x, by = y;
        for (int k = 0; k < 4; ++k, ++evaluations) {
            const double a = angle + 0.5 * kPi * k;
            const double cx = x + step * std::cos(a), cy = y + step * std::sin(a);
            const double hk = deposit.rest_height(body, cx, cy);
            if (hk < best) best = hk, bx = cx, by = cy;
        }
        if (best < h) {
            h = best, x = bx, y = by;
        } else {
            step *= 0.5;
            angle += 0.25 * kPi;
        }
    }
    return {x, y, h};
}

}  // namespace

double PlateletDistribution::max_diameter_um() const {
    return diameters(*this).max_um();
}

Platelet PlateletDistribution::draw(Rng& rng) const {
    Platelet p;
    const double d = diameters(*this).draw(rng);
    p.corner_radius_um = 0.5 * d;
    p.half_thickness_um = 0.5 * d / aspect_ratio;
    const double sigma_rad = tilt_sigma_deg * kPi / 180;
    double tilt;
    do {
        tilt = sigma_rad * std::sqrt(-2 * std::log(1 - rng.uniform()));
    } while (tilt > 0.5 * kPi);
    const double azimuth = 2 * kPi * rng.uniform(), spin = 2 * kPi * rng.uniform();
    p.axis = {std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt)};
    const Basis frame(p.axis);
    p.u = frame.s * std::cos(spin) + frame.t * std::sin(spin);
    p.centre = {0, 0, 0};
    return p;
}

double PlateletDistribution::mean_volume_um3() const {
    // E[D^3] from the log-normal's E[4/3 pi r^3] with r standing for D.
    const double mean_d3 = diameters(*this).mean_volume_um3() / (4.0 / 3.0 * kPi);
    return prism_volume_per_cubed_diameter(aspect_ratio) * mean_d3;
}

MixedPacking deposit_spheres_and_platelets(double tile_x, double tile_y, double z0, double z1,
                                           const RadiusDistribution& radii,
                                           const PlateletDistribution& platelets, double platelet_share,
                                           double target_fraction, uint64_t seed) {
    MixedPacking out;
    Rng rng(seed, streams::kParticleDeposition);
    // The mix: each next particle a platelet while the platelets' volume is behind their share.
    std::vector<Body> bodies;
    double total = 0, plate_volume = 0, bound_max = 1e-9, half_height_max = 1e-9;
    const double target = target_fraction * tile_x * tile_y * (z1 - z0);
    while (total < target) {
        const bool plate =
            platelet_share >= 1 || (platelet_share > 0 && plate_volume <= platelet_share * total);
        if (plate) {
            bodies.push_back(platelet_body(platelets.draw(rng)));
            plate_volume += bodies.back().platelet.volume_um3();
            total += bodies.back().platelet.volume_um3();
        } else {
            bodies.push_back(sphere_body(radii.draw(rng)));
            total += 4.0 / 3.0 * kPi * std::pow(bodies.back().sphere.radius, 3);
        }
        bound_max = std::max(bound_max, bodies.back().bound);
        half_height_max = std::max(half_height_max, bodies.back().half_height);
    }
    for (size_t i = bodies.size(); i > 1; --i)  // Fisher-Yates: the order they arrive in
        std::swap(bodies[i - 1], bodies[static_cast<size_t>(rng.uniform() * static_cast<double>(i))]);
    Deposit deposit(tile_x, tile_y, z0, bound_max, half_height_max);
    out.reached = true;
    for (Body& b : bodies) {
        Vec3 c = settle(deposit, b, rng.uniform() * tile_x, rng.uniform() * tile_y, rng);
        c.z += kPackingMargin * b.bound;  // a gap against rounding
        c.x -= tile_x * std::floor(c.x / tile_x);
        c.y -= tile_y * std::floor(c.y / tile_y);
        if (c.x >= tile_x) c.x = 0;
        if (c.y >= tile_y) c.y = 0;
        b.move_to(c);
        // A contact found at a grazing angle (a sphere on a platelet's rounded edge) has its height
        // only to ~sqrt(rounding) of the sizes: lift by doubling steps until the exact check is clear.
        for (double lift = kPackingMargin * b.bound; !deposit.clear_of_all(b); lift *= 2) {
            if (lift > 1e-4 * b.bound)
                throw Error(
                    "clay deposition: a settled particle overlaps another (internal error; please report "
                    "the model and seed)");
            c.z += lift;
            b.move_to(c);
        }
        const double top = c.z + b.half_height;
        out.deposit_top_um = std::max(out.deposit_top_um, top);
        if (top > z1) {
            out.reached = false;
            break;
        }
        deposit.add(b);
    }
    double pigment = 0, clay = 0;
    for (const Body& b : deposit.bodies()) {
        if (b.plate) {
            out.platelets.push_back(b.platelet);
            clay += b.platelet.volume_um3();
        } else {
            out.spheres.push_back(b.sphere);
        }
    }
    pigment = clay + sphere_volume_um3(out.spheres);
    out.achieved_fraction = pigment / (tile_x * tile_y * (z1 - z0));
    out.platelet_share = pigment > 0 ? clay / pigment : 0;
    out.rest_heights = deposit.evaluations();
    return out;
}

}  // namespace folio
