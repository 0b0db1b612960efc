// folio-fit: analytic lobes fitted to a .gbrdf table (docs/tools.md).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "folio/error.h"
#include "folio/fit/fit_json.h"
#include "folio/fit/gltf_export.h"
#include "folio/fit/lobe_fit.h"
#include "folio/output_file.h"
#include "folio/tool_main.h"

namespace {

using namespace folio;

nlohmann::json errors_json(const fit::FitErrors& e) {
    return {{"l2_cos", e.l2_cos}, {"log_rmse", e.log_rmse}, {"log_rmse_below_80", e.log_rmse_below_80}};
}

// In-plane curves of table and fit for every sampled incidence: exit -90..90 deg.
void write_compare(const std::string& path, const BrdfTable& table, const FitModel& model, double step) {
    const TableData& d = table.data();
    std::ostringstream f;
    f << "theta_i,phi_i,exit_deg";
    for (double w : d.wavelengths_nm)
        f << ",table_" << w;
    for (double w : d.wavelengths_nm)
        f << ",fit_" << w;
    f << "\n";
    for (const TableIncidence& inc : d.incidences) {
        const Vec3 wi = direction_deg(inc.theta_deg, inc.phi_deg);
        for (double e = -90 + step / 2; e < 90; e += step) {
            const Vec3 wo = in_plane_exit_direction(inc.phi_deg, e);
            const std::vector<double> a = table.f(wi, wo).to_vector(), b = model.f(wi, wo).to_vector();
            f << inc.theta_deg << "," << inc.phi_deg << "," << e;
            for (double x : a)
                f << "," << x;
            for (double x : b)
                f << "," << x;
            f << "\n";
        }
    }
    write_output_text(path, f.str());
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"folio-fit: fast analytic lobes fitted to a simulated BRDF table"};
    app.set_version_flag("--version", std::string("folio-fit ") + FOLIO_VERSION);
    std::string table_path, out, model = "lambert+ggx+retro", compare, starts = "0.05,0.15,0.4";
    bool robust = false, quiet = false;
    int threads = 2;
    int64_t seed = 0;
    double step = 1.0;
    app.add_option("table", table_path, "table (.gbrdf)")->required();
    app.add_option("-o,--output", out, "fit file (.json)")->required();
    app.add_option(
           "--model", model,
           "lambert+ggx | lambert+ggx+retro | oren-nayar+ggx+retro | lambert+ggx+retro+lafortune | auto")
        ->capture_default_str();
    app.add_flag("--robust", robust, "Cauchy loss for noisy tables");
    app.add_option("--starts", starts, "initial roughnesses, comma-separated")->capture_default_str();
    app.add_option("--compare", compare, "in-plane curves of table and fit (CSV; a PNG beside it)");
    app.add_option("--step", step, "exit angle step of --compare (deg)")->check(CLI::Range(0.1, 30.0));
    app.add_option("--threads", threads, "solver threads")->check(CLI::PositiveNumber);
    app.add_option("--seed", seed, "accepted for uniformity; the fit is deterministic")
        ->check(CLI::NonNegativeNumber);
    std::string gltf_out, gltf_name = "paper";
    app.add_option("--export-gltf", gltf_out,
                   "also the closest glTF 2.0 material (metallic-roughness, KHR_materials_specular, "
                   "KHR_materials_ior) on an A4 sheet (.gltf)");
    app.add_option("--gltf-name", gltf_name, "the exported material's name")->capture_default_str();
    app.add_flag("--quiet", quiet, "no summary");
    return tool_main("folio-fit", app, argc, argv, [&] {
        fit::FitOptions o;
        o.model = model;
        o.robust = robust;
        o.threads = threads;
        o.initial_roughness.clear();
        std::stringstream ss(starts);
        for (std::string s; std::getline(ss, s, ',');) {
            char* end = nullptr;
            const double a = std::strtod(s.c_str(), &end);
            if (end == s.c_str() || *end != '\0' || !(a > 0))
                throw Error("--starts " + starts + ": expected positive numbers");
            o.initial_roughness.push_back(a);
        }
        const BrdfTable table = BrdfTable::load(table_path);
        const fit::FitResult r = fit::fit_table(table, o);
        nlohmann::json j;
        j["model"] = r.params.model_name();
        j["params"] = fit::params_to_json(r.params);
        j["error"] = errors_json(r.errors);
        j["seconds"] = r.seconds;
        j["table"] = table_path;
        j["samples"] = r.samples;
        j["robust"] = robust;
        nlohmann::json per = nlohmann::json::array();
        for (size_t k = 0; k < r.per_incidence.size(); ++k) {
            nlohmann::json e = errors_json(r.per_incidence[k]);
            e["theta_deg"] = table.data().incidences[k].theta_deg;
            e["phi_deg"] = table.data().incidences[k].phi_deg;
            per.push_back(e);
        }
        j["per_incidence"] = per;
        nlohmann::json st = nlohmann::json::array();
        for (const fit::FitStart& s : r.starts)
            st.push_back({{"model", s.model},
                          {"initial_roughness", s.initial_roughness},
                          {"cost", s.cost},
                          {"iterations", s.iterations}});
        j["starts"] = st;
        fit::GltfFit gltf;
        if (!gltf_out.empty()) {
            gltf = fit::fit_gltf_material(table, FitModel(r.params), gltf_name, threads);
            const nlohmann::json origin = {{"table", table_path}, {"fit", out}, {"seconds", gltf.seconds}};
            write_output_text(gltf_out, fit::gltf_material_document(gltf, origin) + "\n");
            const fit::GltfMaterialParams& m = gltf.material;
            j["gltf"] = {{"file", gltf_out},
                         {"material",
                          {{"name", m.name},
                           {"base_color", m.base_color},
                           {"roughness", m.roughness},
                           {"specular", m.specular},
                           {"ior", m.ior}}},
                         {"error_linear_srgb", errors_json(gltf.errors)},
                         {"lobe_error_linear_srgb", errors_json(gltf.lobe_errors)},
                         {"samples", gltf.samples},
                         {"seconds", gltf.seconds}};
        }
        write_output_text(out, j.dump(2) + "\n");
        if (!compare.empty()) {
            write_compare(compare, table, FitModel(r.params), step);
            const std::string script = std::string(FOLIO_SOURCE_DIR) + "/brdf_table/fit/plot_compare.py";
            if (std::filesystem::exists(script) && std::filesystem::exists("/usr/bin/python3")) {
                const std::string cmd = "/usr/bin/python3 '" + script + "' '" + compare + "' > /dev/null";
                if (std::system(cmd.c_str()) != 0)
                    std::fprintf(stderr, "folio-fit: warning: the plot of %s failed\n", compare.c_str());
            }
        }
        if (!quiet) {
            std::printf("folio-fit: %s -> %s (%s, %zu values, %zu starts, %.2f s)\n", table_path.c_str(),
                        out.c_str(), r.params.model_name().c_str(), r.samples, r.starts.size(), r.seconds);
            std::printf("  l2_cos %.4f  log_rmse %.4f  log_rmse_below_80 %.4f\n", r.errors.l2_cos,
                        r.errors.log_rmse, r.errors.log_rmse_below_80);
            std::printf("  alpha_x %.4f alpha_y %.4f", r.params.alpha_x, r.params.alpha_y);
            if (r.params.lobes.contains(Lobe::Retro)) std::printf(" alpha_r %.4f", r.params.alpha_r);
            if (r.params.oren_nayar) std::printf(" sigma %.4f", r.params.sigma);
            std::printf("; kd[0] %.4f ks[0] %.4f\n", r.params.kd[0], r.params.ks[0]);
            if (!gltf_out.empty()) {
                const fit::GltfMaterialParams& m = gltf.material;
                std::printf(
                    "folio-fit: glTF material -> %s (%.2f s): baseColor %.4f %.4f %.4f roughness %.4f "
                    "specular %.4f ior %.4f\n",
                    gltf_out.c_str(), gltf.seconds, m.base_color[0], m.base_color[1], m.base_color[2],
                    m.roughness, m.specular, m.ior);
                std::printf(
                    "  in linear sRGB: glTF l2_cos %.4f log_rmse %.4f; the lobes l2_cos %.4f log_rmse %.4f\n",
                    gltf.errors.l2_cos, gltf.errors.log_rmse, gltf.lobe_errors.l2_cos,
                    gltf.lobe_errors.log_rmse);
            }
        }
        return 0;
    });
}
