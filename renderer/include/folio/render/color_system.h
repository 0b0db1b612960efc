#pragma once
// How the renderer's channels map to colour.
//
// RGB mode (no spectral tables bound): the channels are linear sRGB; a table is grey, its value
// averaged over its wavelengths -- a one-wavelength table renders without any conversion.
//
// Spectral mode (bound tables share >= 3 wavelengths spanning the visible): one channel per
// table wavelength, converted to linear sRGB with the CIE 1931 observer (folio/cie.h).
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
    std::vector<Rgb> m_to_rgb;  // per channel: its contribution to linear sRGB (white-balanced)
    std::vector<Rgb> m_basis;   // per channel: the three basis functions at its wavelength
    double m_inverse_basis[3][3] = {};
    std::vector<double> m_y;  // per channel: its weight in Y
};

}  // namespace folio::render
