#include "folio/cie.h"

#include <cmath>
#include <sstream>

namespace folio {
namespace {

double lobe(double l, double mu, double s1, double s2) {
    const double t = (l - mu) / (l < mu ? s1 : s2);
    return std::exp(-0.5 * t * t);
}

}  // namespace

Rgb3 cie_xyz(double l) {
    return {1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) -
                0.065 * lobe(l, 501.1, 20.4, 26.2),
            0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1),
            1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8)};
}

Rgb3 xyz_to_linear_srgb(const Rgb3& xyz) {
    return {3.2404542 * xyz[0] - 1.5371385 * xyz[1] - 0.4985314 * xyz[2],
            -0.9692660 * xyz[0] + 1.8760108 * xyz[1] + 0.0415560 * xyz[2],
            0.0556434 * xyz[0] - 0.2040259 * xyz[1] + 1.0572252 * xyz[2]};
}

bool wavelengths_carry_colour(const std::vector<double>& wl, std::string* why) {
    std::ostringstream s;
    bool ok = true;
    if (wl.size() < 3) {
        s << wl.size() << " wavelength(s), colour needs at least 3";
        ok = false;
    } else if (wl.front() > 480.0 || wl.back() < 620.0) {
        s << "wavelengths " << wl.front() << ".." << wl.back() << " nm do not span 480..620 nm";
        ok = false;
    }
    for (size_t i = 1; ok && i < wl.size(); ++i)
        if (!(wl[i] > wl[i - 1])) {
            s << "wavelengths are not ascending";
            ok = false;
        }
    if (why) *why = s.str();
    return ok;
}

SpectralWeights spectral_weights(const std::vector<double>& wl) {
    SpectralWeights out;
    const size_t n = wl.size();
    if (!wavelengths_carry_colour(wl)) {
        const double g = n ? 1.0 / static_cast<double>(n) : 0.0;
        out.rgb.assign(n, Rgb3{g, g, g});
        out.y.assign(n, g);
        return out;
    }
    std::vector<double> w(n);
    for (size_t i = 0; i < n; ++i) {
        const double lo = i > 0 ? wl[i - 1] : wl[i], hi = i + 1 < n ? wl[i + 1] : wl[i];
        w[i] = 0.5 * (hi - lo);
    }
    double y_norm = 0;
    for (size_t i = 0; i < n; ++i)
        y_norm += w[i] * cie_xyz(wl[i])[1];
    out.rgb.resize(n);
    out.y.resize(n);
    Rgb3 white{0, 0, 0};
    for (size_t i = 0; i < n; ++i) {
        Rgb3 xyz = cie_xyz(wl[i]);
        for (double& v : xyz)
            v *= w[i] / y_norm;
        out.y[i] = xyz[1];
        out.rgb[i] = xyz_to_linear_srgb(xyz);
        for (int j = 0; j < 3; ++j)
            white[j] += out.rgb[i][j];
    }
    for (size_t i = 0; i < n; ++i)
        for (int j = 0; j < 3; ++j)
            out.rgb[i][j] /= white[j];
    return out;
}

Rgb3 spectrum_to_linear_srgb(const SpectralWeights& w, const double* values) {
    Rgb3 out{0, 0, 0};
    for (size_t i = 0; i < w.rgb.size(); ++i)
        for (int j = 0; j < 3; ++j)
            out[j] += w.rgb[i][j] * values[i];
    return out;
}

}  // namespace folio
