#include <map>

#include "folio/error.h"
#include "folio/geometry/component.h"

namespace folio {

// One entry per component type; each parser lives beside its builder.
std::unique_ptr<Component> parse_layers(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_formation(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_halfspace(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_spheres(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_coating(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_fibre_web(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_ink(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_film(JsonReader&, const ComponentContext&);
std::unique_ptr<Component> parse_turbid(JsonReader&, const ComponentContext&);

namespace {
const std::map<std::string, ComponentParser>& parsers() {
    static const std::map<std::string, ComponentParser> table = {
        {"layers", parse_layers},   {"formation", parse_formation}, {"halfspace", parse_halfspace},
        {"spheres", parse_spheres}, {"coating", parse_coating},     {"fiber_web", parse_fibre_web},
        {"ink", parse_ink},         {"film", parse_film},           {"turbid", parse_turbid},
    };
    return table;
}
}  // namespace

void ComponentContext::require_material(JsonReader& reader, const std::string& key,
                                        const std::string& name) const {
    if (name != "air" && !materials.count(name))
        reader.fail(key, "no material named '" + name + "' in materials");
}

std::unique_ptr<Component> parse_component(JsonReader& reader, const ComponentContext& context) {
    const std::string type = reader.string("type");
    const auto it = parsers().find(type);
    if (it == parsers().end()) {
        std::string known;
        for (const auto& [name, parser] : parsers())
            known += (known.empty() ? "" : ", ") + name;
        reader.fail("type", "unknown component type '" + type + "' (known: " + known + ")");
    }
    std::unique_ptr<Component> component = it->second(reader, context);
    reader.finish();
    return component;
}

}  // namespace folio
