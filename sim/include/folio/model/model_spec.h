#pragma once
// A model file (*.model.json, docs/model-file.md): light, incidences, rays, materials, the sample's
// components from the bottom up, and the capture settings. Parsing validates everything.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "folio/geometry/component.h"
#include "folio/geometry/sample_scene.h"
#include "folio/material/material.h"
#include "folio/optics/film_stack.h"
#include "folio/polarization.h"
#include "folio/spectrum.h"

namespace folio {

struct Incidence {
    double theta_deg = 0;
    double phi_deg = 0;
};

/// When the main pass stops: after rays_per_incidence rays, or -- in rounds, each incidence on
/// its own -- once the median or the 90th percentile of its reflection facets' relative standard
/// errors is at most target_rel_error (rays_per_incidence then the most it traces).
enum class StopWhen { Rays, Median, P90 };

/// How a path's first draws are made: independent pseudo-random numbers, or randomised
/// quasi-Monte Carlo -- the entry point and the first Fresnel decisions of the rays of each
/// batch of 512 from one Owen-scrambled Sobol' net (sobol.h, capture/ray_points.h), standard
/// errors then from the spread between batches.
enum class Sampling { Random, Sobol };

struct CaptureSpec {
    bool transmission = false;
    StopWhen stop_when = StopWhen::Rays;
    Sampling sampling = Sampling::Random;
    int max_depth = 5;
    double target_rel_error = 0.05;
    /// Pilot rays per incidence of a table capture; 0: a tenth of rays_per_incidence, at least
    /// 20 000 (or all of them) and at most 500 000. The pilot decides how far the dome refines.
    int64_t pilot_rays = 0;
    /// Thin-film stacks: "analytic" (Rouard's recursion) or "branch" (every partial wave).
    optics::FilmMode film_mode = optics::FilmMode::Analytic;
    double film_tolerance = 1e-6;  ///< branch mode: the smallest partial-wave amplitude followed
    /// The user asserts that the sheet is isotropic about its normal although a component says
    /// otherwise: a one-azimuth model then writes an isotropic table that records the assumption.
    bool assume_isotropic = false;
    /// capture.sides "both": the back is captured too (light from below, the sheet open below);
    /// implies the transmission dome.
    bool both_sides = false;
};

struct ModelSpec {
    std::string file;  ///< where it came from, for error messages
    std::string name;
    std::vector<double> wavelengths_nm;
    Polarization polarization = Polarization::Unpolarized;
    std::vector<double> theta_deg{0.0}, phi_deg{0.0};
    int64_t rays_per_incidence = 100000;
    uint64_t seed = 1;
    std::map<std::string, Material> materials;
    double tile_x_um = 100, tile_y_um = 100;
    Backing backing = Backing::None;
    std::vector<std::shared_ptr<Component>> components;
    CaptureSpec capture;
    /// What the model says the sheet weighs and measures (sample.basis_weight_g_m2, caliper_um);
    /// the report sets them beside what the microstructure has (sheet_summary).
    std::optional<double> stated_basis_weight_g_m2, stated_caliper_um;

    /// Every (theta, phi) pair, theta varying fastest within each phi.
    std::vector<Incidence> incidences() const;
    /// One incidence azimuth: the table is isotropic (checked against the components at parse).
    bool isotropic() const { return phi_deg.size() == 1; }
    /// The table's isotropy rests on capture.assume_isotropic, not on the components.
    bool isotropy_assumed() const { return isotropic() && capture.assume_isotropic; }
};

/// The largest ray count per incidence a model or --rays may ask for.
inline constexpr int64_t kMaxRaysPerIncidence = 10'000'000'000;

ModelSpec load_model(const std::string& path);

/// What the built microstructure weighs and measures (after the components were built): its
/// caliper (the sample's height), its basis weight sum_m V_m rho_m / area (1 um of a material of
/// 1 g/cm^3 weighs 1 g/m^2) per material and in all, the materials without a density, and the
/// stated values beside them, with a note when they differ by more than 10 %.
Json sheet_summary(const ModelSpec& model, double caliper_um);
ModelSpec parse_model(const Json& document, const std::string& file);

const char* to_string(Backing b);

}  // namespace folio
