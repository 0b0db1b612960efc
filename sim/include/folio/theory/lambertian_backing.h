#pragma once
// Flat incoherent cell-wall layers over an ideal Lambertian reflector (albedo 1) in optical
// contact with the lowest wall: the exact answer the `white` backing must reproduce.
//
// Derivation. Number the walls 1..N from the bottom; wall 1 lies on the reflector. Above wall 1's
// top interface (reflectance r, the same from either side by Stokes' relations) the N-1 walls
// form a stack of plates R_s(theta), T_s(theta) at the air angle theta. Every interface is
// parallel, so between two visits to the reflector a ray keeps its angle and its s or p state.
//  * From above at theta_i: the walls above plus wall 1's top reflect
//      R_top = R_s + T_s^2 r / (1 - R_s r)
//    and pass T_in = T_s (1 - r) / (1 - R_s r) into wall 1, which crosses it with
//    g = exp(-a t / cos theta'_i) to the reflector.
//  * The reflector re-emits all it receives as unpolarised Lambertian radiance into the wall:
//    with u = sin^2 theta' the emitted flux is uniform in u on [0, 1]. Seen from inside wall 1 at
//    theta' the system above reflects R_up = r + (1 - r)^2 R_s / (1 - r R_s) and lets
//    T_up = (1 - r) T_s / (1 - r R_s) escape; beyond the critical angle (u > 1/n^2) R_up = 1.
//    Per emitted unit: escape E = <g T_up>, return Q = <g^2 R_up>, averaged over u and over s, p.
//  * The re-emissions form a geometric series, so
//      R = R_top + T_in g E / (1 - Q)     (per polarisation of the incident light).
#include "folio/theory/stack_of_plates.h"

namespace folio::theory {

/// Reflectance of `sheet` (its layers, index, thickness, absorption, incidence) lying on an
/// ideal white Lambertian backing in optical contact. sheet.layers >= 1.
double reflectance_over_lambertian(const SheetSpec& sheet, Polarization pol);

}  // namespace folio::theory
