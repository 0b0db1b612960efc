#include "folio/render/render_scene.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "folio/error.h"
#include "folio/fit/fit_json.h"
#include "folio/lobes/fit_model.h"
#include "folio/render/image.h"
#include "folio/table_bsdf.h"

namespace folio::render {

TableBinding parse_binding(const std::string& arg, bool fit, bool back) {
    const std::string flag = fit ? "--fit " : back ? "--bind-back " : "--bind ";
    const std::string shape =
        fit ? "FIT.json[,INKED.fit.json,COVERAGE.png]" : "TABLE.gbrdf[,INKED.gbrdf,COVERAGE.png]";
    const size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
        throw Error(flag + arg + ": expected MATERIAL=" + shape);
    TableBinding b;
    b.fit = fit;
    b.back = back;
    b.material = arg.substr(0, eq);
    std::vector<std::string> parts;
    std::stringstream rest(arg.substr(eq + 1));
    for (std::string part; std::getline(rest, part, ',');)
        parts.push_back(part);
    if (parts.empty() || parts.size() > 3 || parts[0].empty())
        throw Error(flag + arg + ": expected one to three files after '=' (" + shape + ")");
    b.paper = parts[0];
    if (parts.size() > 1) b.inked = parts[1];
    if (parts.size() > 2) b.coverage = parts[2];
    if (parts.size() == 3 && b.inked.empty())
        throw Error(flag + arg + ": a coverage image needs an inked table");
    return b;
}

RenderScene::RenderScene(SceneDesc desc, const RenderSceneOptions& options) : m_desc(std::move(desc)) {
    // Tables and fits: only the bound ones are read.
    // Each file's BSDF seen from the front and from the back.
    struct Sides {
        std::shared_ptr<const Bsdf> front, back;
    };
    std::map<std::string, Sides> loaded;
    std::map<const Bsdf*, std::vector<double>> wavelengths_of;
    const auto load = [&](const std::string& path, bool fit) -> Sides {
        auto it = loaded.find(path);
        if (it != loaded.end()) return it->second;
        std::shared_ptr<const Bsdf> t, t_back;
        if (fit) {
            LobeParams p = fit::read_fit(path);
            auto m = std::make_shared<const FitModel>(std::move(p));
            wavelengths_of[m.get()] = m->params().wavelengths_nm;
            t = m;
        } else {
            // The lookup a renderer bakes (baked_table.h, the reciprocal one), baked or, under
            // exact_table_lookup, itself: the same BRDF either way.
            auto b = std::make_shared<const BrdfTable>(BrdfTable::load(path, kBakedLookup));
            // A table of s or p light is not a BRDF of the sheet: it is not reciprocal (light
            // arriving from wo would not be s or p with respect to wi's plane), and a renderer's
            // light is unpolarised.
            const Polarization pol = b->data().polarization;
            if (pol != Polarization::Unpolarized)
                throw Error(path + ": the table was simulated with " + to_string(pol) +
                            "-polarised light (light.polarization \"" + to_string(pol) +
                            "\"), which is not reciprocal and cannot be rendered; simulate the model with "
                            "\"polarization\": \"unpolarized\" for rendering");
            if (options.exact_table_lookup) {
                t = std::make_shared<const TableBsdf>(b);
                if (b->back())  // shares ownership of the table that holds it
                    t_back =
                        std::make_shared<const TableBsdf>(std::shared_ptr<const BrdfTable>(b, b->back()));
            } else {
                // The bake of both sides (baked_table.h); the back's TableBsdf shares the front's.
                auto baked = std::make_shared<const BakedTable>(b);
                m_table_bake_seconds += baked->bake_seconds();
                m_table_bake_bytes += baked->bytes();
                t = std::make_shared<const TableBsdf>(baked, baked.get());
                if (baked->back()) t_back = std::make_shared<const TableBsdf>(baked, baked->back());
            }
            wavelengths_of[t.get()] = b->data().wavelengths_nm;
            if (b->back()) m_two_sided_tables.push_back(path);
            if (b->data().has_transmission) ++m_transmitting_tables;
        }
        const Sides sides{t, t_back ? t_back : t};
        loaded[path] = sides;
        m_loaded_tables.push_back(path);
        return sides;
    };
    struct Bound {
        SheetSide front, back;
        bool fit = false;
        bool back_bound = false;
    };
    std::map<int, Bound> bound;
    std::vector<double> wavelengths;
    std::string wavelengths_from;
    std::vector<TableBinding> bindings = options.bindings;
    for (const MaterialDesc& d : m_desc.materials) {
        if (d.default_binding.empty() || !options.default_bindings) continue;
        // A binding on the command line replaces the scene's for that side of the material (a
        // front one both sides: the scene's back print belongs to the scene's sheet).
        bool front_given = false, back_given = false;
        for (const TableBinding& b : options.bindings)
            if (b.material == d.name) (b.back ? back_given : front_given) = true;
        TableBinding b;
        b.material = d.name;
        if (!front_given) {
            b.paper = d.default_binding[0];
            if (d.default_binding.size() > 1) b.inked = d.default_binding[1];
            if (d.default_binding.size() > 2) b.coverage = d.default_binding[2];
            bindings.push_back(b);
        }
        if (d.default_back_binding.empty() || back_given || front_given) continue;
        b.back = true;
        b.paper = d.default_back_binding[0];
        b.inked = d.default_back_binding.size() > 1 ? d.default_back_binding[1] : "";
        b.coverage = d.default_back_binding.size() > 2 ? d.default_back_binding[2] : "";
        bindings.push_back(b);
    }
    // Fronts first: a back binding completes the material its front binding made.
    std::stable_partition(bindings.begin(), bindings.end(), [](const TableBinding& b) { return !b.back; });
    for (const TableBinding& b : bindings) {
        const int m = m_desc.find_material(b.material);
        if (m < 0) {
            std::string names;
            for (const MaterialDesc& d : m_desc.materials)
                names += (names.empty() ? "" : ", ") + ("\"" + d.name + "\"");
            throw Error(m_desc.source + ": --bind " + b.material +
                        ": no material of that name (the scene has " +
                        (names.empty() ? std::string("none") : names) + ")");
        }
        const std::string flag = b.fit ? "--fit " : b.back ? "--bind-back " : "--bind ";
        const Sides paper = load(b.paper, b.fit);
        SheetSide side;
        // A back binding shows each table's front: the sheet turned over, printed on top.
        side.paper = paper.front;
        Sides inked;
        if (!b.inked.empty()) {
            inked = load(b.inked, b.fit);
            side.inked = inked.front;
            side.inked_from_behind = inked.back;
        }
        if (!b.coverage.empty()) {
            Texels t = read_8bit_image(b.coverage);
            side.coverage = std::make_shared<const Texture>(t.width, t.height, std::move(t.rgba), false);
        }
        for (const auto& [t, path] : {std::pair{paper.front, b.paper}, std::pair{inked.front, b.inked}}) {
            if (!t) continue;
            const std::vector<double>& wl = wavelengths_of[t.get()];
            if (wavelengths_from.empty()) {
                wavelengths = wl;
                wavelengths_from = path;
            } else if (wl != wavelengths)
                throw Error(path + ": its wavelengths differ from those of " + wavelengths_from +
                            " (every bound table and fit must share one wavelength list)");
        }
        if (b.back) {
            auto it = bound.find(m);
            if (it == bound.end())
                throw Error(m_desc.source + ": " + flag + b.material +
                            ": the material's front is not bound (give --bind " + b.material +
                            "=... as well)");
            if (it->second.back_bound)
                throw Error(m_desc.source + ": material \"" + b.material + "\" has its back bound twice");
            it->second.back = side;
            it->second.back_bound = true;
            continue;
        }
        if (bound.count(m))
            throw Error(m_desc.source + ": material \"" + b.material +
                        "\" is bound twice (--bind and --fit name one material once)");
        Bound x;
        x.fit = b.fit;
        x.front = side;
        // Unless a back binding says otherwise, the back is the same sheet seen from below,
        // unprinted.
        x.back.paper = paper.back;
        bound[m] = x;
    }

    std::string why;
    if (wavelengths.empty() && !options.wavelengths_nm.empty()) {
        wavelengths = options.wavelengths_nm;
        wavelengths_from = "the options";
    }
    if (!wavelengths.empty() && ColorSystem::can_carry_colour(wavelengths, &why)) {
        m_colour = ColorSystem::spectral(wavelengths);
        m_colour_note =
            "spectral: " + std::to_string(wavelengths.size()) + " wavelengths of " + wavelengths_from;
    } else {
        m_colour = ColorSystem::rgb();
        m_colour_note =
            wavelengths.empty() ? "RGB: no table bound" : "RGB: tables rendered grey (" + why + ")";
    }

    for (size_t m = 0; m < m_desc.materials.size(); ++m) {
        auto it = bound.find(static_cast<int>(m));
        if (it != bound.end()) {
            m_materials.push_back(std::make_unique<SheetMaterial>(it->second.front, it->second.back, m_colour,
                                                                  options.cosine_table_sampling));
            ++(it->second.fit ? m_fit_materials : m_table_materials);
        } else
            m_materials.push_back(
                std::make_unique<MetallicRoughnessMaterial>(m_desc.materials[m], m_desc, m_colour));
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
