#include "folio/render/render_scene.h"

#include <map>
#include <sstream>

#include "folio/error.h"
#include "folio/render/image.h"

namespace folio::render {

TableBinding parse_binding(const std::string& arg) {
    const size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
        throw Error("--bind " + arg + ": expected MATERIAL=TABLE.gbrdf[,INKED.gbrdf,COVERAGE.png]");
    TableBinding b;
    b.material = arg.substr(0, eq);
    std::vector<std::string> parts;
    std::stringstream rest(arg.substr(eq + 1));
    for (std::string part; std::getline(rest, part, ',');) parts.push_back(part);
    if (parts.empty() || parts.size() > 3 || parts[0].empty())
        throw Error("--bind " + arg + ": expected one to three files after '=' (TABLE.gbrdf[,INKED.gbrdf,COVERAGE.png])");
    b.paper = parts[0];
    if (parts.size() > 1) b.inked = parts[1];
    if (parts.size() > 2) b.coverage = parts[2];
    if (parts.size() == 3 && b.inked.empty()) throw Error("--bind " + arg + ": a coverage image needs an inked table");
    return b;
}

RenderScene::RenderScene(SceneDesc desc, const RenderSceneOptions& options) : m_desc(std::move(desc)) {
    // Tables: only the bound ones are read.
    std::map<std::string, std::shared_ptr<const BrdfTable>> tables;
    const auto table = [&](const std::string& path) {
        auto it = tables.find(path);
        if (it != tables.end()) return it->second;
        auto t = std::make_shared<const BrdfTable>(BrdfTable::load(path));
        tables[path] = t;
        m_loaded_tables.push_back(path);
        return t;
    };
    struct Bound { std::shared_ptr<const BrdfTable> paper, inked; std::shared_ptr<const Texture> coverage; };
    std::map<int, Bound> bound;
    std::vector<double> wavelengths;
    std::string wavelengths_from;
    std::vector<TableBinding> bindings = options.bindings;
    for (const MaterialDesc& d : m_desc.materials) {
        if (d.default_binding.empty() || !options.default_bindings) continue;
        bool overridden = false;
        for (const TableBinding& b : bindings) overridden = overridden || b.material == d.name;
        if (overridden) continue;
        TableBinding b;
        b.material = d.name;
        b.paper = d.default_binding[0];
        if (d.default_binding.size() > 1) b.inked = d.default_binding[1];
        if (d.default_binding.size() > 2) b.coverage = d.default_binding[2];
        bindings.push_back(b);
    }
    for (const TableBinding& b : bindings) {
        const int m = m_desc.find_material(b.material);
        if (m < 0) {
            std::string names;
            for (const MaterialDesc& d : m_desc.materials) names += (names.empty() ? "" : ", ") + ("\"" + d.name + "\"");
            throw Error(m_desc.source + ": --bind " + b.material + ": no material of that name (the scene has " +
                        (names.empty() ? std::string("none") : names) + ")");
        }
        Bound x;
        x.paper = table(b.paper);
        if (!b.inked.empty()) x.inked = table(b.inked);
        if (!b.coverage.empty()) {
            Texels t = read_8bit_image(b.coverage);
            x.coverage = std::make_shared<const Texture>(t.width, t.height, std::move(t.rgba), false);
        }
        for (const auto& [t, path] : {std::pair{x.paper, b.paper}, std::pair{x.inked, b.inked}}) {
            if (!t) continue;
            const std::vector<double>& wl = t->data().wavelengths_nm;
            if (wavelengths_from.empty()) { wavelengths = wl; wavelengths_from = path; }
            else if (wl != wavelengths)
                throw Error(path + ": its wavelengths differ from those of " + wavelengths_from +
                            " (every bound table must share one wavelength list)");
        }
        bound[m] = x;
    }

    std::string why;
    if (!wavelengths.empty() && ColorSystem::can_carry_colour(wavelengths, &why)) {
        m_colour = ColorSystem::spectral(wavelengths);
        m_colour_note = "spectral: " + std::to_string(wavelengths.size()) + " wavelengths of " + wavelengths_from;
    } else {
        m_colour = ColorSystem::rgb();
        m_colour_note = wavelengths.empty() ? "RGB: no table bound"
                                            : "RGB: tables rendered grey (" + why + ")";
    }

    for (size_t m = 0; m < m_desc.materials.size(); ++m) {
        auto it = bound.find(static_cast<int>(m));
        if (it != bound.end())
            m_materials.push_back(std::make_unique<TableMaterial>(it->second.paper, it->second.inked, it->second.coverage,
                                                                  m_colour, options.cosine_table_sampling));
        else
            m_materials.push_back(std::make_unique<MetallicRoughnessMaterial>(m_desc.materials[m], m_desc, m_colour));
    }
    MaterialDesc grey;
    grey.name = "(default)";
    grey.base_color = {0.8, 0.8, 0.8};
    grey.metallic = 0;
    grey.roughness = 1;
    m_materials.push_back(std::make_unique<MetallicRoughnessMaterial>(grey, m_desc, m_colour));

    if (!options.environment_exr.empty()) {
        m_desc.environment = EnvironmentDesc{};
        m_desc.environment.exr_path = options.environment_exr;
        m_desc.environment.strength = options.environment_strength;
    }
    m_accel = std::make_unique<Accel>(m_desc);
    m_environment = Environment::create(m_desc.environment, m_colour);
    m_lights = std::make_unique<LightSet>(m_desc, m_colour, *m_accel, m_environment.get());
}

const Material& RenderScene::material_of_mesh(int mesh) const {
    const int m = m_desc.meshes[static_cast<size_t>(mesh)].material;
    return *m_materials[m < 0 ? m_materials.size() - 1 : static_cast<size_t>(m)];
}

}  // namespace folio::render
