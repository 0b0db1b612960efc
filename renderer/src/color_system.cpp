#include "folio/render/color_system.h"

#include <cmath>
#include <sstream>

#include "folio/cie.h"
#include "folio/error.h"

namespace folio::render {
namespace {

double logistic(double x) {
    return 1.0 / (1.0 + std::exp(-x));
}

// The partition-of-unity basis {blue, green, red} at lambda.
Rgb basis_at(double l) {
    const double blue = 1.0 - logistic((l - 490.0) / 12.0);
    const double red = logistic((l - 600.0) / 12.0);
    return {red, std::max(0.0, 1.0 - blue - red), blue};
}

bool invert3(const double a[3][3], double out[3][3]) {
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    if (!(std::fabs(det) > 1e-9)) return false;
    const double inv = 1.0 / det;
    out[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) * inv;
    out[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * inv;
    out[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * inv;
    out[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) * inv;
    out[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * inv;
    out[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * inv;
    out[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) * inv;
    out[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * inv;
    out[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * inv;
    return true;
}

}  // namespace

Rgb ColorSystem::cie_xyz(double l) {
    return folio::cie_xyz(l);
}

ColorSystem ColorSystem::rgb() {
    return ColorSystem();
}

bool ColorSystem::can_carry_colour(const std::vector<double>& wl, std::string* why) {
    return wavelengths_carry_colour(wl, why);
}

ColorSystem ColorSystem::spectral(const std::vector<double>& wl) {
    std::string why;
    if (!can_carry_colour(wl, &why)) throw Error("spectral rendering: " + why);
    if (wl.size() > static_cast<size_t>(kMaxWavelengths))
        throw Error("spectral rendering: " + std::to_string(wl.size()) + " wavelengths, at most " +
                    std::to_string(kMaxWavelengths));
    ColorSystem cs;
    cs.m_spectral = true;
    cs.m_wavelengths_nm = wl;
    const size_t n = wl.size();
    const SpectralWeights w = spectral_weights(wl);
    cs.m_to_rgb = w.rgb;
    cs.m_y = w.y;
    // A_jk = rgb_j(b_k): the colour of each basis function.
    cs.m_basis.resize(n);
    double a[3][3] = {};
    for (size_t i = 0; i < n; ++i) {
        cs.m_basis[i] = basis_at(wl[i]);
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                a[j][k] += cs.m_to_rgb[i][j] * cs.m_basis[i][k];
    }
    if (!invert3(a, cs.m_inverse_basis))
        throw Error("spectral rendering: the wavelengths cannot separate red, green and blue");
    return cs;
}

Channels ColorSystem::from_rgb_emission(const Rgb& rgb) const {
    Channels c(channels());
    if (!m_spectral) {
        for (int j = 0; j < 3; ++j)
            c[j] = static_cast<float>(std::max(0.0, std::isfinite(rgb[j]) ? rgb[j] : 0.0));
        return c;
    }
    double coef[3];
    for (int k = 0; k < 3; ++k)
        coef[k] =
            m_inverse_basis[k][0] * rgb[0] + m_inverse_basis[k][1] * rgb[1] + m_inverse_basis[k][2] * rgb[2];
    for (int i = 0; i < c.n; ++i) {
        const Rgb& b = m_basis[static_cast<size_t>(i)];
        const double s = coef[0] * b[0] + coef[1] * b[1] + coef[2] * b[2];
        c[i] = static_cast<float>(std::isfinite(s) ? std::max(0.0, s) : 0.0);
    }
    return c;
}

Channels ColorSystem::from_rgb_reflectance(const Rgb& rgb) const {
    Channels c = from_rgb_emission(rgb);
    for (int i = 0; i < c.n; ++i)
        c[i] = std::min(c[i], 1.0f);
    return c;
}

Channels ColorSystem::from_table(const double* values, int count) const {
    Channels c(channels());
    if (m_spectral) {
        for (int i = 0; i < c.n; ++i) {
            const double v = i < count ? values[i] : 0.0;
            c[i] = static_cast<float>(std::isfinite(v) && v > 0 ? v : 0.0);
        }
        return c;
    }
    double s = 0;
    for (int i = 0; i < count; ++i)
        s += std::isfinite(values[i]) && values[i] > 0 ? values[i] : 0.0;
    const float grey = count > 0 ? static_cast<float>(s / count) : 0.0f;
    for (int j = 0; j < 3; ++j)
        c[j] = grey;
    return c;
}

Rgb ColorSystem::to_rgb(const Channels& c) const {
    if (!m_spectral) return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
    Rgb out{0, 0, 0};
    for (int i = 0; i < c.n; ++i)
        for (int j = 0; j < 3; ++j)
            out[j] += m_to_rgb[static_cast<size_t>(i)][j] * static_cast<double>(c[i]);
    return out;
}

double ColorSystem::luminance(const Channels& c) const {
    if (!m_spectral) return linear_srgb_luminance(c[0], c[1], c[2]);
    double y = 0;
    for (int i = 0; i < c.n; ++i)
        y += m_y[static_cast<size_t>(i)] * static_cast<double>(c[i]);
    return y;
}

}  // namespace folio::render
