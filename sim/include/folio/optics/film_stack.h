#pragma once
// What a stack of thin films does to a ray that meets it: the films are nanometres thick, so
// the stack is one interface between the media on its two sides whose amplitude coefficients
// (per polarisation and wavelength) replace Fresnel's. Two ways to get them:
//  - analytic (Rouard's recursion, Heavens 1955 "Optical Properties of Thin Solid Films" 4.2):
//      r_j = (rho_j + r_{j+1} e^{2 i d_{j+1}}) / (1 + rho_j r_{j+1} e^{2 i d_{j+1}}),
//      t_j = tau_j t_{j+1} e^{i d_{j+1}} / (1 + rho_j r_{j+1} e^{2 i d_{j+1}}),
//    from the substrate up, rho_j, tau_j the interface coefficients in tilted admittances
//    (eta = N cos(theta) for s, N / cos(theta) for p), d = 2 pi N t cos(theta) / lambda;
//  - branch tracing: every partial wave is followed through every reflection and transmission,
//    and the waves that leave on one side -- all parallel, the films being flat -- are summed as
//    complex amplitudes of their polarisation (Fresnel-Arago: s and p never interfere), until a
//    wave's amplitude falls below a tolerance. It branches exponentially with the films; that is
//    what the analytic mode saves.
// Incoherent films (coherent: false, or optical path 2 N t above the coherence length
// lambda^2 / 10 nm) split the stack: coherent groups give intensities, combined through the
// incoherent films with their single-pass attenuation (the phase between s and p is then lost).
// Conventions match fresnel_amplitudes(): with no film (or zero thickness) the result is
// Fresnel's, rp with the same sign and tp with the same phase.
#include <cstdint>
#include <vector>

#include "folio/optics/fresnel.h"

namespace folio::optics {

enum class FilmMode { Analytic, Branch };

struct FilmLayerIndex {
    Complex n;  ///< at the wavelength
    double thickness_nm = 0;
    bool coherent = true;
};

struct FilmResponse {
    FresnelAmplitudes amp;       ///< rs, rp, ts, tp (conventions of fresnel_amplitudes)
    FresnelIntensities f;        ///< Rs, Rp, Ts, Tp with Rs + Ts <= 1 (films may absorb)
    uint64_t partial_waves = 0;  ///< branch mode: waves followed
};

/// Coherence length rule: a film is coherent when 2 n t <= lambda^2 / 10 nm.
bool film_is_coherent(const FilmLayerIndex& layer, double lambda_nm);

/// The stack `layers` as met by the ray: layers[0] first, from medium n_in into n_out, cos_i
/// the cosine of incidence in n_in (real index part used for the ray's direction).
FilmResponse film_response(const std::vector<FilmLayerIndex>& layers, Complex n_in, Complex n_out,
                           double cos_i, double lambda_nm, FilmMode mode, double branch_tolerance = 1e-6);

}  // namespace folio::optics
