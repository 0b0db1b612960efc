#pragma once
// Adding-doubling (van de Hulst 1980; Prahl 1995) for a homogeneous turbid slab with Fresnel
// faces, lit by a collimated beam at normal incidence: total reflectance (specular included)
// and transmittance, an oracle independent of Folio's Monte Carlo transport.
//
// Method. The light is described by its flux in 2 (N + 1) streams per hemisphere: N
// Gauss-Legendre cosines inside the slab plus the collimated beam along the normal, each split
// into s and p polarisation with respect to its (vertical) plane of incidence -- the faces are
// parallel, so reflection between them keeps s as s and p as p, while a scattering takes the
// total intensity and sends half into each (the scalar, depolarising phase function of the
// `turbid` component). A slab of optical depth delta = tau / 2^k is a thin layer:
//   R[i, j] = w_i 2 pi a delta P-(mu_i, mu_j) / mu_j,
//   T[i, j] = w_i 2 pi a delta P+(mu_i, mu_j) / mu_j + [i = j] exp(-delta / mu_i)
// (P+- the Henyey-Greenstein phase function averaged over azimuth, forward and backward; each
// column's scattering renormalised so the quadrature conserves energy), and k doublings give the
// slab:  T2 = T (1 - R R)^-1 T,  R2 = R + T (1 - R R)^-1 R T.  The faces reflect each stream by
// its Fresnel R_s or R_p (total internal reflection included) and the fluxes between them solve
// one linear system.
#include <vector>

namespace folio::theory {

struct SlabSpec {
    double tau = 1;        ///< optical depth (mu_s + mu_a) d
    double albedo = 1;     ///< mu_s / (mu_s + mu_a)
    double g = 0;          ///< Henyey-Greenstein asymmetry
    double n_slab = 1;     ///< the slab's index
    double n_outside = 1;  ///< the medium above and below
    int streams = 32;      ///< Gauss-Legendre cosines per hemisphere
};

struct SlabRT {
    double reflectance = 0, transmittance = 0;  ///< all the light, specular and unscattered included
};

/// Collimated, unpolarised light at normal incidence on the slab.
SlabRT adding_doubling_slab(const SlabSpec& slab);

/// The diffuse light leaving an index-matched slab (n_slab == n_outside; std::invalid_argument
/// otherwise) lit at normal incidence: its radiance per unit incident flux at each stream's
/// cosine mu (ascending), reflected and transmitted, the unscattered beam's flux and the totals. These are
/// the angular distributions van de Hulst (1980) tabulates from the same doubling.
struct SlabAngular {
    std::vector<double> mu, weight, reflected, transmitted;  ///< per stream: cosine, quadrature weight
    double unscattered = 0;
    SlabRT totals;  ///< what adding_doubling_slab gives, from the same solution
    /// 2 pi int I(mu) mu dmu over [mu_lo, mu_hi] of `reflected` or `transmitted`: each stream's
    /// flux spread evenly over its quadrature cell.
    double band_flux(const std::vector<double>& radiance, double mu_lo, double mu_hi) const;
};
SlabAngular adding_doubling_angular(const SlabSpec& slab);

/// Inverse adding-doubling (after Prahl's IAD): the optical depth and albedo of the slab (its g,
/// indices and streams as given) that reflect R and transmit T at normal incidence. For each
/// albedo the depth matching T is found by regula falsi (Illinois) in log tau (T falls with
/// tau), and the albedo by the same on R (R rises with the albedo at T's depth). `converged` is false when no
/// slab of that g and index gives the pair (R below the faces' own reflection, R + T > 1, ...): the returned
/// slab is then the nearest the search reached.
struct SlabFit {
    double tau = 0, albedo = 0;
    SlabRT achieved;
    bool converged = false;
};
SlabFit inverse_adding_doubling(double reflectance, double transmittance, const SlabSpec& shape);

}  // namespace folio::theory
