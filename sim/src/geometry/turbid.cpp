// Component "turbid": a homogenised scattering slab over the whole tile -- the bulk of a sheet as
// a turbid medium (radiative transfer) instead of explicit cell walls. Scattering coefficient
// mu_s, absorption coefficient mu_a (each per mm, constant or spectral), a Henyey-Greenstein
// phase function of asymmetry g, and a refractive index (its own "ior", or a model material's
// index and absorption). Its top and bottom are Fresnel interfaces to what lies above and below
// (none when the neighbours share its index). The slab holds nothing else, so the tracer finds
// its boundary analytically (Medium::is_slab) and queries the scene only when a free path
// reaches it.
#include <cmath>
#include <optional>

#include "folio/error.h"
#include "folio/geometry/component.h"
#include "folio/model/spectrum_reader.h"

namespace folio {

namespace {

class Turbid final : public Component {
  public:
    Turbid(Material medium, double thickness_um, std::optional<std::string> solid, double solid_fraction,
           std::string where)
        : m_medium(std::move(medium)), m_thickness(thickness_um), m_solid(std::move(solid)),
          m_solid_fraction(solid_fraction), m_where(std::move(where)) {}
    const char* type() const override { return "turbid"; }

    double build(SceneBuilder& scene, double z_base, uint64_t) override {
        m_area = scene.tile_x_um() * scene.tile_y_um();
        const int32_t slab = scene.add_medium(m_medium, m_where);
        Medium& m = scene.medium_at(slab);
        m.slab_bottom_um = z_base;
        m.slab_top_um = z_base + m_thickness;
        scene.add_full_plane(z_base, SceneBuilder::kAir, slab, m_where);
        scene.add_full_plane(z_base + m_thickness, slab, SceneBuilder::kAir, m_where);
        return z_base + m_thickness;
    }

    Json realised() const override { return {{"thickness_um", m_thickness}}; }

    /// With "material": the slab is that material at solid_fraction of its volume (the rest
    /// pores), for the sheet's basis weight.
    std::map<std::string, double> material_volumes_um3() const override {
        if (!m_solid) return {};
        return {{*m_solid, m_solid_fraction * m_thickness * m_area}};
    }

  private:
    Material m_medium;
    double m_thickness;
    std::optional<std::string> m_solid;
    double m_solid_fraction;
    std::string m_where;
    double m_area = 0;
};

/// Checks each value of a spectral g lies in (-1, 1): HG is a phase function only there.
void require_asymmetry(JsonReader& r, const SpectralCurve& g) {
    if (!(g.min_value() > -1) || !(g.max_value() < 1))
        r.fail("g", "the Henyey-Greenstein asymmetry must lie in (-1, 1) (|g| = 1 does not scatter)");
}

}  // namespace

std::unique_ptr<Component> parse_turbid(JsonReader& r, const ComponentContext& context) {
    const std::string where = r.where() + " (turbid)";
    const double thickness = r.positive("thickness_um");
    constexpr double kPerMmAsPerUm = 1e-3;
    Material m;
    m.name = "turbid:" + r.path();
    std::optional<std::string> solid;
    double solid_fraction = 1.0;
    if (r.has("material")) {
        if (r.has("ior"))
            r.fail("ior", "give \"ior\" or \"material\" (whose index the slab takes), not both");
        solid = r.string("material");
        context.require_material(r, "material", *solid);
        if (*solid != "air") {
            const Material& base = context.materials.at(*solid);
            m.ior = base.ior;
            m.k = base.k;
            m.absorption_per_um = base.absorption_per_um;
        }
        solid_fraction = r.positive("solid_fraction", 1.0);
        if (solid_fraction > 1) r.fail("solid_fraction", "expected a fraction in (0, 1]");
    } else {
        if (r.has("solid_fraction")) r.fail("solid_fraction", "only with \"material\" (what the solid is)");
        m.ior = r.has("ior") ? parse_spectrum(r, "ior", "n", SpectrumValues::Positive) : SpectralCurve(1.0);
    }
    m.scattering_per_um =
        parse_spectrum(r, "mu_s_per_mm", "mu_s", SpectrumValues::NonNegative).scaled(kPerMmAsPerUm);
    if (r.has("mu_a_per_mm")) {
        const SpectralCurve mu_a =
            parse_spectrum(r, "mu_a_per_mm", "mu_a", SpectrumValues::NonNegative).scaled(kPerMmAsPerUm);
        if (m.k || m.absorption_per_um)
            r.fail("mu_a_per_mm",
                   "the material \"" + *solid +
                       "\" absorbs already: give its absorption there, or mu_a_per_mm with \"ior\"");
        m.absorption_per_um = mu_a;
    }
    m.hg_g = r.has("g") ? parse_spectrum(r, "g", "g", SpectrumValues::Any) : SpectralCurve(0.0);
    require_asymmetry(r, *m.hg_g);
    return std::make_unique<Turbid>(std::move(m), thickness, solid, solid_fraction, where);
}

}  // namespace folio
