// Component "fiber_web": hollow fibres placed layer by layer with an orientation distribution,
// each dropped along z until it rests on what lies below without interpenetrating (the paper's
// "slide down"), periodic across the tile.
//
// Resting height. A horizontal elliptic cylinder occupies, above the horizontal point q,
// z in [z_c - f(q), z_c + f(q)] with f(q) = b sqrt(1 - (lateral(q) / a)^2). A new fibre F at
// height z_F clears G when z_F - f_F(q) >= z_G + f_G(q) for every q under both, so it rests at
//   z_F = max(z_base + b_F, max_G (z_G + max_q (f_F(q) + f_G(q)))).
// f_F + f_G is concave on the (convex) common footprint; its maximum is found at the crossing
// of the two axes and by a ternary search across F at samples along it.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/geometry/component.h"
#include "folio/geometry/fibres.h"
#include "folio/rng.h"
#include "folio/rng_streams.h"

namespace folio {

namespace {

using Orientation = FibreOrientation;
using WebSpec = FibreWebSpec;

// max over q of f_F(q) + f_G(q), or -1 when the footprints do not overlap. The sum is concave
// on the common footprint but -1 outside it, so a grid over F's footprint (and the crossing of
// the two axes) finds the best region, which is then refined by shrinking the grid around it.
// The search over the footprint of `F` (the sum is symmetric in F and G).
double contact_height_over(const EllipticCylinder& F, const EllipticCylinder& G) {
    const Vec3 uF = F.axis(), uG = G.axis();
    const Vec3 vF{-uF.y, uF.x, 0};
    // Quick rejection: centres farther apart than the two fibres reach.
    const double reach = F.half_length + G.half_length + F.a + G.a;
    const double dx = G.centre.x - F.centre.x, dy = G.centre.y - F.centre.y;
    if (dx * dx + dy * dy > reach * reach) return -1;
    const auto sum = [&](double s, double l) {  // s along F, l across F
        const double x = F.centre.x + s * uF.x + l * vF.x, y = F.centre.y + s * uF.y + l * vF.y;
        const double a = F.half_thickness_at(x, y, uF), b = G.half_thickness_at(x, y, uG);
        return (a < 0 || b < 0) ? -1.0 : a + b;
    };
    double best = -1, best_s = 0, best_l = 0;
    const auto consider = [&](double s, double l) {
        const double v = sum(s, l);
        if (v > best) {
            best = v;
            best_s = s;
            best_l = l;
        }
    };
    const double cr = uF.x * uG.y - uF.y * uG.x;
    if (std::fabs(cr) > 1e-12) consider((dx * uG.y - dy * uG.x) / cr, 0);  // the crossing of the axes
    // Only the stretch of F that can lie under G: where F's axis is within a_F + a_G of G's
    // axis laterally and within G's half-length + a_F along it (two linear conditions on s).
    double s_lo = -F.half_length, s_hi = F.half_length;
    const Vec3 vG{-uG.y, uG.x, 0};
    const auto clip = [&](double offset, double slope, double bound) {  // |offset + s slope| <= bound
        if (std::fabs(slope) < 1e-12) {
            if (std::fabs(offset) > bound) s_hi = s_lo - 1;
            return;
        }
        double t0 = (-bound - offset) / slope, t1 = (bound - offset) / slope;
        if (t0 > t1) std::swap(t0, t1);
        s_lo = std::max(s_lo, t0);
        s_hi = std::min(s_hi, t1);
    };
    clip(-(dx * vG.x + dy * vG.y), uF.x * vG.x + uF.y * vG.y, F.a + G.a);
    clip(-(dx * uG.x + dy * uG.y), uF.x * uG.x + uF.y * uG.y, G.half_length + F.a);
    if (s_lo > s_hi) return best;
    if (std::fabs(cr) <= 1e-12) {
        // Parallel fibres: the sum does not change along the common stretch, so one cut across
        // it, at the middle of the stretch both cover, decides (a concave function of l there).
        const double g_along = dx * uF.x + dy * uF.y;
        const double lo = std::max(-F.half_length, g_along - G.half_length);
        const double hi = std::min(F.half_length, g_along + G.half_length);
        if (lo > hi) return -1;
        const double mid = 0.5 * (lo + hi);
        for (int j = 0; j <= 64; ++j)
            consider(mid, -F.a + 2 * F.a * j / 64);
        if (best < 0) return -1;
        double step = 2 * F.a / 64;
        while (step > 1e-7 * F.a) {
            const double before = best, l0 = best_l;
            consider(mid, std::clamp(l0 + step, -F.a, F.a));
            consider(mid, std::clamp(l0 - step, -F.a, F.a));
            if (!(best > before)) step *= 0.5;
        }
        return best;
    }
    const int ns = std::max(4, static_cast<int>(std::ceil(2 * (s_hi - s_lo) / F.a)));
    constexpr int kNl = 16;
    for (int i = 0; i <= ns; ++i)
        for (int j = 0; j <= kNl; ++j)
            consider(s_lo + (s_hi - s_lo) * i / ns, -F.a + 2 * F.a * j / kNl);
    if (best < 0) return -1;
    // Refine by compass search: move to a better neighbour at the current step, halve the step
    // when none is better, until it is a millionth of the cross-section.
    double hs = (s_hi - s_lo) / ns, hl = 2 * F.a / kNl;
    for (int it = 0; it < 2000 && (hs > 1e-6 * F.a || hl > 1e-6 * F.a); ++it) {
        const double before = best, s0 = best_s, l0 = best_l;
        for (int i = -1; i <= 1; ++i)
            for (int j = -1; j <= 1; ++j)
                if (i != 0 || j != 0)
                    consider(std::clamp(s0 + i * hs, -F.half_length, F.half_length),
                             std::clamp(l0 + j * hl, -F.a, F.a));
        if (!(best > before)) {
            hs *= 0.5;
            hl *= 0.5;
        }
    }
    return best;
}

}  // namespace

double fibre_contact_height(const EllipticCylinder& F, const EllipticCylinder& G) {
    // Over both footprints, so a small common region near either fibre's end is not missed.
    return std::max(contact_height_over(F, G), contact_height_over(G, F));
}

std::vector<EllipticCylinder> place_fibre_web(const FibreWebSpec& s, double tile_x, double tile_y,
                                              double z_base, uint64_t seed, const std::string& where) {
    const double W = tile_x, H = tile_y;
    const double a = 0.5 * s.outer_d, b = a * s.flatten, h = 0.5 * s.length_um;
    const double reach = s.length_um + s.outer_d;
    if (s.orientation == Orientation::Aligned ? W < reach : std::min(W, H) < reach) {
        std::ostringstream os;
        os << where << ": the tile (" << W << " x " << H << " um) must be longer than a fibre (" << reach
           << " um with its width) " << (s.orientation == Orientation::Aligned ? "along x" : "both ways")
           << ", or fibres would meet their own periodic image";
        throw Error(os.str());
    }
    Rng rng(seed, streams::kFibreWeb);
    double shift_x = 0, shift_y = 0;
    // Spatial index: cells of a few fibre widths; each placed fibre is listed in every cell its
    // footprint's bounding box covers (wrapped), so a new fibre meets only fibres near it.
    const double cell = std::max(4 * s.outer_d, 1.0);
    const int64_t nx = std::max<int64_t>(1, static_cast<int64_t>(W / cell));
    const int64_t ny = std::max<int64_t>(1, static_cast<int64_t>(H / cell));
    const double cx = W / static_cast<double>(nx), cy = H / static_cast<double>(ny);
    std::vector<std::vector<uint32_t>> cells(static_cast<size_t>(nx * ny));
    std::vector<EllipticCylinder> placed;
    std::vector<int64_t> stamp;
    // The cells under a fibre's footprint: walk its axis in half-cell steps and take the cells
    // within a of each point (a < cell / 2, so at most 2 x 2 of them).
    const auto footprint_cells = [&](const EllipticCylinder& f, const auto& visit) {
        const Vec3 u = f.axis();
        const int steps = static_cast<int>(std::ceil(2 * f.half_length / (0.5 * std::min(cx, cy)))) + 1;
        int64_t last[4] = {-1, -1, -1, -1};
        for (int k = 0; k <= steps; ++k) {
            const double t = -f.half_length + 2 * f.half_length * k / steps;
            const double px = f.centre.x + t * u.x, py = f.centre.y + t * u.y;
            const int64_t x0 = static_cast<int64_t>(std::floor((px - f.a) / cx)),
                          x1 = static_cast<int64_t>(std::floor((px + f.a) / cx));
            const int64_t y0 = static_cast<int64_t>(std::floor((py - f.a) / cy)),
                          y1 = static_cast<int64_t>(std::floor((py + f.a) / cy));
            int n = 0;
            int64_t now[4] = {-1, -1, -1, -1};
            for (int64_t j = y0; j <= y1; ++j)
                for (int64_t i = x0; i <= x1; ++i) {
                    const int64_t c = ((j % ny) + ny) % ny * nx + ((i % nx) + nx) % nx;
                    if (n < 4) now[n++] = c;
                    if (std::find(last, last + 4, c) == last + 4) visit(c);
                }
            std::copy(now, now + 4, last);
        }
    };
    const int64_t rows = std::max<int64_t>(1, static_cast<int64_t>(std::floor(W / s.length_um)));
    const int64_t cols = std::max<int64_t>(1, static_cast<int64_t>(std::floor(H / s.outer_d)));
    for (int64_t layer = 0; layer < s.layers; ++layer) {
        for (int64_t i = 0; i < s.per_layer; ++i) {
            EllipticCylinder F;
            F.a = a;
            F.b = b;
            F.half_length = h;
            if (s.orientation == Orientation::Aligned) {
                // Side by side across the machine direction, end to end along it; each layer
                // shifted by a random offset.
                const int64_t slot = i % (rows * cols);
                F.angle_rad = 0;
                F.centre = {
                    (static_cast<double>(slot / cols) + 0.5) * (W / static_cast<double>(rows)) + shift_x,
                    (static_cast<double>(slot % cols) + 0.5) * (H / static_cast<double>(cols)) + shift_y, 0};
            } else {
                F.angle_rad = s.orientation == Orientation::Random
                                  ? kPi * rng.uniform()
                                  : radians(s.mean_deg + s.spread_deg * rng.normal());
                F.centre = {rng.uniform() * W, rng.uniform() * H, 0};
            }
            F.centre.x -= W * std::floor(F.centre.x / W);
            F.centre.y -= H * std::floor(F.centre.y / H);
            // Drop: rest on the highest contact among the fibres listed in the cells under F,
            // each taken at its periodic image nearest to F.
            double z = z_base + b;
            const int64_t me = static_cast<int64_t>(placed.size());
            footprint_cells(F, [&](int64_t c) {
                for (uint32_t g : cells[static_cast<size_t>(c)]) {
                    if (stamp[g] == me) continue;
                    stamp[g] = me;
                    EllipticCylinder G = placed[g];
                    G.centre.x -= W * std::round((G.centre.x - F.centre.x) / W);
                    G.centre.y -= H * std::round((G.centre.y - F.centre.y) / H);
                    const double contact = fibre_contact_height(F, G);
                    if (contact >= 0) z = std::max(z, G.centre.z + contact * (1 + 1e-9) + 1e-9 * b);
                }
            });
            F.centre.z = z;
            footprint_cells(F, [&](int64_t c) {
                std::vector<uint32_t>& list = cells[static_cast<size_t>(c)];
                if (list.empty() || list.back() != placed.size())
                    list.push_back(static_cast<uint32_t>(placed.size()));
            });
            stamp.push_back(-1);
            placed.push_back(F);
        }
        shift_y = rng.uniform() * s.outer_d;
        shift_x = rng.uniform() * s.length_um;
    }
    return placed;
}

namespace {

class FibreWeb final : public Component {
  public:
    FibreWeb(WebSpec s, std::string where) : m_s(std::move(s)), m_where(std::move(where)) {}
    const char* type() const override { return "fiber_web"; }
    MemoryEstimate memory_estimate(double, double) const override {
        // Each fibre with up to 9 periodic copies of its wall and lumen (kBytesPerFibre in all).
        constexpr double kBytesPerFibre = 2000;
        const double n = static_cast<double>(m_s.per_layer) * static_cast<double>(m_s.layers);
        return {n * kBytesPerFibre, std::to_string(static_cast<int64_t>(n)) + " fibres"};
    }
    std::string anisotropy() const override {
        if (m_s.orientation == Orientation::Random) return {};
        return m_s.orientation == Orientation::Aligned
                   ? "its fibres are aligned"
                   : "its fibres are oriented (orientation mean_deg/spread_deg)";
    }

    double build(SceneBuilder& scene, double z_base, uint64_t seed) override {
        const double W = scene.tile_x_um(), H = scene.tile_y_um();
        const double a = 0.5 * m_s.outer_d, h = 0.5 * m_s.length_um;
        const std::vector<EllipticCylinder> placed = place_fibre_web(m_s, W, H, z_base, seed, m_where);
        double z_top = z_base;
        for (const EllipticCylinder& c : placed)
            z_top = std::max(z_top, c.centre.z + c.b);
        // Geometry: each fibre and its periodic copies that reach into the tile.
        std::vector<Fibre> fibres;
        const double lumen_a = 0.5 * m_s.lumen_d, wall = a - lumen_a;
        for (const EllipticCylinder& w : placed) {
            for (int sx = -1; sx <= 1; ++sx)
                for (int sy = -1; sy <= 1; ++sy) {
                    Fibre f;
                    f.wall = w;
                    f.wall.centre = w.centre + Vec3{sx * W, sy * H, 0};
                    const auto [ex, ey] = w.footprint_half_extent();
                    if (f.wall.centre.x + ex < 0 || f.wall.centre.x - ex > W || f.wall.centre.y + ey < 0 ||
                        f.wall.centre.y - ey > H)
                        continue;
                    if (lumen_a > 0) {
                        f.lumen = f.wall;
                        f.lumen.a = lumen_a;
                        f.lumen.b = lumen_a * m_s.flatten;
                        f.lumen.half_length = std::max(0.0, h - wall);
                    } else {
                        f.lumen.a = 0;
                    }
                    fibres.push_back(f);
                }
        }
        m_fibres = placed.size();
        m_height = z_top - z_base;
        double mean_cos2 = 0;  // the orientation order <cos 2 angle>: 1 aligned, 0 random
        for (const EllipticCylinder& c : placed)
            mean_cos2 += std::cos(2 * c.angle_rad);
        m_order = placed.empty() ? 0.0 : mean_cos2 / static_cast<double>(placed.size());
        const int32_t wall_medium = scene.medium(m_s.material),
                      lumen_medium = scene.medium(m_s.lumen_material);
        scene.add_geometry(fibre_geometry(std::move(fibres), wall_medium, lumen_medium, SceneBuilder::kAir));
        return z_top;
    }

    Json realised() const override {
        return {{"fibers", m_fibres}, {"height_um", m_height}, {"orientation_order", m_order}};
    }
    /// Each fibre an elliptic cylinder (semi-axes a, a * flatten, length L) with a lumen of the
    /// same shape, shorter by a wall at each end: wall pi a b L - lumen, lumen pi a_l b_l (L - 2 w).
    std::map<std::string, double> material_volumes_um3() const override {
        const double a = 0.5 * m_s.outer_d, al = 0.5 * m_s.lumen_d, w = a - al;
        const double outer = kPi * a * a * m_s.flatten * m_s.length_um;
        const double lumen =
            al > 0 ? kPi * al * al * m_s.flatten * std::max(0.0, m_s.length_um - 2 * w) : 0.0;
        const double n = static_cast<double>(m_fibres);
        std::map<std::string, double> v{{m_s.material, n * (outer - lumen)}};
        v[m_s.lumen_material] += n * lumen;
        return v;
    }

  private:
    WebSpec m_s;
    std::string m_where;
    double m_height = 0, m_order = 0;
    size_t m_fibres = 0;
};

}  // namespace

std::unique_ptr<Component> parse_fibre_web(JsonReader& r, const ComponentContext& context) {
    WebSpec s;
    s.per_layer = r.integer("fibers_per_layer", 1, 1000000);
    s.layers = r.integer("layers", 1, 10000);
    if (s.per_layer * s.layers > 2000000) r.fail("fibers_per_layer", "more than 2e6 fibres in all");
    s.length_um = r.positive("length_um");
    s.outer_d = r.positive("outer_diameter_um");
    s.lumen_d = r.positive("lumen_diameter_um", /*allow_zero=*/true);
    if (s.lumen_d >= s.outer_d) r.fail("lumen_diameter_um", "must be smaller than outer_diameter_um");
    s.flatten = r.positive("flatten");
    if (s.flatten > 1) r.fail("flatten", "is height / width of the cross-section, at most 1");
    const Json& o = r.raw("orientation");
    if (o.is_string()) {
        const std::string kind = o.get<std::string>();
        if (kind == "aligned")
            s.orientation = Orientation::Aligned;
        else if (kind == "random")
            s.orientation = Orientation::Random;
        else
            r.fail("orientation", "expected \"aligned\", \"random\" or {\"mean_deg\", \"spread_deg\"}");
    } else if (o.is_object()) {
        JsonReader spread = r.object("orientation");
        s.orientation = Orientation::Spread;
        s.mean_deg = spread.number("mean_deg");
        s.spread_deg = spread.positive("spread_deg", /*allow_zero=*/true);
        spread.finish();
    } else {
        r.fail("orientation", "expected \"aligned\", \"random\" or {\"mean_deg\", \"spread_deg\"}");
    }
    s.material = r.string("material");
    context.require_material(r, "material", s.material);
    s.lumen_material = r.string("lumen_material", "air");
    context.require_material(r, "lumen_material", s.lumen_material);
    return std::make_unique<FibreWeb>(s, r.where() + " (fiber_web)");
}

}  // namespace folio
