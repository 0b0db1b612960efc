// folio-table: inspect, evaluate, slice, check and merge .gbrdf tables (docs/tools.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "folio/baked_table.h"
#include "folio/brdf_table.h"
#include "folio/error.h"
#include "folio/log_quantizer.h"
#include "folio/output_file.h"
#include "folio/quantiles.h"
#include "folio/rgl/rgl_export.h"
#include "folio/run/shard.h"
#include "folio/table_check.h"
#include "folio/table_merge.h"
#include "folio/tool_main.h"

#ifndef FOLIO_VERSION
#define FOLIO_VERSION "0"
#endif

using Json = nlohmann::json;

namespace {

/// "theta,phi" in degrees; theta in (90, 180] is below the sheet (the back's side).
folio::Vec3 parse_direction(const std::string& text, const std::string& flag) {
    double theta = 0, phi = 0;
    char comma = 0;
    std::istringstream in(text);
    if (!(in >> theta >> comma >> phi) || comma != ',' || !(in >> std::ws).eof())
        throw folio::Error(flag + ": expected THETA,PHI in degrees, got '" + text + "'");
    if (!(theta >= 0 && theta <= 180) || theta == 90 || !std::isfinite(phi))
        throw folio::Error(flag +
                           ": theta must lie in [0, 90) (above the sheet) or (90, 180] (below it) degrees; "
                           "directions point away from the sheet");
    return folio::direction_deg(theta, phi);
}

/// What the table holds for light from wi leaving towards wo, or an error naming what is missing.
void require_part(const folio::BrdfTable& table, const std::string& path, const folio::Vec3& wi,
                  const folio::Vec3& wo) {
    const folio::BrdfTable* side = wi.z > 0 ? &table : table.back();
    if (!side)
        throw folio::Error(path + ": --wi below the sheet (theta > 90) needs a two-sided table "
                                  "(capture.sides \"both\"); this one has only the front");
    if ((wi.z > 0) != (wo.z > 0) && !side->data().has_transmission)
        throw folio::Error(path + ": --wo on the other side of the sheet needs a transmission dome "
                                  "(capture.transmission true)");
}

/// The relative standard error of an incidence's reflection facets (stderr / value over every
/// facet and wavelength it reached): its median and 90th percentile.
using FacetErrors = folio::MedianP90;
std::vector<FacetErrors> facet_errors(const folio::TableData& d) {
    const size_t w = d.wavelengths_nm.size();
    std::vector<std::vector<double>> rel(d.incidences.size());
    const folio::TaggedDome& dome = d.reflection;
    for (size_t e = 0; e < dome.entries(); ++e)
        for (size_t l = 0; l < w; ++l) {
            const double v = dome.value[e * w + l];
            if (v > 0) rel[dome.tag[e]].push_back(dome.stderr_[e * w + l] / v);
        }
    std::vector<FacetErrors> out(rel.size());
    for (size_t k = 0; k < rel.size(); ++k)
        out[k] = folio::median_and_p90(std::move(rel[k]));
    return out;
}

/// One side's incidences for `info`.
Json incidences_json(const folio::TableData& d) {
    Json incs = Json::array();
    const std::vector<FacetErrors> errors = facet_errors(d);
    for (size_t k = 0; k < d.incidences.size(); ++k) {
        const folio::TableIncidence& inc = d.incidences[k];
        incs.push_back({{"theta_deg", inc.theta_deg},
                        {"phi_deg", inc.phi_deg},
                        {"rays", inc.rays},
                        {"albedo", inc.albedo},
                        {"albedo_stderr", inc.albedo_stderr},
                        {"transmittance", inc.transmittance},
                        {"transmittance_stderr", inc.transmittance_stderr},
                        {"facet_rel_stderr_median", errors[k].median},
                        {"facet_rel_stderr_p90", errors[k].p90}});
    }
    return incs;
}

void print_incidences(const folio::TableData& d) {
    const std::vector<FacetErrors> errors = facet_errors(d);
    for (size_t k = 0; k < d.incidences.size(); ++k) {
        const folio::TableIncidence& inc = d.incidences[k];
        std::printf("  theta %5.1f phi %5.1f  facet error median %.1f %% (90th percentile %.1f %%)  albedo",
                    inc.theta_deg, inc.phi_deg, 100 * errors[k].median, 100 * errors[k].p90);
        for (size_t l = 0; l < inc.albedo.size(); ++l)
            std::printf(" %.4f+-%.4f", inc.albedo[l], inc.albedo_stderr[l]);
        if (d.has_transmission) {
            std::printf("  transmittance");
            for (size_t l = 0; l < inc.transmittance.size(); ++l)
                std::printf(" %.4f+-%.4f", inc.transmittance[l], inc.transmittance_stderr[l]);
        }
        std::printf("  (%llu rays)\n", static_cast<unsigned long long>(inc.rays));
    }
}

size_t file_size(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    return in ? static_cast<size_t>(in.tellg()) : 0;
}

/// The channel names of an RGL file: its wavelengths, or R, G, B.
std::vector<std::string> rgl_channels(const folio::RglBsdf& f) {
    if (f.rgb()) return {"R", "G", "B"};
    std::vector<std::string> names;
    for (double nm : f.wavelengths_nm()) {
        char b[32];
        std::snprintf(b, sizeof b, "%.1f nm", nm);
        names.emplace_back(b);
    }
    return names;
}

int rgl_info(const std::string& path, bool json) {
    const folio::TensorFile file = folio::TensorFile::read(path);
    const folio::RglBsdf bsdf(file, path);
    Json fields = Json::object();
    for (const folio::TensorField& f : file.fields())
        fields[f.name] = {{"dtype", folio::to_string(f.type)}, {"shape", f.shape}};
    Json j{{"format", "rgl-bsdf"},
           {"description", bsdf.description()},
           {"isotropic", bsdf.isotropic()},
           {"rgb", bsdf.rgb()},
           {"jacobian", bsdf.jacobian()},
           {"wavelengths_nm", bsdf.wavelengths_nm()},
           {"theta_i_count", bsdf.theta_i_rad().size()},
           {"phi_i_count", bsdf.phi_i_rad().size()},
           {"resolution", bsdf.resolution()},
           {"bytes", file_size(path)},
           {"fields", fields}};
    if (json) {
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::cout << path << ": RGL measured BSDF, " << j["bytes"] << " bytes: " << bsdf.description() << "\n"
              << "  " << (bsdf.rgb() ? "RGB" : std::to_string(bsdf.wavelengths_nm().size()) + " wavelengths")
              << ", " << (bsdf.isotropic() ? "isotropic" : "anisotropic") << ", " << bsdf.theta_i_rad().size()
              << " theta_i x " << bsdf.phi_i_rad().size() << " phi_i incidences, " << bsdf.resolution()
              << " x " << bsdf.resolution() << " grids, jacobian " << bsdf.jacobian() << "\n";
    for (const folio::TensorField& f : file.fields()) {
        std::cout << "  " << f.name << ": " << folio::to_string(f.type) << " [";
        for (size_t k = 0; k < f.shape.size(); ++k)
            std::cout << (k ? ", " : "") << f.shape[k];
        std::cout << "]\n";
    }
    return 0;
}

int rgl_eval(const std::string& path, const std::string& wi_text, const std::string& wo_text, bool json) {
    const folio::RglBsdf bsdf = folio::RglBsdf::load(path);
    const folio::Vec3 wi = parse_direction(wi_text, "--wi"), wo = parse_direction(wo_text, "--wo");
    if (wi.z <= 0 || wo.z <= 0)
        throw folio::Error(path +
                           ": an RGL measured BSDF reflects only: --wi and --wo must both lie above the "
                           "sheet (theta < 90)");
    const std::vector<double> f = bsdf.f(wi, wo);
    if (json) {
        std::cout << Json{{"brdf", f}, {"channels", rgl_channels(bsdf)}}.dump() << "\n";
    } else {
        const std::vector<std::string> names = rgl_channels(bsdf);
        for (size_t c = 0; c < f.size(); ++c)
            std::printf("%s: %.6g 1/sr\n", names[c].c_str(), f[c]);
    }
    return 0;
}

// The same table in another layout: version 3 (coded, the default) or 1 (plain; 2 with a back
// side) for readers of the older versions. The values and errors are the same codes either way.
int convert(const std::string& path, const std::string& out, int version) {
    folio::TableData d = folio::read_gbrdf(path);
    d.layout = version == 3 ? folio::GbrdfLayout::Coded : folio::GbrdfLayout::Plain;
    folio::write_gbrdf(d, out);
    std::cout << Json{{"format_version", d.format_version()},
                      {"bytes", file_size(out)},
                      {"from_bytes", file_size(path)}}
                     .dump()
              << "\n";
    return 0;
}

int info(const std::string& path, bool json) {
    if (folio::file_is_tensor_file(path)) return rgl_info(path, json);
    const folio::BrdfTable table = folio::BrdfTable::load(path);
    const folio::TableData& d = table.data();
    Json j;
    j["format_version"] = d.format_version();
    j["name"] = d.name;
    j["wavelengths_nm"] = d.wavelengths_nm;
    j["isotropic"] = d.isotropic;
    j["isotropy_assumed"] = d.isotropy_assumed;
    j["transmission"] = d.has_transmission;
    j["polarization"] = folio::to_string(d.polarization);
    j["facets"] = d.reflection.dome.leaf_count();
    j["entries"] = d.reflection.entries();
    j["max_depth"] = d.max_depth;
    j["max_leaf_depth"] = d.reflection.dome.max_leaf_depth();
    j["bytes"] = file_size(path);
    j["seed"] = d.seed;
    j["quantization_max_relative_error"] = folio::LogQuantizer::max_relative_error();
    j["incidences"] = incidences_json(d);
    j["two_sided"] = d.back != nullptr;
    if (d.back)
        j["back"] = {{"facets", d.back->reflection.dome.leaf_count()},
                     {"entries", d.back->reflection.entries()},
                     {"transmission_facets", d.back->transmission.dome.leaf_count()},
                     {"max_leaf_depth", d.back->reflection.dome.max_leaf_depth()},
                     {"incidences", incidences_json(*d.back)}};
    if (json) {
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::cout << path << ": " << d.name << ", " << j["bytes"] << " bytes, format " << d.format_version()
              << "\n"
              << "  " << d.wavelengths_nm.size() << " wavelengths, " << d.incidences.size() << " incidences, "
              << (d.isotropic
                      ? (d.isotropy_assumed ? "isotropic (assumed by the model: capture.assume_isotropic)"
                                            : "isotropic")
                      : "anisotropic")
              << (d.has_transmission ? ", with transmission" : "") << ", "
              << j["polarization"].get<std::string>() << "\n"
              << "  " << d.reflection.dome.leaf_count()
              << " facets (depth <= " << d.reflection.dome.max_leaf_depth() << "), " << d.reflection.entries()
              << " tagged values\n";
    print_incidences(d);
    if (d.back) {
        std::printf("  back side (the sheet turned over about x): %d facets, %zu tagged values\n",
                    d.back->reflection.dome.leaf_count(), d.back->reflection.entries());
        print_incidences(*d.back);
    }
    return 0;
}

/// The table looked up as `lookup` names it; "baked": baked as folio-render bakes it (its reciprocal
/// lookup; baked_table.h).
struct LookedUp {
    std::shared_ptr<const folio::BrdfTable> table;
    std::unique_ptr<folio::BakedTable> baked;
    LookedUp(const std::string& path, const std::string& lookup)
        : table(std::make_shared<const folio::BrdfTable>(
              folio::BrdfTable::load(path, lookup == "baked" ? folio::kBakedLookup : lookup_of(lookup)))) {
        if (lookup == "baked") baked = std::make_unique<folio::BakedTable>(table);
    }
    folio::Spectrum bsdf(const folio::Vec3& wi, const folio::Vec3& wo) const {
        return baked ? baked->bsdf(wi, wo) : table->bsdf(wi, wo);
    }
    static folio::TableLookup lookup_of(const std::string& name) {
        static const std::map<std::string, folio::TableLookup> lookups = {
            {"smooth", folio::TableLookup::Smooth},
            {"continuous", folio::TableLookup::Continuous},
            {"facets", folio::TableLookup::Facets},
            {"reciprocal", folio::TableLookup::Reciprocal}};
        return lookups.at(name);
    }
};

int eval(const std::string& path, const std::string& wi_text, const std::string& wo_text, bool json,
         const std::string& lookup) {
    if (folio::file_is_tensor_file(path)) return rgl_eval(path, wi_text, wo_text, json);
    const LookedUp looked(path, lookup);
    const folio::BrdfTable& table = *looked.table;
    const folio::Vec3 wi = parse_direction(wi_text, "--wi"), wo = parse_direction(wo_text, "--wo");
    require_part(table, path, wi, wo);
    // The standard error is the table's own (the bake's values are the table's, interpolated).
    const std::vector<double> f = looked.bsdf(wi, wo).to_vector(), s = table.bsdf_stderr(wi, wo).to_vector();
    if (json) {
        std::cout << Json{{"brdf", f}, {"brdf_stderr", s}}.dump() << "\n";
    } else {
        for (size_t l = 0; l < f.size(); ++l)
            std::printf("%.1f nm: %.6g +- %.2g 1/sr\n", table.data().wavelengths_nm[l], f[l], s[l]);
    }
    return 0;
}

int slice(const std::string& path, const std::string& wi_text, double step, const std::string& out_path,
          const std::string& lookup, bool transmitted) {
    if (!(step > 0 && step <= 90)) throw folio::Error("--step must lie in (0, 90] degrees");
    const LookedUp looked(path, lookup);
    const folio::BrdfTable& table = *looked.table;
    const folio::Vec3 wi = parse_direction(wi_text, "--wi");
    // The exits on the light's side (reflection) or, transmitted, on the other: the same in-plane
    // curve through the sheet, exit angles measured from the normal on that side.
    const bool lower = (wi.z > 0) == transmitted;
    require_part(table, path, wi, lower ? folio::Vec3{0, 0, -1} : folio::Vec3{0, 0, 1});
    const double phi_i = folio::degrees(folio::phi_of(wi));
    std::ostringstream csv;
    csv << "exit_deg";
    for (double nm : table.data().wavelengths_nm)
        csv << ",brdf_" << nm;
    csv << "\n";
    const int n = static_cast<int>(std::floor(180.0 / step + 1e-9));
    for (int i = 0; i <= n; ++i) {
        const double exit = -90.0 + i * step;
        // Exactly grazing exits have no solid angle; take the facet just above the horizon.
        const double e = std::clamp(exit, -89.9999, 89.9999);
        folio::Vec3 wo = folio::in_plane_exit_direction(phi_i, e);
        if (lower) wo.z = -wo.z;
        const std::vector<double> f = looked.bsdf(wi, wo).to_vector();
        csv << exit;
        for (double v : f)
            csv << "," << v;
        csv << "\n";
    }
    if (out_path.empty()) {
        std::cout << csv.str();
    } else {
        folio::write_output_text(out_path, csv.str());
    }
    return 0;
}

void print_reciprocity(const char* what, const folio::ReciprocityCheck& r) {
    std::printf(
        "%s: %zu of %zu direction pairs differ by more than 4 sigma (noise alone: %.1f expected, "
        "binomial p = %.3g, fails below %.0e), %zu by more than %.0f sigma (fails if any); largest %.1f "
        "sigma; median relative deviation %.3f",
        what, r.beyond_4_sigma, r.pairs, folio::kReciprocityTailProbability * static_cast<double>(r.pairs),
        r.p_value, folio::kReciprocitySignificance, r.beyond_8_sigma, folio::kReciprocityHardLimitSigma,
        r.largest_z, r.median_relative_deviation);
    if (r.judge_pooled) std::printf("; pooled signed deviation %.1f sigma (fails beyond 4)", r.pooled_z);
    std::printf(" %s\n", r.passed() ? "(ok)" : "FAIL");
}

int check(const std::string& path) {
    const folio::BrdfTable table = folio::BrdfTable::load(path);  // finite, non-negative, checksummed
    const folio::EnergyCheck energy = folio::check_energy(table);
    for (const std::string& f : energy.failures)
        std::printf("FAIL energy: %s\n", f.c_str());
    std::printf("energy: largest albedo %.5f", energy.largest_albedo);
    if (table.data().has_transmission)
        std::printf(", largest R + T %.5f", energy.largest_reflected_and_transmitted);
    std::printf(" %s\n", energy.passed() ? "(ok)" : "");
    bool passed = energy.passed();
    const folio::ReciprocityCheck r = folio::check_reciprocity(table);
    print_reciprocity(table.back() ? "reciprocity (front reflection)" : "reciprocity", r);
    passed = passed && r.passed();
    if (table.back()) {
        const folio::ReciprocityCheck rb = folio::check_reciprocity(*table.back());
        print_reciprocity("reciprocity (back reflection)", rb);
        const folio::ReciprocityCheck rt = folio::check_transmission_reciprocity(table);
        print_reciprocity("reciprocity (transmission front to back)", rt);
        passed = passed && rb.passed() && rt.passed();
    }
    std::printf("values: finite and non-negative (ok)\n");
    return passed ? 0 : 1;
}

/// Shards of one capture (folio-sim run --shard): the table of one process, byte for byte, and
/// its report. Tables of one model with different seeds: their ray-weighted average.
int merge(const std::vector<std::string>& files, const std::string& out, const std::string& report_path) {
    size_t shards = 0;
    for (const std::string& f : files)
        shards += folio::is_shard_file(f) ? 1 : 0;
    if (shards == files.size()) {
        const folio::Report r = folio::merge_shards(files);
        folio::BrdfTable check(*r.table, out);  // the merged table is a valid table
        folio::write_gbrdf(*r.table, out);
        folio::Json j = r.to_json();
        j["table"]["file"] = out;
        if (!report_path.empty()) folio::write_output_text(report_path, j.dump(2) + "\n");
        std::printf("merged %zu shards of %s into %s (%d facets, %lld rays)\n", files.size(),
                    r.model_name.c_str(), out.c_str(), r.table->reflection.dome.leaf_count(),
                    static_cast<long long>(r.rays));
        return 0;
    }
    if (shards > 0)
        throw folio::Error("merge: give either shards of one capture or tables (.gbrdf), not both");
    if (!report_path.empty())
        throw folio::Error("merge: --report is the merged shards' report; these are tables");
    if (files.size() < 2) throw folio::Error("merge: two or more tables, or the shards of one capture");
    folio::TableData m = folio::read_gbrdf(files[0]);
    for (size_t k = 1; k < files.size(); ++k)
        m = folio::merge_tables(m, folio::read_gbrdf(files[k]));
    folio::BrdfTable check(m, out);  // the merged table is a valid table
    folio::write_gbrdf(m, out);
    std::string names = files[0];
    for (size_t k = 1; k < files.size(); ++k)
        names += (k + 1 == files.size() ? " and " : ", ") + files[k];
    std::printf("merged %s into %s (%d facets)\n", names.c_str(), out.c_str(),
                m.reflection.dome.leaf_count());
    return 0;
}

int export_rgl(const std::string& path, const std::string& out, const folio::RglExportOptions& options,
               int pairs, bool json) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    const folio::BrdfTable table = folio::BrdfTable::load(path);
    folio::RglExportOptions o = options;
    o.description = "Folio BRDF table '" + table.data().name + "' (" + path + "), exported by folio-table " +
                    FOLIO_VERSION + " at resolution " + std::to_string(o.resolution) +
                    "; the front's reflection";
    folio::RglExportSummary summary;
    const folio::TensorFile file = folio::export_rgl(table, o, &summary);
    file.write(out);
    const double export_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    // Read back from the bytes written, as a renderer will, and measured against the table.
    const folio::RglBsdf bsdf = folio::RglBsdf::load(out);
    const folio::RglFidelity fid = folio::compare_rgl(bsdf, table, pairs, table.data().seed + 1);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    Json j{{"output", out},
           {"bytes", file_size(out)},
           {"table_bytes", file_size(path)},
           {"resolution", summary.resolution},
           {"theta_count", summary.theta_count},
           {"phi_count", summary.phi_count},
           {"channels", summary.channels},
           {"rgb", o.rgb},
           {"ndf_iterations", summary.ndf_iterations},
           {"ndf_last_change", summary.ndf_last_change},
           {"dropped", summary.dropped},
           {"export_seconds", export_seconds},
           {"seconds", seconds},
           {"fidelity",
            {{"pairs", fid.pairs},
             {"max_theta_deg", fid.max_theta_deg},
             {"rms_rel", fid.rms_rel},
             {"median_abs_rel", fid.median_abs_rel},
             {"p90_abs_rel", fid.p90_abs_rel},
             {"retro_rms_rel", fid.retro_rms_rel},
             {"mirror_rms_rel", fid.mirror_rms_rel}}}};
    if (json) {
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::printf("wrote %s: %zu bytes (the table %zu), %s, %d x %d grids, %d theta_i x %d phi_i, in %.2f s\n",
                out.c_str(), file_size(out), file_size(path),
                o.rgb ? "RGB" : (std::to_string(summary.channels) + " wavelengths").c_str(),
                summary.resolution, summary.resolution, summary.theta_count, summary.phi_count,
                export_seconds);
    std::printf(
        "against the table at %d direction pairs (theta <= %.0f deg): RMS relative difference %.2f %% "
        "(median %.2f %%, 90th percentile %.2f %%); at the retro direction %.2f %%, at the mirror %.2f %%\n",
        fid.pairs, fid.max_theta_deg, 100 * fid.rms_rel, 100 * fid.median_abs_rel, 100 * fid.p90_abs_rel,
        100 * fid.retro_rms_rel, 100 * fid.mirror_rms_rel);
    for (const std::string& d : summary.dropped)
        std::printf("not in the file: %s\n", d.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"folio-table: inspect, evaluate and check .gbrdf BRDF tables"};
    app.set_version_flag("--version", std::string("folio-table ") + FOLIO_VERSION);
    app.require_subcommand(1);
    std::string file, wi, wo, out;
    bool json = false;
    double step = 1.0;
    std::string lookup_name = "smooth";
    const char* lookup_help =
        "smooth (default: noise-aware, continuous), reciprocal (smooth, each value blended with the "
        "swapped pair's by reciprocity), baked (reciprocal, baked on folio-render's grid: what the "
        "renderer looks up), continuous (over the stored averages) or facets (the stored averages)";

    CLI::App* c_info = app.add_subcommand("info", "header, facets, incidences and albedos");
    c_info->add_option("file", file, "table (.gbrdf) or RGL file (.bsdf)")->required();
    c_info->add_flag("--json", json, "as JSON");
    CLI::App* c_eval = app.add_subcommand("eval", "the BRDF (1/sr) per wavelength");
    c_eval->add_option("file", file, "table (.gbrdf) or RGL file (.bsdf)")->required();
    c_eval->add_option("--wi", wi, "towards the light: THETA,PHI (deg; THETA > 90: below the sheet)")
        ->required();
    c_eval->add_option("--wo", wo, "towards the viewer: THETA,PHI (deg; THETA > 90: below the sheet)")
        ->required();
    c_eval->add_flag("--json", json, "as JSON");
    c_eval->add_option("--lookup", lookup_name, lookup_help)
        ->check(CLI::IsMember({"smooth", "reciprocal", "baked", "continuous", "facets"}));
    CLI::App* c_slice = app.add_subcommand("slice", "the in-plane curve, exit angle -90..90 deg, as CSV");
    c_slice->add_option("file", file, "table (.gbrdf)")->required();
    c_slice->add_option("--wi", wi, "towards the light: THETA,PHI (deg)")->required();
    c_slice->add_option("--step", step, "exit angle step (deg)");
    c_slice->add_option("-o,--output", out, "CSV file (default stdout)");
    bool transmitted = false;
    c_slice->add_flag("--transmitted", transmitted, "the exits on the far side of the sheet (transmission)");
    c_slice->add_option("--lookup", lookup_name, lookup_help)
        ->check(CLI::IsMember({"smooth", "reciprocal", "baked", "continuous", "facets"}));
    CLI::App* c_check = app.add_subcommand("check", "energy, finite values, reciprocity; exit 1 on failure");
    c_check->add_option("file", file, "table (.gbrdf)")->required();
    CLI::App* c_merge = app.add_subcommand(
        "merge", "the shards of one capture into its table, or tables of one model (different seeds)");
    std::vector<std::string> merge_files;
    std::string merge_report;
    c_merge->add_option("files", merge_files, "shards (folio-sim run --shard) or tables (.gbrdf)")
        ->required();
    c_merge->add_option("-o,--output", out, "merged table")->required();
    c_merge->add_option("--report", merge_report,
                        "the merged shards' report (JSON), as folio-sim run writes");
    CLI::App* c_export =
        app.add_subcommand("export", "write an RGL measured-BSDF file (.bsdf) for pbrt-v4 and Mitsuba 3");
    c_export->add_option("file", file, "table (.gbrdf)")->required();
    c_export->add_option("-o,--output", out, "the .bsdf file")->required();
    folio::RglExportOptions rgl;
    int pairs = 10000;
    c_export->add_option("--resolution", rgl.resolution, "nodes a side of every grid (4..256)")
        ->capture_default_str();
    c_export->add_option("--theta-count", rgl.theta_count,
                         "theta_i nodes over 0..89 deg (default resolution + 1)");
    c_export->add_option("--phi-count", rgl.phi_count,
                         "phi_i nodes over -180..180 deg, anisotropic tables (default resolution / 2 + 1)");
    c_export->add_flag("--rgb", rgl.rgb, "an rgb field (linear sRGB) instead of spectra");
    c_export->add_option("--pairs", pairs, "direction pairs the file is compared with the table at")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000000));
    c_export->add_flag("--json", json, "the report as JSON");
    CLI::App* c_convert = app.add_subcommand(
        "convert", "rewrite a table as format version 3 (coded, the default) or 1 (plain, 2 when two-sided)");
    c_convert->add_option("file", file, "table (.gbrdf)")->required();
    c_convert->add_option("-o,--output", out, "the rewritten table")->required();
    int format_version = 3;
    c_convert
        ->add_option("--format-version", format_version, "3 (coded entries) or 1 (plain; 2 when two-sided)")
        ->capture_default_str()
        ->check(CLI::IsMember({1, 3}));
    return folio::tool_main("folio-table", app, argc, argv, [&] {
        if (c_info->parsed()) return info(file, json);
        if (c_eval->parsed()) return eval(file, wi, wo, json, lookup_name);
        if (c_slice->parsed()) return slice(file, wi, step, out, lookup_name, transmitted);
        if (c_check->parsed()) return check(file);
        if (c_merge->parsed()) return merge(merge_files, out, merge_report);
        if (c_export->parsed()) return export_rgl(file, out, rgl, pairs, json);
        if (c_convert->parsed()) return convert(file, out, format_version);
        return 0;
    });
}
