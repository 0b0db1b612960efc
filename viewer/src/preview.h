#pragma once
// What the preview shows and how it maps to the shader's uniforms: the fitted lobes as linear
// sRGB amplitudes, the light, the exposure, and the layout of the two impostors (a sphere in the
// left half of the window, a tilted page in the right half). The CPU reference of the test
// (tests/viewer) uses the same layout.
#include <algorithm>
#include <array>

#include "folio/cie.h"
#include "folio/lobes/fit_model.h"

namespace folio::view {

struct PreviewSettings {
    double light_theta_deg = 35, light_phi_deg = 20;  ///< from the view axis, around it
    double irradiance = 1.0;
    double exposure_stops = 0;
    double ambient = 0.05;
    double page_tilt_deg = 60;  ///< page normal away from the view axis
    bool enabled[kLobeCount] = {true, true, true, true};
};

/// The sphere's impostor: centre and radius in pixels from the window's top left. The views
/// share the window right of `left` pixels (the control panel's width, 0 without controls):
/// the sphere in the first half of that region, the page in the second.
struct Disk {
    double cx, cy, radius;
};
inline Disk sphere_layout(int width, int height, int left = 0) {
    const double w = width - left;
    return {left + w * 0.25, height * 0.5, 0.45 * std::min(w * 0.5, static_cast<double>(height))};
}
inline Disk page_layout(int width, int height, int left = 0) {
    const double w = width - left;
    return {left + w * 0.75, height * 0.5, 0.40 * std::min(w * 0.5, static_cast<double>(height))};
}

/// Unit direction towards the light in view space (x right, y up, z towards the viewer).
Vec3 light_direction(const PreviewSettings& s);

/// Amplitude of each lobe in linear sRGB (0 for lobes the model lacks or the settings disable).
std::array<Rgb3, kLobeCount> lobe_rgb(const FitModel& model, const SpectralWeights& w,
                                      const PreviewSettings& s);

}  // namespace folio::view
