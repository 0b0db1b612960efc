#pragma once
// What a fit is fitted to and judged by: every facet value of every sampled incidence of a
// table, at the facet's centre direction in the sheet frame, with its solid angle and standard
// error; and the error metrics of a model against them.
#include <string>
#include <vector>

#include "folio/brdf_table.h"

namespace folio::fit {

struct FitSample {
    int incidence = 0;            ///< index into the table's incidences
    Vec3 wi, wo;                  ///< sheet frame, both away from the surface
    double solid_angle_sr = 0;    ///< of the facet
    std::vector<double> value;    ///< table BRDF per wavelength (1/sr)
    std::vector<double> stderr_;  ///< its standard error per wavelength
};

/// Facets whose centre lies above 88 deg from the normal are left out (the horizon cuts them).
std::vector<FitSample> collect_samples(const BrdfTable& table);

struct FitErrors {
    /// sqrt(sum Omega (cos (f_model - f_table))^2 / sum Omega (cos f_table)^2): relative,
    /// cosine-weighted L2 over facets and wavelengths.
    double l2_cos = 0;
    /// sqrt(sum Omega (log(1 + cos f_model) - log(1 + cos f_table))^2 / sum Omega) (Loew et al. 2012).
    double log_rmse = 0;
    /// log_rmse over the facets with theta_i and theta_o below 80 deg.
    double log_rmse_below_80 = 0;
};

/// The errors of `model` over `samples`, or over those of one incidence (incidence >= 0).
FitErrors evaluate_errors(const Bsdf& model, const std::vector<FitSample>& samples, int incidence = -1);

}  // namespace folio::fit
