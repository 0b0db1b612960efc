#include "folio/lobes/ggx.h"

#include <algorithm>
#include <cmath>

#include "folio/check.h"
#include "folio/sampling.h"

namespace folio {

GgxShape::GgxShape(double alpha_x, double alpha_y)
    : ax(std::isfinite(alpha_x) ? std::max(alpha_x, 1e-4) : 1.0),
      ay(std::isfinite(alpha_y) ? std::max(alpha_y, 1e-4) : 1.0) {}

double GgxShape::distribution(const Vec3& h) const {
    if (!(h.z > 0)) return 0;
    const double x = h.x / ax, y = h.y / ay;
    const double d = x * x + y * y + h.z * h.z;
    return 1.0 / (kPi * ax * ay * d * d);
}

double GgxShape::lambda(const Vec3& w) const {
    if (!(w.z > 0)) return 0;
    const double a = (w.x * w.x * ax * ax + w.y * w.y * ay * ay) / (w.z * w.z);
    return a / (2 * (1 + std::sqrt(1 + a)));
}

namespace {

// The half vector of two directions above the surface; false when either is below (or they
// cancel).
bool half_vector(const Vec3& wi, const Vec3& wo, Vec3& h) {
    if (!(wi.z > 0) || !(wo.z > 0)) return false;
    const Vec3 sum = wi + wo;
    const double l = length(sum);
    if (!(l > 0)) return false;
    h = sum / l;
    return true;
}

}  // namespace

double GgxShape::value(const Vec3& wi, const Vec3& wo) const {
    Vec3 h;
    if (!half_vector(wi, wo, h)) return 0;
    const double g2 = 1.0 / (1 + lambda(wi) + lambda(wo));
    const double v = distribution(h) * g2 / (4 * wi.z * wo.z);
    FOLIO_DCHECK(!std::isnan(v));  // a NaN is a bug; overflow as cos -> 0 is a limit, kept finite
    return std::isfinite(v) ? v : 0.0;
}

bool GgxShape::sample(const Vec3& wi, double u1, double u2, Vec3& wo) const {
    if (!(wi.z > 0)) return false;
    const double r = std::sqrt(u1 / std::max(1e-300, 1 - u1));
    const double phi = 2 * kPi * u2;
    const Vec3 h = normalize(Vec3{ax * r * std::cos(phi), ay * r * std::sin(phi), 1.0});
    const double wh = dot(wi, h);
    if (!(wh > 0)) return false;
    wo = h * (2 * wh) - wi;
    return wo.z > 0;
}

double GgxShape::pdf(const Vec3& wi, const Vec3& wo) const {
    Vec3 h;
    if (!half_vector(wi, wo, h)) return 0;
    const double wh = dot(wi, h);
    if (!(wh > 0)) return 0;
    const double p = distribution(h) * h.z / (4 * wh);
    FOLIO_DCHECK(!std::isnan(p));
    return std::isfinite(p) ? p : 0.0;
}

GgxLobe::GgxLobe(double alpha_x, double alpha_y, std::vector<double> amplitude)
    : m_shape(alpha_x, alpha_y), m_amplitude(std::move(amplitude)) {}

void GgxLobe::f(const Vec3& wi, const Vec3& wo, double* out) const {
    const double s = shape(wi, wo);
    for (size_t l = 0; l < m_amplitude.size(); ++l)
        out[l] = m_amplitude[l] * s;
}

bool GgxLobe::sample_f(const Vec3& wi, double, double u1, double u2, BxdfSample& out) const {
    out.pdf = 0;
    if (!m_shape.sample(wi, u1, u2, out.wo)) return false;
    out.pdf = pdf(wi, out.wo);
    f(wi, out.wo, out.f.data());
    return out.pdf > 0;
}

double GgxLobe::pdf(const Vec3& wi, const Vec3& wo) const {
    return m_shape.pdf(wi, wo);
}

void LambertLobe::f(const Vec3& wi, const Vec3& wo, double* out) const {
    const bool above = wi.z > 0 && wo.z > 0;
    for (size_t l = 0; l < m_albedo.size(); ++l)
        out[l] = above ? m_albedo[l] * kInvPi : 0.0;
}

bool LambertLobe::sample_f(const Vec3& wi, double, double u1, double u2, BxdfSample& out) const {
    out.pdf = 0;
    if (!(wi.z > 0)) return false;
    out.wo = sample_cosine_hemisphere(u1, u2);
    if (!(out.wo.z > 0)) return false;
    out.pdf = out.wo.z * kInvPi;
    f(wi, out.wo, out.f.data());
    return true;
}

double LambertLobe::pdf(const Vec3& wi, const Vec3& wo) const {
    return (wi.z > 0 && wo.z > 0) ? wo.z * kInvPi : 0.0;
}

}  // namespace folio
