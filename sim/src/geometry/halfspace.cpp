// Component "halfspace": a semi-infinite substrate below everything. Light that enters it never
// returns and is counted as transmitted.
#include "folio/geometry/component.h"

namespace folio {

namespace {

class Halfspace final : public Component {
  public:
    explicit Halfspace(std::string material) : m_material(std::move(material)) {}
    const char* type() const override { return "halfspace"; }
    bool must_be_lowest() const override { return true; }
    double build(SceneBuilder& scene, double z_base, uint64_t) override {
        scene.set_floor_medium(scene.medium(m_material));
        return z_base;
    }

  private:
    std::string m_material;
};

}  // namespace

std::unique_ptr<Component> parse_halfspace(JsonReader& r, const ComponentContext& context) {
    const std::string material = r.string("material");
    context.require_material(r, "material", material);
    return std::make_unique<Halfspace>(material);
}

}  // namespace folio
