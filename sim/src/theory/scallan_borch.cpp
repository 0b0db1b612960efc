#include "folio/theory/scallan_borch.h"

#include <algorithm>
#include <cmath>

namespace folio::theory {

LayerRT single_layer(double r, double f, double one_minus_f) {
    LayerRT l;
    const double rf = r * f;
    const double denom = 1.0 - rf * rf;
    if (denom <= 0) {  // r = 1 and f = 1: a perfect mirror
        l.reflectance = 1;
        l.transmittance = 0;
        l.absorptance = 0;
        return l;
    }
    l.reflectance = r + r * (1 - r) * (1 - r) * f * f / denom;
    l.transmittance = (1 - r) * (1 - r) * f / denom;
    l.absorptance = (1 - r) * one_minus_f / (1 - rf);
    return l;
}

LayerRT single_layer(double r, double f) {
    return single_layer(r, f, 1.0 - f);
}

LayerRT add_layers(const LayerRT& top, const LayerRT& bottom) {
    const double between = 1.0 - top.reflectance * bottom.reflectance;
    LayerRT out;
    out.reflectance = top.reflectance + top.transmittance * top.transmittance * bottom.reflectance / between;
    out.transmittance = top.transmittance * bottom.transmittance / between;
    out.absorptance = 1.0 - out.reflectance - out.transmittance;
    return out;
}

double layer_count_from_basis_weight(double basis_weight_gsm, double specific_volume_cm3_per_g,
                                     double thickness_um) {
    // V [cm^3/g] * W [g/m^2] = 1e-6 m^3/m^2 = 1 um of solid cell wall per unit area.
    return specific_volume_cm3_per_g * basis_weight_gsm / thickness_um;
}

LayerRT stack_recursive(const LayerRT& layer, int64_t n) {
    LayerRT s;  // zero layers: R = 0, T = 1
    for (int64_t i = 0; i < n; ++i) {
        const double denom = 1.0 - layer.reflectance * s.reflectance;
        const double r =
            layer.reflectance + s.reflectance * layer.transmittance * layer.transmittance / denom;
        const double t = s.transmittance * layer.transmittance / denom;
        s.reflectance = r;
        s.transmittance = t;
    }
    s.absorptance = std::max(0.0, 1.0 - s.reflectance - s.transmittance);
    return s;
}

namespace {

// sech(x) = 2 e^-x / (1 + e^-2x), finite for any x >= 0.
double sech(double x) {
    const double e = std::exp(-x);
    return 2 * e / (1 + e * e);
}

struct PileConstants {
    double a_minus_1, a, b, kappa;
};

PileConstants pile_constants(const LayerRT& l) {
    PileConstants c;
    const double R = l.reflectance, T = l.transmittance;
    c.a_minus_1 = l.absorptance * (1 - R + T) / (2 * R);
    c.a = 1 + c.a_minus_1;
    c.b = std::sqrt(c.a_minus_1 * (c.a + 1));
    c.kappa = std::atanh(std::min(2 * R * c.b / (1 - R * R + T * T), 1.0 - 1e-16));
    return c;
}

}  // namespace

LayerRT stack_closed_form(const LayerRT& layer, int64_t n) {
    LayerRT s;
    if (n <= 0) return s;
    const double R1 = layer.reflectance, T1 = layer.transmittance, A1 = layer.absorptance;
    const double nd = static_cast<double>(n);
    if (R1 <= 0) {  // index-matched layers: no reflection at all, Bouguer-Beer only
        s.reflectance = 0;
        s.transmittance = std::pow(T1, nd);
        s.absorptance = -std::expm1(nd * std::log1p(-(1 - T1)));
        if (!(T1 > 0)) {
            s.transmittance = 0;
            s.absorptance = 1;
        }
        return s;
    }
    if (A1 <= 0) {  // lossless: R_n = n R1 / (1 + (n-1) R1)
        const double denom = 1 + (nd - 1) * R1;
        s.reflectance = nd * R1 / denom;
        s.transmittance = (1 - R1) / denom;
        s.absorptance = 0;
        return s;
    }
    const PileConstants c = pile_constants(layer);
    const double nk = nd * c.kappa;
    const double th = std::tanh(nk);
    const double denom = c.a * th + c.b;
    s.reflectance = th / denom;
    s.transmittance = c.b * sech(nk) / denom;
    // A_n = 1 - R_n - T_n = (a th + b - th - b sech) / denom = ((a-1) th + b (1 - sech)) / denom
    const double e = std::exp(-nk);
    const double one_minus_sech = (1 - e) * (1 - e) / (1 + e * e);
    s.absorptance = (c.a_minus_1 * th + c.b * one_minus_sech) / denom;
    return s;
}

double stack_r_infinity(const LayerRT& layer) {
    if (layer.reflectance <= 0) return 0;
    if (layer.absorptance <= 0) return 1;
    const PileConstants c = pile_constants(layer);
    return 1.0 / (c.a + c.b);
}

double formation_reflectance(const LayerRT& layer, const std::vector<double>& fractions, double r_zero) {
    double r = 0;
    for (size_t k = 0; k < fractions.size(); ++k)
        r += fractions[k] * (k == 0 ? r_zero : stack_closed_form(layer, static_cast<int64_t>(k)).reflectance);
    return r;
}

double formation_transmittance(const LayerRT& layer, const std::vector<double>& fractions) {
    double t = 0;
    for (size_t k = 0; k < fractions.size(); ++k)
        t += fractions[k] * stack_closed_form(layer, static_cast<int64_t>(k)).transmittance;
    return t;
}

std::vector<double> poisson_pmf(double mean, int k_max) {
    std::vector<double> p(static_cast<size_t>(k_max) + 1, 0.0);
    if (mean <= 0) {
        p[0] = 1;
        return p;
    }
    const double log_mean = std::log(mean);
    for (int k = 0; k <= k_max; ++k)
        p[k] = std::exp(k * log_mean - mean - std::lgamma(k + 1.0));
    return p;
}

namespace {
int poisson_k_max(double mean) {
    return static_cast<int>(std::ceil(mean + 12 * std::sqrt(mean) + 30));
}
}  // namespace

double poisson_formation_reflectance(const LayerRT& layer, double n_mean) {
    return formation_reflectance(layer, poisson_pmf(n_mean, poisson_k_max(n_mean)));
}

double poisson_formation_transmittance(const LayerRT& layer, double n_mean) {
    return formation_transmittance(layer, poisson_pmf(n_mean, poisson_k_max(n_mean)));
}

}  // namespace folio::theory
