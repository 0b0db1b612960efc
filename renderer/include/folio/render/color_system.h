#pragma once
// How the renderer's channels map to colour.
//
// RGB mode (no spectral tables bound): the channels are linear sRGB; a table is grey, its value
// averaged over its wavelengths -- a one-wavelength table renders without any conversion.
//
// Spectral mode (bound tables share >= 3 wavelengths spanning the visible): one channel per
// table wavelength. A spectrum becomes XYZ by quadrature with the CIE 1931 2-degree observer,
// using the multi-lobe Gaussian fit of Wyman, Sloan & Shirley 2013 ("Simple Analytic
// Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2)):
//   xbar = 1.056 g(599.8, 37.9, 31.0) + 0.362 g(442.0, 16.0, 26.7) - 0.065 g(501.1, 20.4, 26.2)
//   ybar = 0.821 g(568.8, 46.9, 40.5) + 0.286 g(530.9, 16.3, 31.1)
//   zbar = 1.217 g(437.0, 11.8, 36.0) + 0.681 g(459.0, 26.0, 13.8)
//   g(mu, s1, s2)(l) = exp(-(l - mu)^2 / (2 s^2)),  s = s1 for l < mu, else s2;
//   X = sum_i w_i xbar(l_i) S_i / sum_i w_i ybar(l_i)   (trapezoid weights w_i, flat 1 -> Y = 1)
// then linear sRGB by the IEC 61966-2-1 matrix and a per-channel white balance that maps the
// flat spectrum to (1, 1, 1) (the equal-energy white is the render's white).
//
// RGB inputs (glTF colours, textures, lights) become spectra in a three-function basis that is
// a partition of unity (blue = 1 - s(l; 490), red = s(l; 600), green = 1 - blue - red, s a
// logistic step of 12 nm): S = sum_k c_k b_k with c = A^-1 rgb, A_jk = rgb_j(b_k). So
// to_rgb(from_rgb(c)) = c exactly where no clamping is needed, and white stays flat.
#include <string>
#include <vector>

#include "folio/render/channels.h"

namespace folio::render {

class ColorSystem {
public:
    /// Linear sRGB, three channels.
    static ColorSystem rgb();
    /// One channel per wavelength (nm, ascending). Throws folio::Error when the wavelengths
    /// cannot carry colour (fewer than 3, or not spanning 480..620 nm).
    static ColorSystem spectral(const std::vector<double>& wavelengths_nm);
    /// Whether these wavelengths can carry colour (the condition spectral() checks).
    static bool can_carry_colour(const std::vector<double>& wavelengths_nm, std::string* why = nullptr);

    bool is_spectral() const { return m_spectral; }
    int channels() const { return m_spectral ? static_cast<int>(m_wavelengths_nm.size()) : 3; }
    const std::vector<double>& wavelengths_nm() const { return m_wavelengths_nm; }

    /// A reflectance colour, clamped to [0, 1] per channel.
    Channels from_rgb_reflectance(const Rgb& rgb) const;
    /// An emission colour, clamped to >= 0 per channel.
    Channels from_rgb_emission(const Rgb& rgb) const;
    /// A table's values (one per table wavelength) as channels: in spectral mode a copy, in RGB
    /// mode the mean over wavelengths on all three channels.
    Channels from_table(const double* values, int count) const;
    Channels constant(double value) const { return Channels(channels(), static_cast<float>(value)); }

    Rgb to_rgb(const Channels& c) const;
    /// Luminance Y of the channels (the white has Y = 1).
    double luminance(const Channels& c) const;

    /// CIE 1931 2-degree colour-matching functions at lambda (nm): {xbar, ybar, zbar}.
    static Rgb cie_xyz(double lambda_nm);

private:
    bool m_spectral = false;
    std::vector<double> m_wavelengths_nm;
    std::vector<Rgb> m_to_rgb;      // per channel: its contribution to linear sRGB (white-balanced)
    std::vector<Rgb> m_basis;       // per channel: the three basis functions at its wavelength
    double m_inverse_basis[3][3] = {};
    std::vector<double> m_y;        // per channel: its weight in Y
};

}  // namespace folio::render
