#pragma once
// Monte Carlo transport of one ray through the sample: per-wavelength
// weights, a Stokes vector only when polarisation matters, Fresnel branching by probability,
// Bouguer-Beer attenuation, Russian roulette with weight compensation, periodic tile walls, and
// safety caps whose terminated energy is reported as lost.
#include <array>
#include <cstdint>

#include "folio/geometry/sample_scene.h"
#include "folio/model/model_spec.h"
#include "folio/optics/film_stack.h"
#include "folio/optics/mueller.h"
#include "folio/rng.h"

namespace folio {

/// How polarisation is carried. Scalar modes are exact only where s and p never mix.
enum class PolarizationMode {
    Stokes,        ///< full Stokes vector, Mueller matrices rotated into each plane of incidence
    ScalarS,       ///< s light on a scene where it stays s
    ScalarP,       ///< p light on a scene where it stays p
    ScalarSP,      ///< unpolarised as s and p traced separately (alternate rays)
    ScalarNormal,  ///< normal incidence where every interaction is at normal incidence (Rs = Rp)
};
const char* to_string(PolarizationMode m);

struct TransportLimits {
    int64_t max_segments = 2'000'000;  ///< per path; then the remaining weight is lost
    int64_t max_wraps = 200'000;       ///< crossings of the tile's side walls per path
    double roulette_threshold = 0.05;  ///< below this weight a path plays Russian roulette
};

/// Everything a path needs that does not change from ray to ray of one incidence.
struct PathSetup {
    Vec3 wi;      ///< towards the light (unit, local frame; below the sheet when from_below)
    Vec3 s_axis;  ///< s polarisation axis of the incident light
    optics::Stokes incident_stokes = optics::kUnpolarized;
    PolarizationMode mode = PolarizationMode::Stokes;
    int wavelengths = 1;      ///< number of wavelengths in the model
    bool dispersive = false;  ///< refractive indices vary with wavelength: one wavelength per ray
    optics::FilmMode film_mode = optics::FilmMode::Analytic;  ///< how thin-film stacks are evaluated
    double film_tolerance = 1e-6;                             ///< branch mode: smallest partial wave followed
    TransportLimits limits;
    /// Stokes mode: turn the Stokes vector into each interface's plane of incidence (always, for
    /// physics). False only in the validation test that shows what ignoring the turn costs.
    bool rotate_stokes = true;
    /// The light arrives from below (wi.z < 0) and enters through the floor, which must be open
    /// to air (backing none, no halfspace): a capture of the sheet's back.
    bool from_below = false;
    /// A pad of this many copies of the sheet stacked with air between them (a sheet's floor
    /// must be open to air): what leaves one copy downwards enters the next one's top, what
    /// leaves upwards enters the one above through its floor, each time at a random place of the
    /// tile, so the copies are independent realisations of the same sheet. 1: the sheet alone.
    int pad_sheets = 1;
    /// Under the lowest sheet of the pad lies an ideal white Lambertian reflector of albedo 1
    /// (depolarising), an air gap away, instead of nothing.
    bool white_under_pad = false;
};

enum class ExitKind { Top, Bottom, Absorbed, Lost };

struct PathOutcome {
    ExitKind kind = ExitKind::Absorbed;
    Vec3 direction;                                  ///< exit direction (Top, Bottom)
    int first_wavelength = 0, wavelength_count = 0;  ///< the wavelengths the ray carried
    /// Energy per carried wavelength that left (Top, Bottom) or was lost, of the 1 each carried
    /// wavelength brought in; 0 when the ray was absorbed.
    std::array<double, kMaxWavelengths> weight{};
    int64_t segments = 0;  ///< ray-scene queries
};

/// The first draws of a path from a quasi-random point (capture/ray_points.h): u[0], u[1] place
/// its entry on the tile, u[2..count) decide its first Fresnel branchings in turn; every later
/// draw comes from the path's Rng.
struct PathDraws {
    static constexpr int kMax = 8;
    std::array<double, kMax> u{};
    int count = 0;
};

/// Traces ray number ray_index (selects s or p in ScalarSP, the wavelength when dispersive);
/// draws, when given, are its first draws.
void trace_path(const SampleScene& scene, const PathSetup& setup, int64_t ray_index, Rng& rng,
                PathOutcome& out, const PathDraws* draws = nullptr);

}  // namespace folio
