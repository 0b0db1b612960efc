#include "preview.h"

#include <cmath>

#include "folio/conventions.h"

namespace folio::view {

Vec3 light_direction(const PreviewSettings& s) {
    const double t = radians(s.light_theta_deg), p = radians(s.light_phi_deg);
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

std::array<Rgb3, kLobeCount> lobe_rgb(const FitModel& model, const SpectralWeights& w,
                                      const PreviewSettings& s) {
    std::array<Rgb3, kLobeCount> out{};
    for (int l = 0; l < kLobeCount; ++l) {
        if (!model.params().lobes.contains(static_cast<Lobe>(l)) || !s.enabled[l]) continue;
        out[static_cast<size_t>(l)] =
            spectrum_to_linear_srgb(w, model.params().amplitude(static_cast<Lobe>(l)).data());
    }
    return out;
}

}  // namespace folio::view
