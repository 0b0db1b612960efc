#pragma once
// Test models built as JSON, the same way users write them, then parsed by parse_model().
#include <string>
#include <vector>

#include "folio/model/model_spec.h"
#include "folio/run/simulate.h"

namespace folio::test {

struct LayersModel {
    int layers = 10;
    double ior = 1.56;
    double thickness_um = 5, gap_um = 5;
    double absorption_per_um = 0.002;
    std::vector<double> theta_deg{0};
    std::vector<double> phi_deg{0};
    std::string polarization = "unpolarized";
    std::string backing = "none";
    std::vector<double> wavelengths_nm{670};
    double tile_um = 100;
};

inline Json layers_json(const LayersModel& m) {
    Json j;
    j["name"] = "test-layers";
    j["light"] = {{"wavelengths_nm", m.wavelengths_nm}, {"polarization", m.polarization}};
    j["incidence"] = {{"theta_deg", m.theta_deg}, {"phi_deg", m.phi_deg}};
    j["rays_per_incidence"] = 10000;
    j["seed"] = 7;
    j["materials"] = {{"cellulose", {{"ior", m.ior}, {"absorption_per_um", m.absorption_per_um}}}};
    j["sample"] = {{"tile_um", {m.tile_um, m.tile_um}},
                   {"backing", m.backing},
                   {"components", Json::array({{{"type", "layers"},
                                                {"count", m.layers},
                                                {"material", "cellulose"},
                                                {"thickness_um", m.thickness_um},
                                                {"gap_um", m.gap_um}}})}};
    return j;
}

inline ModelSpec model_from(const Json& j) {
    return parse_model(j, "test.model.json");
}

inline Report run(const Json& j, int64_t rays, int64_t seed = 7, int threads = 2, bool force_stokes = false) {
    SimOptions o;
    o.rays = rays;
    o.seed = seed;
    o.threads = threads;
    o.force_stokes = force_stokes;
    return simulate(model_from(j), o);
}

/// |x - expected| <= 4 sigma + floor: the Monte Carlo acceptance rule (docs/conventions.md).
inline bool within(double x, double expected, double sigma, double floor = 1e-3) {
    return std::abs(x - expected) <= 4 * sigma + floor;
}

}  // namespace folio::test
