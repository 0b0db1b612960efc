#pragma once
// Fits the analytic lobes (fit_model.h) to a table with Ceres: automatic differentiation,
// bounded parameters (log roughness; amplitudes in [0, 1], each lobe's albedo being <= 1),
// residuals in log-relative form (Loew et al. 2012, "BRDF models for accurate and efficient
// rendering of glossy surfaces"):
//   r = w (log(1 + cos_o f_model) - log(1 + cos_o f_table)),
//   w = sqrt(Omega / (sigma_log^2 + tau^2)),  sigma_log = cos_o sigma / (1 + cos_o f_table), tau = 0.01,
// so each facet counts by its solid angle and by how well the table knows it; an optional
// Cauchy loss for noisy tables; every incidence jointly; shapes shared across wavelengths,
// amplitudes per wavelength; several starts (initial roughnesses, and with model "auto" the lobe
// kinds), keeping the best.
#include <string>
#include <vector>

#include "folio/fit/fit_samples.h"
#include "folio/lobes/fit_model.h"

namespace folio::fit {

struct FitOptions {
    std::string model = "lambert+ggx+retro";  ///< a LobeParams model name, or "auto"
    std::vector<double> initial_roughness{0.05, 0.15, 0.4};
    bool robust = false;  ///< Cauchy loss on the residuals
    double robust_scale = 0.1;
    int max_iterations = 200;
    int threads = 2;
};

struct FitStart {
    std::string model;
    double initial_roughness = 0;
    double cost = 0;
    int iterations = 0;
};

struct FitResult {
    LobeParams params;
    FitErrors errors;
    std::vector<FitErrors> per_incidence;  ///< in the table's incidence order
    std::vector<FitStart> starts;
    double seconds = 0;
    size_t samples = 0;  ///< facet values fitted (facets x wavelengths)
};

FitResult fit_table(const BrdfTable& table, const FitOptions& options);

}  // namespace folio::fit
