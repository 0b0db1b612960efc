#include "folio/theory/stack_of_plates.h"

#include <cmath>

#include "folio/conventions.h"
#include "folio/optics/fresnel.h"

namespace folio::theory {

namespace {

LayerRT layer_from_r(const SheetSpec& sheet, double r) {
    const double cos_i = std::cos(radians(sheet.theta_deg));
    const double cos_t = optics::snell_cos_t(cos_i, 1.0, sheet.ior);  // into the denser wall: always >= 0
    const double optical_depth = sheet.absorption_per_um * sheet.thickness_um / cos_t;
    return single_layer(r, std::exp(-optical_depth), -std::expm1(-optical_depth));
}

LayerRT mean(const LayerRT& a, const LayerRT& b) {
    return {0.5 * (a.reflectance + b.reflectance), 0.5 * (a.transmittance + b.transmittance),
            0.5 * (a.absorptance + b.absorptance)};
}

}  // namespace

LayerRT sheet_layer(const SheetSpec& sheet, Polarization pol) {
    const double cos_i = std::cos(radians(sheet.theta_deg));
    const optics::FresnelIntensities f = optics::fresnel_intensities(cos_i, 1.0, sheet.ior);
    return layer_from_r(sheet, pol == Polarization::P ? f.Rp : f.Rs);
}

LayerRT stack_of_plates(const SheetSpec& sheet, Polarization pol) {
    if (pol == Polarization::Unpolarized)
        return mean(stack_of_plates(sheet, Polarization::S), stack_of_plates(sheet, Polarization::P));
    return stack_closed_form(sheet_layer(sheet, pol), sheet.layers);
}

LayerRT stack_of_plates_averaged_fresnel(const SheetSpec& sheet) {
    const double cos_i = std::cos(radians(sheet.theta_deg));
    const optics::FresnelIntensities f = optics::fresnel_intensities(cos_i, 1.0, sheet.ior);
    return stack_closed_form(layer_from_r(sheet, f.R_unpolarized()), sheet.layers);
}

LayerRT poisson_sheet(const SheetSpec& sheet, double n_mean, Polarization pol) {
    if (pol == Polarization::Unpolarized)
        return mean(poisson_sheet(sheet, n_mean, Polarization::S),
                    poisson_sheet(sheet, n_mean, Polarization::P));
    const LayerRT layer = sheet_layer(sheet, pol);
    LayerRT out;
    out.reflectance = poisson_formation_reflectance(layer, n_mean);
    out.transmittance = poisson_formation_transmittance(layer, n_mean);
    out.absorptance = std::max(0.0, 1.0 - out.reflectance - out.transmittance);
    return out;
}

}  // namespace folio::theory
