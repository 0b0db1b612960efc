#pragma once
// The analytic lobes' formulas, templated on the scalar so that the fit can differentiate them
// automatically (T = double, or ceres::Jet found by argument-dependent lookup). Local frame of
// conventions.h: z the normal, x the machine direction; wi, wo away from the surface; values are
// f without the cosine and without the amplitude. Every formula avoids the points where a
// derivative would blow up: no atan2 of the azimuth (zero at normal incidence), no square root
// of a quantity that can reach 0, no power of a base that can reach 0.
#include <cmath>

namespace folio::lobes {

template <class T> struct V3 { T x, y, z; };

template <class T> V3<T> v3(T x, T y, T z) {
    return {x, y, z};
}

template <class T> constexpr T pi_v() {
    return T(3.14159265358979323846);
}

template <class T> T max_t(const T& a, const T& b) {
    return a > b ? a : b;
}

/// GGX distribution D(h) for unit h (h.z > 0), Heitz 2014 eq. 85:
///   D = 1 / (pi ax ay (hx^2/ax^2 + hy^2/ay^2 + hz^2)^2)
template <class T> T ggx_distribution(const T& ax, const T& ay, const V3<T>& h) {
    const T x = h.x / ax, y = h.y / ay;
    const T d = x * x + y * y + h.z * h.z;
    return T(1) / (pi_v<T>() * ax * ay * d * d);
}

/// Smith Lambda of the GGX distribution, in the form without cancellation (Heitz 2014 eq. 86):
///   Lambda = a / (2 (1 + sqrt(1 + a))),  a = (wx^2 ax^2 + wy^2 ay^2) / wz^2
template <class T> T ggx_lambda(const T& ax, const T& ay, const V3<T>& w) {
    using std::sqrt;
    const T a = (w.x * w.x * ax * ax + w.y * w.y * ay * ay) / (w.z * w.z);
    return a / (T(2) * (T(1) + sqrt(T(1) + a)));
}

/// GGX reflection with height-correlated masking-shadowing: D G2 / (4 cos_i cos_o). 0 below.
template <class T> T ggx_value(const T& ax, const T& ay, const V3<T>& wi, const V3<T>& wo) {
    using std::sqrt;
    if (!(wi.z > T(0)) || !(wo.z > T(0))) return T(0);
    const V3<T> s{wi.x + wo.x, wi.y + wo.y, wi.z + wo.z};  // s.z > 0: the half vector exists
    const T len = sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
    const V3<T> h{s.x / len, s.y / len, s.z / len};
    const T g2 = T(1) / (T(1) + ggx_lambda(ax, ay, wi) + ggx_lambda(ax, ay, wo));
    return ggx_distribution(ax, ay, h) * g2 / (T(4) * wi.z * wo.z);
}

/// Retro-reflection lobe: GGX composed with the mirror map wo -> (-wo.x, -wo.y, wo.z), so it
/// peaks at wo = wi. The map keeps cosines and solid angles, so the lobe has exactly GGX's
/// albedo (<= 1) and GGX's sampling, mirrored.
template <class T> T retro_value(const T& ax, const T& ay, const V3<T>& wi, const V3<T>& wo) {
    return ggx_value(ax, ay, wi, V3<T>{-wo.x, -wo.y, wo.z});
}

/// Oren-Nayar (1994, qualitative model) without its cosine-albedo rho/pi:
///   (A + B max(0, cos(phi_i - phi_o)) sin(alpha) tan(beta)) / pi,
///   A = 1 - 0.5 s^2 / (s^2 + 0.33),  B = 0.45 s^2 / (s^2 + 0.09),
/// with max(0, cos dphi) sin(alpha) tan(beta) = max(0, wi.x wo.x + wi.y wo.y) / max(wi.z, wo.z)
/// (sin_i sin_o cos dphi = wi.xy . wo.xy, and tan(beta) / sin(beta) = 1 / cos(beta)).
template <class T> T oren_nayar_value(const T& sigma, const V3<T>& wi, const V3<T>& wo) {
    if (!(wi.z > T(0)) || !(wo.z > T(0))) return T(0);
    const T s2 = sigma * sigma;
    const T a = T(1) - T(0.5) * s2 / (s2 + T(0.33));
    const T b = T(0.45) * s2 / (s2 + T(0.09));
    const T c = max_t(T(0), wi.x * wo.x + wi.y * wo.y) / max_t(wi.z, wo.z);
    return (a + b * c) / pi_v<T>();
}

/// Generalised Lafortune lobe (Lafortune et al. 1997), normalised so that its albedo is <= 1
/// for |C_x|, |C_y|, |C_z| <= 1:
///   (n + 1) / (2 pi) max(0, Cx wi.x wo.x + Cy wi.y wo.y + Cz wi.z wo.z)^n
/// The power is exp(n log x) with x floored at 1e-30, so its derivative stays finite.
template <class T>
T lafortune_value(const T& cx, const T& cy, const T& cz, const T& n, const V3<T>& wi, const V3<T>& wo) {
    using std::exp;
    using std::log;
    if (!(wi.z > T(0)) || !(wo.z > T(0))) return T(0);
    const T x = cx * wi.x * wo.x + cy * wi.y * wo.y + cz * wi.z * wo.z;
    if (!(x > T(1e-30))) return T(0);
    return (n + T(1)) / (T(2) * pi_v<T>()) * exp(n * log(x));
}

}  // namespace folio::lobes
