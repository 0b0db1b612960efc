#include "folio/model/model_spec.h"

#include <cmath>
#include <map>
#include <sstream>

#include <unistd.h>

#include "folio/error.h"
#include "folio/material/material_library.h"
#include "folio/model/spectrum_reader.h"

namespace folio {

std::vector<Incidence> ModelSpec::incidences() const {
    std::vector<Incidence> out;
    for (double phi : phi_deg)
        for (double theta : theta_deg)
            out.push_back({theta, phi});
    return out;
}

const char* to_string(Backing b) {
    switch (b) {
    case Backing::Black:
        return "black";
    case Backing::White:
        return "white";
    default:
        return "none";
    }
}

namespace {

/// A material: its own keys, or {"library": name} (material_library.h) with any of its keys
/// overridden (k or absorption_per_um replaces the library's absorption).
Material parse_material(JsonReader& r, const std::string& name) {
    Material m;
    m.name = name;
    if (r.has("library")) {
        const std::string entry = r.string("library");
        const LibraryMaterial* lib = find_library_material(entry);
        if (!lib) {
            std::string known;
            for (const LibraryMaterial& e : material_library())
                known += (known.empty() ? "" : ", ") + e.name;
            r.fail("library", "no library material \"" + entry + "\"; the library has " + known +
                                  " (folio-sim materials lists them with their sources)");
        }
        m = lib->material;
        m.name = name;
        if (r.has("ior")) m.ior = parse_spectrum(r, "ior", "n", SpectrumValues::Positive);
    } else {
        m.ior = parse_spectrum(r, "ior", "n", SpectrumValues::Positive);
    }
    if (r.has("k") && r.has("absorption_per_um"))
        r.fail("k", "give either k or absorption_per_um, not both (absorption_per_um = 4 pi k / lambda)");
    if (r.has("k")) {
        m.k = parse_spectrum(r, "k", "k", SpectrumValues::NonNegative);
        m.absorption_per_um.reset();
    }
    if (r.has("absorption_per_um")) {
        m.absorption_per_um = parse_spectrum(r, "absorption_per_um", "a", SpectrumValues::NonNegative);
        m.k.reset();
    }
    if (r.has("density_g_cm3")) m.density_g_cm3 = r.positive("density_g_cm3");
    r.finish();
    return m;
}

/// Physical memory of this machine (bytes).
double physical_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

/// The geometry's estimated memory against what the machine has: refused before anything is
/// allocated, with the estimate and its largest part named.
void refuse_what_cannot_fit(const ModelSpec& m, std::vector<JsonReader>& components,
                            const JsonReader& sample) {
    constexpr double kUsableShare = 0.75;  // of physical memory, for the geometry
    double total = 0, largest = 0;
    size_t largest_index = 0;
    std::string largest_what;
    for (size_t i = 0; i < m.components.size(); ++i) {
        const Component::MemoryEstimate e = m.components[i]->memory_estimate(m.tile_x_um, m.tile_y_um);
        total += e.bytes;
        if (e.bytes > largest) {
            largest = e.bytes;
            largest_index = i;
            largest_what = e.what;
        }
    }
    const double budget = kUsableShare * physical_memory_bytes();
    if (!(total > budget)) return;
    std::ostringstream os;
    os.precision(3);
    os << "the sample needs an estimated " << total / 1e9 << " GB to build, most of it for "
       << m.components[largest_index]->type() << " (" << largest_what << ", " << largest / 1e9
       << " GB), more than the " << budget / 1e9 << " GB this machine can give it (" << kUsableShare * 100
       << " % of its memory); use a smaller tile_um, or fewer or larger particles";
    if (largest_index < components.size()) components[largest_index].fail("type", os.str());
    sample.fail("components", os.str());
}

}  // namespace

ModelSpec parse_model(const Json& document, const std::string& file) {
    JsonReader top(document, file, "");
    ModelSpec m;
    m.file = file;
    m.name = top.string("name", "model");

    JsonReader light = top.object("light");
    m.wavelengths_nm = light.numbers("wavelengths_nm", 1);
    if (m.wavelengths_nm.size() > static_cast<size_t>(kMaxWavelengths))
        light.fail("wavelengths_nm", "at most " + std::to_string(kMaxWavelengths) + " wavelengths");
    for (double nm : m.wavelengths_nm)
        if (!(nm >= 100 && nm <= 100000))
            light.fail("wavelengths_nm", "wavelengths must lie in [100, 100000] nm");
    m.polarization =
        parse_polarization(light.string("polarization", "unpolarized"), light.where("polarization"));
    light.finish();

    JsonReader incidence = top.object("incidence");
    m.theta_deg = incidence.numbers("theta_deg", 1);
    for (double t : m.theta_deg)
        if (!(t >= 0 && t < 90)) {
            std::ostringstream os;
            os << "incidence angles must lie in [0, 90) degrees, got " << t;
            incidence.fail("theta_deg", os.str());
        }
    m.phi_deg = incidence.has("phi_deg") ? incidence.numbers("phi_deg", 1) : std::vector<double>{0.0};
    for (double p : m.phi_deg)
        if (!(p >= 0 && p < 360)) incidence.fail("phi_deg", "azimuths must lie in [0, 360) degrees");
    incidence.finish();

    m.rays_per_incidence = top.integer("rays_per_incidence", 1, kMaxRaysPerIncidence, m.rays_per_incidence);
    m.seed = static_cast<uint64_t>(top.integer("seed", 0, int64_t(1) << 53, 1));

    if (top.has("materials")) {
        JsonReader mats = top.object("materials");
        for (auto it = mats.json().begin(); it != mats.json().end(); ++it) {
            if (it.key() == "air") mats.fail("air", "\"air\" is built in (ior 1) and cannot be redefined");
            JsonReader one = mats.object(it.key());
            m.materials[it.key()] = parse_material(one, it.key());
        }
        mats.finish();
    }

    JsonReader sample = top.object("sample");
    const std::vector<double> tile = sample.numbers("tile_um", 2);
    if (tile.size() != 2 || !(tile[0] > 0) || !(tile[1] > 0))
        sample.fail("tile_um", "expected two sizes > 0 (um)");
    m.tile_x_um = tile[0];
    m.tile_y_um = tile[1];
    const std::string backing = sample.string("backing", "none");
    if (backing == "none")
        m.backing = Backing::None;
    else if (backing == "black")
        m.backing = Backing::Black;
    else if (backing == "white")
        m.backing = Backing::White;
    else
        sample.fail("backing", "expected \"none\", \"black\" or \"white\", got \"" + backing + "\"");
    if (sample.has("basis_weight_g_m2")) m.stated_basis_weight_g_m2 = sample.positive("basis_weight_g_m2");
    if (sample.has("caliper_um")) m.stated_caliper_um = sample.positive("caliper_um");
    const ComponentContext context{m.materials};
    std::vector<JsonReader> components = sample.objects("components");
    for (size_t i = 0; i < components.size(); ++i) {
        std::shared_ptr<Component> c = parse_component(components[i], context);
        if (c->must_be_lowest()) {
            if (i != 0)
                components[i].fail("type", std::string(c->type()) + " must be the first (lowest) component");
            if (m.backing != Backing::None)
                components[i].fail("type",
                                   std::string(c->type()) + " replaces the backing: use backing \"none\"");
        }
        m.components.push_back(std::move(c));
    }
    sample.finish();
    refuse_what_cannot_fit(m, components, sample);

    if (top.has("capture")) {
        JsonReader capture = top.object("capture");
        m.capture.transmission = capture.boolean("transmission", false);
        m.capture.max_depth = static_cast<int>(capture.integer("max_depth", 0, 10, m.capture.max_depth));
        m.capture.target_rel_error = capture.positive("target_rel_error", m.capture.target_rel_error);
        if (capture.has("pilot_rays"))
            m.capture.pilot_rays = capture.integer("pilot_rays", 1, kMaxRaysPerIncidence, 1);
        if (capture.has("stop_when")) {
            const std::string stop = capture.string("stop_when");
            if (stop == "median")
                m.capture.stop_when = StopWhen::Median;
            else if (stop == "p90")
                m.capture.stop_when = StopWhen::P90;
            else if (stop != "rays")
                capture.fail("stop_when", "expected \"rays\", \"median\" or \"p90\", got \"" + stop + "\"");
        }
        if (capture.has("sampling")) {
            const std::string sampling = capture.string("sampling");
            if (sampling == "sobol")
                m.capture.sampling = Sampling::Sobol;
            else if (sampling != "random")
                capture.fail("sampling", "expected \"random\" or \"sobol\", got \"" + sampling + "\"");
        }
        if (capture.has("film_mode")) {  // parsed into its enum once, here
            const std::string mode = capture.string("film_mode");
            if (mode == "branch")
                m.capture.film_mode = optics::FilmMode::Branch;
            else if (mode != "analytic")
                capture.fail("film_mode", "expected \"analytic\" or \"branch\", got \"" + mode + "\"");
        }
        m.capture.film_tolerance = capture.positive("film_tolerance", m.capture.film_tolerance);
        m.capture.assume_isotropic = capture.boolean("assume_isotropic", false);
        if (capture.has("sides")) {
            const std::string sides = capture.string("sides");
            if (sides == "both")
                m.capture.both_sides = true;
            else if (sides != "front")
                capture.fail("sides", "expected \"front\" or \"both\", got \"" + sides + "\"");
        }
        if (m.capture.both_sides) {
            // A two-sided sheet is its four parts: reflection and transmission from each side.
            if (capture.has("transmission") && !m.capture.transmission)
                capture.fail("transmission", "sides \"both\" captures transmission from each side; "
                                             "remove \"transmission\": false");
            m.capture.transmission = true;
            if (m.backing != Backing::None)
                capture.fail("sides", std::string("sides \"both\" lights the sheet from below, through its "
                                                  "backing side: use \"backing\": \"none\" (got \"") +
                                          to_string(m.backing) + "\")");
        }
        capture.finish();
    }
    top.finish();
    // One azimuth makes an isotropic table: refuse it for a sheet that is not, unless the user
    // says to assume it.
    if (m.isotropic() && !m.capture.assume_isotropic) {
        for (size_t i = 0; i < m.components.size(); ++i) {
            const std::string why = m.components[i]->anisotropy();
            if (why.empty()) continue;
            components[i].fail(
                "type", std::string(m.components[i]->type()) + " is anisotropic (" + why +
                            ") but incidence.phi_deg has one azimuth, which writes an isotropic table; "
                            "sample phi_deg over [0, 360) (e.g. [0, 45, 90, 135, 180, 225, 270, 315]) "
                            "or set \"capture\": {\"assume_isotropic\": true}");
        }
    }
    return m;
}

ModelSpec load_model(const std::string& path) {
    return parse_model(parse_json_file(path), path);
}

Json sheet_summary(const ModelSpec& model, double caliper_um) {
    const double area = model.tile_x_um * model.tile_y_um;
    std::map<std::string, double> volume;
    bool substrate = false;
    for (const auto& c : model.components) {
        if (c->must_be_lowest()) substrate = true;
        for (const auto& [material, v] : c->material_volumes_um3())
            if (material != "air") volume[material] += v;
    }
    Json by = Json::object();
    Json missing = Json::array();
    double grams = 0;
    for (const auto& [material, v] : volume) {
        Json e = {{"volume_um3_per_um2", v / area}};
        const auto it = model.materials.find(material);
        if (it != model.materials.end() && it->second.density_g_cm3) {
            // 1 um^3/um^2 of 1 g/cm^3: 1e-6 m * 1e3 kg/m^3 = 1 g/m^2.
            const double g = v / area * *it->second.density_g_cm3;
            e["density_g_cm3"] = *it->second.density_g_cm3;
            e["g_m2"] = g;
            grams += g;
        } else {
            missing.push_back(material);
        }
        by[material] = e;
    }
    Json j = {{"caliper_um", caliper_um}, {"by_material", by}};
    Json notes = Json::array();
    if (missing.empty()) {
        j["basis_weight_g_m2"] = grams;
        j["apparent_density_g_cm3"] = caliper_um > 0 ? grams / caliper_um : 0.0;
    } else {
        j["basis_weight_g_m2"] = nullptr;
        j["missing_density"] = missing;
        notes.push_back("no density_g_cm3 for some materials: the basis weight is unknown");
    }
    if (substrate) notes.push_back("the halfspace is a substrate, not part of the sheet: it is not weighed");
    const auto compare = [&](const char* key, const std::optional<double>& stated, double actual,
                             const char* what) {
        if (!stated) return;
        j[std::string("stated_") + key] = *stated;
        if (std::fabs(actual - *stated) > 0.1 * *stated) {
            std::ostringstream os;
            os.precision(4);
            os << "the microstructure's " << what << " (" << actual << ") differs from the stated " << *stated
               << " by more than 10 %";
            notes.push_back(os.str());
        }
    };
    compare("caliper_um", model.stated_caliper_um, caliper_um, "caliper in um");
    if (missing.empty())
        compare("basis_weight_g_m2", model.stated_basis_weight_g_m2, grams, "basis weight in g/m2");
    else if (model.stated_basis_weight_g_m2)
        j["stated_basis_weight_g_m2"] = *model.stated_basis_weight_g_m2;
    j["notes"] = notes;
    return j;
}

}  // namespace folio
