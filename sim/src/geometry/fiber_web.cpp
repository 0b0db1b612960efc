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
#include "folio/transport/rng.h"

namespace folio {

namespace {

using Orientation = FiberOrientation;
using WebSpec = FiberWebSpec;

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
        const double a = F.half_thickness_at(x, y), b = G.half_thickness_at(x, y);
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
    const int ns = std::max(4, static_cast<int>(std::ceil(4 * F.half_length / F.a)));
    constexpr int kNl = 16;
    for (int i = 0; i <= ns; ++i)
        for (int j = 0; j <= kNl; ++j)
            consider(-F.half_length + 2 * F.half_length * i / ns, -F.a + 2 * F.a * j / kNl);
    if (best < 0) return -1;
    // Refine by compass search: move to a better neighbour at the current step, halve the step
    // when none is better, until it is a millionth of the cross-section.
    double hs = 2 * F.half_length / ns, hl = 2 * F.a / kNl;
    for (int it = 0; it < 2000 && (hs > 1e-6 * F.a || hl > 1e-6 * F.a); ++it) {
        const double before = best, s0 = best_s, l0 = best_l;
        for (int i = -1; i <= 1; ++i)
            for (int j = -1; j <= 1; ++j)
                if (i != 0 || j != 0)
                    consider(std::clamp(s0 + i * hs, -F.half_length, F.half_length), std::clamp(l0 + j * hl, -F.a, F.a));
        if (!(best > before)) {
            hs *= 0.5;
            hl *= 0.5;
        }
    }
    return best;
}

}  // namespace

double fiber_contact_height(const EllipticCylinder& F, const EllipticCylinder& G) {
    // Over both footprints, so a small common region near either fibre's end is not missed.
    return std::max(contact_height_over(F, G), contact_height_over(G, F));
}


std::vector<EllipticCylinder> place_fiber_web(const FiberWebSpec& s, double tile_x, double tile_y,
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
    Rng rng(seed, 0xF1B3);
    double shift_x = 0, shift_y = 0;
    // Spatial hash of placed fibres (with their periodic images) in cells of a fibre's reach.
    const int64_t nx = std::max<int64_t>(1, static_cast<int64_t>(W / reach));
    const int64_t ny = std::max<int64_t>(1, static_cast<int64_t>(H / reach));
    std::vector<std::vector<uint32_t>> cells(static_cast<size_t>(nx * ny));
    std::vector<EllipticCylinder> placed;
    const auto cell_index = [&](double x, double y) {
        const int64_t ix =
            ((static_cast<int64_t>(std::floor(x / (W / static_cast<double>(nx)))) % nx) + nx) % nx;
        const int64_t iy =
            ((static_cast<int64_t>(std::floor(y / (H / static_cast<double>(ny)))) % ny) + ny) % ny;
        return std::pair<int64_t, int64_t>{ix, iy};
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
            // Drop: rest on the highest contact among fibres whose cells are near.
            double z = z_base + b;
            const auto [cx, cy] = cell_index(F.centre.x, F.centre.y);
            int64_t near[9];
            int near_count = 0; // the 3 x 3 neighbouring cells, each once on a narrow grid
            for (int64_t dy = -1; dy <= 1; ++dy)
                for (int64_t dx = -1; dx <= 1; ++dx) {
                    const int64_t cell = (((cy + dy) % ny + ny) % ny) * nx + ((cx + dx) % nx + nx) % nx;
                    if (std::find(near, near + near_count, cell) == near + near_count)
                        near[near_count++] = cell;
                }
            for (int n = 0; n < near_count; ++n) {
                for (uint32_t g : cells[static_cast<size_t>(near[n])]) {
                    for (int sx = -1; sx <= 1; ++sx)
                        for (int sy = -1; sy <= 1; ++sy) {
                            EllipticCylinder G = placed[g];
                            G.centre = G.centre + Vec3{sx * W, sy * H, 0};
                            const double c = fiber_contact_height(F, G);
                            if (c >= 0) z = std::max(z, G.centre.z + c * (1 + 1e-9) + 1e-9 * b);
                        }
                }
            }
            F.centre.z = z;
            const auto [px, py] = cell_index(F.centre.x, F.centre.y);
            cells[static_cast<size_t>(py * nx + px)].push_back(static_cast<uint32_t>(placed.size()));
            placed.push_back(F);
        }
        shift_y = rng.uniform() * s.outer_d;
        shift_x = rng.uniform() * s.length_um;
    }
    return placed;
}

namespace {

class FiberWeb final : public Component {
  public:
    FiberWeb(WebSpec s, std::string where) : m_s(std::move(s)), m_where(std::move(where)) {}
    const char* type() const override { return "fiber_web"; }

    double build(SceneBuilder& scene, double z_base, uint64_t seed) override {
        const double W = scene.tile_x_um(), H = scene.tile_y_um();
        const double a = 0.5 * m_s.outer_d, h = 0.5 * m_s.length_um;
        const std::vector<EllipticCylinder> placed = place_fiber_web(m_s, W, H, z_base, seed, m_where);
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
                    const Vec3 u = w.axis();
                    const double ex = std::fabs(u.x) * h + std::fabs(u.y) * a,
                                 ey = std::fabs(u.y) * h + std::fabs(u.x) * a;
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
        const int32_t wall_medium = scene.medium(m_s.material),
                      lumen_medium = scene.medium(m_s.lumen_material);
        scene.add_geometry(fibre_geometry(std::move(fibres), wall_medium, lumen_medium, SceneBuilder::kAir));
        m_placed = placed;
        return z_top;
    }

    Json realised() const override {
        double mean_cos2 = 0;
        for (const EllipticCylinder& c : m_placed)
            mean_cos2 += std::cos(2 * c.angle_rad);
        return {
            {"fibers", m_fibres},
            {"height_um", m_height},
            {"orientation_order", m_placed.empty() ? 0.0 : mean_cos2 / static_cast<double>(m_placed.size())}};
    }
    const std::vector<EllipticCylinder>& placed() const { return m_placed; }

  private:
    WebSpec m_s;
    std::string m_where;
    double m_height = 0;
    size_t m_fibres = 0;
    std::vector<EllipticCylinder> m_placed;
};

} // namespace

std::unique_ptr<Component> parse_fiber_web(JsonReader& r, const ComponentContext& context) {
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
    return std::make_unique<FiberWeb>(s, r.where() + " (fiber_web)");
}

} // namespace folio
