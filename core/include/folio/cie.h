#pragma once
// Colour of a spectrum, shared by the renderer and the viewer: the CIE 1931 2-degree observer
// in the multi-lobe Gaussian fit of Wyman, Sloan & Shirley 2013 ("Simple Analytic
// Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2)),
//   xbar = 1.056 g(599.8, 37.9, 31.0) + 0.362 g(442.0, 16.0, 26.7) - 0.065 g(501.1, 20.4, 26.2)
//   ybar = 0.821 g(568.8, 46.9, 40.5) + 0.286 g(530.9, 16.3, 31.1)
//   zbar = 1.217 g(437.0, 11.8, 36.0) + 0.681 g(459.0, 26.0, 13.8)
//   g(mu, s1, s2)(l) = exp(-(l - mu)^2 / (2 s^2)),  s = s1 for l < mu, else s2,
// XYZ -> linear sRGB by the IEC 61966-2-1 matrix, and the weights that turn values sampled at
// given wavelengths into linear sRGB: trapezoid quadrature normalised so that the flat spectrum
// has Y = 1, and a per-channel white balance that makes it (1, 1, 1).
#include <array>
#include <string>
#include <vector>

namespace folio {

using Rgb3 = std::array<double, 3>;

/// {xbar, ybar, zbar} at lambda (nm).
Rgb3 cie_xyz(double lambda_nm);
Rgb3 xyz_to_linear_srgb(const Rgb3& xyz);

/// Whether values at these wavelengths can carry colour: at least 3, ascending, spanning
/// 480..620 nm (`why` says what is missing).
bool wavelengths_carry_colour(const std::vector<double>& wavelengths_nm, std::string* why = nullptr);

struct SpectralWeights {
    std::vector<Rgb3> rgb;  ///< per wavelength: its contribution to linear sRGB (white-balanced)
    std::vector<double> y;  ///< per wavelength: its weight in Y (sums to 1)
};
/// The weights for these wavelengths; when they cannot carry colour, grey: every wavelength
/// counts 1/n on every channel.
SpectralWeights spectral_weights(const std::vector<double>& wavelengths_nm);

/// Luminance Y of a linear sRGB colour (ITU-R BT.709 primaries, D65): the Y row of the
/// sRGB -> XYZ matrix, Y = 0.2126 R + 0.7152 G + 0.0722 B.
inline double linear_srgb_luminance(double r, double g, double b) {
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

/// Linear sRGB of values sampled at the weights' wavelengths.
Rgb3 spectrum_to_linear_srgb(const SpectralWeights& w, const double* values);

}  // namespace folio
