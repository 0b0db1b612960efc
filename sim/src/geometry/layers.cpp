// Component "layers": uniform flat cell-wall/air layers over the whole tile (Scallan-Borch).
#include <sstream>

#include "folio/geometry/component.h"
#include "folio/geometry/layer_stack.h"

namespace folio {

namespace {

class Layers final : public Component {
  public:
    Layers(int64_t count, std::string material, double thickness_um, double gap_um, std::string where)
        : m_count(count), m_material(std::move(material)), m_where(std::move(where)) {
        m_stack.thickness_um = thickness_um;
        m_stack.gap_um = gap_um;
    }
    const char* type() const override { return "layers"; }

    double build(SceneBuilder& scene, double z_base, uint64_t) override {
        m_stack.material = scene.medium(m_material);
        for (int64_t k = 0; k < m_count; ++k) {
            scene.add_full_plane(m_stack.bottom(z_base, k), SceneBuilder::kAir, m_stack.material, m_where);
            scene.add_full_plane(m_stack.top(z_base, k), m_stack.material, SceneBuilder::kAir, m_where);
        }
        return z_base + m_stack.height(m_count);
    }

    Json realised() const override { return {{"layers", m_count}}; }

  private:
    int64_t m_count;
    std::string m_material, m_where;
    LayerStackSpec m_stack;
};

}  // namespace

std::unique_ptr<Component> parse_layers(JsonReader& r, const ComponentContext& context) {
    const int64_t count = r.integer("count", 0, 100000);
    const std::string material = r.string("material");
    context.require_material(r, "material", material);
    const double thickness = r.positive("thickness_um");
    const double gap = r.positive("gap_um", 0.0, /*allow_zero=*/true);
    return std::make_unique<Layers>(count, material, thickness, gap, r.where() + " (layers)");
}

}  // namespace folio
