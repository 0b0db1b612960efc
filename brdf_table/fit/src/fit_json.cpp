#include "folio/fit/fit_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "folio/error.h"

namespace folio::fit {
namespace {

double number(const nlohmann::json& j, const char* key, const std::string& where) {
    if (!j.contains(key)) throw Error(where + ": params." + key + ": missing");
    if (!j[key].is_number() || !std::isfinite(j[key].get<double>()))
        throw Error(where + ": params." + key + ": expected a finite number");
    return j[key].get<double>();
}

std::vector<double> spectrum(const nlohmann::json& j, const char* key, size_t n, const std::string& where) {
    if (!j.contains(key)) throw Error(where + ": params." + key + ": missing");
    if (!j[key].is_array() || j[key].size() != n)
        throw Error(where + ": params." + key + ": expected " + std::to_string(n) +
                    " numbers (one per wavelength)");
    std::vector<double> v;
    for (const auto& x : j[key]) {
        if (!x.is_number() || !(x.get<double>() >= 0) || !std::isfinite(x.get<double>()))
            throw Error(where + ": params." + key + ": expected finite numbers >= 0");
        v.push_back(x.get<double>());
    }
    return v;
}

}  // namespace

nlohmann::json params_to_json(const LobeParams& p) {
    nlohmann::json j;
    j["wavelengths_nm"] = p.wavelengths_nm;
    j["kd"] = p.kd;
    if (p.oren_nayar) j["sigma"] = p.sigma;
    j["ks"] = p.ks;
    j["alpha_x"] = p.alpha_x;
    j["alpha_y"] = p.alpha_y;
    if (p.lobes.contains(Lobe::Retro)) {
        j["kr"] = p.kr;
        j["alpha_r"] = p.alpha_r;
    }
    if (p.lobes.contains(Lobe::Lafortune)) {
        j["kl"] = p.kl;
        j["cx"] = p.cx;
        j["cy"] = p.cy;
        j["cz"] = p.cz;
        j["n"] = p.n;
    }
    return j;
}

LobeParams params_from_json(const nlohmann::json& root, const std::string& where) {
    if (!root.is_object() || !root.contains("model") || !root["model"].is_string())
        throw Error(where + ": model: expected the model name (e.g. \"lambert+ggx+retro\")");
    if (!root.contains("params") || !root["params"].is_object())
        throw Error(where + ": params: expected an object");
    const nlohmann::json& j = root["params"];
    if (!j.contains("wavelengths_nm") || !j["wavelengths_nm"].is_array() || j["wavelengths_nm"].empty())
        throw Error(where + ": params.wavelengths_nm: expected a list of wavelengths");
    std::vector<double> wl;
    for (const auto& x : j["wavelengths_nm"]) {
        if (!x.is_number()) throw Error(where + ": params.wavelengths_nm: expected numbers");
        wl.push_back(x.get<double>());
    }
    LobeParams p = LobeParams::of_model(root["model"].get<std::string>(), wl);
    const size_t n = wl.size();
    p.kd = spectrum(j, "kd", n, where);
    if (p.oren_nayar) p.sigma = number(j, "sigma", where);
    p.ks = spectrum(j, "ks", n, where);
    p.alpha_x = number(j, "alpha_x", where);
    p.alpha_y = number(j, "alpha_y", where);
    if (p.lobes.contains(Lobe::Retro)) {
        p.kr = spectrum(j, "kr", n, where);
        p.alpha_r = number(j, "alpha_r", where);
    }
    if (p.lobes.contains(Lobe::Lafortune)) {
        p.kl = spectrum(j, "kl", n, where);
        p.cx = number(j, "cx", where);
        p.cy = number(j, "cy", where);
        p.cz = number(j, "cz", where);
        p.n = number(j, "n", where);
    }
    for (const double a : {p.alpha_x, p.alpha_y, p.alpha_r})
        if (!(a > 0)) throw Error(where + ": params: roughness must be > 0");
    return p;
}

nlohmann::json read_fit_json(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such file");
    std::ifstream f(path);
    nlohmann::json j;
    try {
        f >> j;
    } catch (const std::exception& e) {
        throw Error(path + ": not JSON (" + e.what() + ")");
    }
    return j;
}

LobeParams read_fit(const std::string& path) {
    return params_from_json(read_fit_json(path), path);
}

}  // namespace folio::fit
