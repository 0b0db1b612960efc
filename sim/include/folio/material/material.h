#pragma once
// Materials of a model (docs/model-file.md): a refractive index, and optionally a Bouguer-Beer
// absorption coefficient (1/um) or an imaginary index k, each constant or spectral. A turbid
// medium (component "turbid") also scatters: a scattering coefficient and the asymmetry g of its
// Henyey-Greenstein phase function.
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "folio/material/spectral_curve.h"

namespace folio {

struct Material {
    std::string name;
    SpectralCurve ior{1.0};
    std::optional<SpectralCurve> k;
    std::optional<SpectralCurve> absorption_per_um;
    std::optional<double> density_g_cm3;             ///< for the sheet's basis weight (model_spec.h)
    std::optional<SpectralCurve> scattering_per_um;  ///< turbid media: mu_s (1/um)
    std::optional<SpectralCurve> hg_g;               ///< turbid media: mean cosine of scattering
};

/// A material evaluated at the model's wavelengths: the optical state a ray needs.
struct Medium {
    std::string name;
    std::vector<std::complex<double>> eta;  ///< n + i k per wavelength
    std::vector<double> absorption_per_um;  ///< Bouguer-Beer coefficient per wavelength
    bool absorbing = false;                 ///< any coefficient > 0
    std::vector<double> scattering_per_um;  ///< turbid media: mu_s per wavelength (else empty)
    std::vector<double> hg_g;               ///< turbid media: Henyey-Greenstein g per wavelength
    bool scattering = false;                ///< any mu_s > 0: the tracer samples free paths
    /// A turbid slab between two full planes with nothing inside (component "turbid"): the
    /// tracer finds its boundary analytically and queries the scene only when a free path
    /// reaches it. slab_top_um <= slab_bottom_um: no such slab.
    double slab_bottom_um = 0, slab_top_um = 0;
    bool is_slab() const { return slab_top_um > slab_bottom_um; }
    /// Same complex index at every wavelength: an interface between a and b has no Fresnel.
    static bool index_matched(const Medium& a, const Medium& b) { return a.eta == b.eta; }
};

/// Evaluates a material at the wavelengths. k contributes the absorption coefficient
/// 4 pi k / lambda (lambda in um) as well as the complex Fresnel coefficients.
/// `where` names the material in errors (e.g. "model.json: materials.cellulose").
Medium evaluate_material(const Material& m, const std::vector<double>& wavelengths_nm,
                         const std::string& where);

/// The built-in "air": ior 1, no absorption.
Material air_material();

}  // namespace folio
