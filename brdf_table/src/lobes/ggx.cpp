#include "folio/lobes/ggx.h"

#include <algorithm>
#include <cmath>

#include "folio/check.h"
#include "folio/conventions.h"
#include "folio/lobes/lobe_math.h"
#include "folio/sampling.h"

namespace folio {
namespace {

lobes::V3<double> v(const Vec3& a) {
    return {a.x, a.y, a.z};
}

// A NaN is a bug; overflow as a cosine goes to 0 is a limit, kept finite.
double finite_or_zero(double x) {
    FOLIO_DCHECK(!std::isnan(x));
    return std::isfinite(x) ? x : 0.0;
}

Spectrum scaled(const std::vector<double>& amplitude, double s) {
    Spectrum out(static_cast<int>(amplitude.size()));
    for (int l = 0; l < out.n; ++l)
        out[l] = amplitude[static_cast<size_t>(l)] * s;
    return out;
}

}  // namespace

GgxShape::GgxShape(double alpha_x, double alpha_y)
    : ax(std::isfinite(alpha_x) ? std::max(alpha_x, 1e-4) : 1.0),
      ay(std::isfinite(alpha_y) ? std::max(alpha_y, 1e-4) : 1.0) {}

double GgxShape::distribution(const Vec3& h) const {
    return h.z > 0 ? lobes::ggx_distribution(ax, ay, v(h)) : 0.0;
}

double GgxShape::lambda(const Vec3& w) const {
    return w.z > 0 ? lobes::ggx_lambda(ax, ay, v(w)) : 0.0;
}

double GgxShape::value(const Vec3& wi, const Vec3& wo) const {
    return finite_or_zero(lobes::ggx_value(ax, ay, v(wi), v(wo)));
}

std::optional<Vec3> GgxShape::sample(const Vec3& fixed, double u1, double u2) const {
    if (!(fixed.z > 0)) return std::nullopt;
    const double r = std::sqrt(u1 / std::max(1e-300, 1 - u1));
    const double phi = 2 * kPi * u2;
    const Vec3 h = normalize(Vec3{ax * r * std::cos(phi), ay * r * std::sin(phi), 1.0});
    const double wh = dot(fixed, h);
    if (!(wh > 0)) return std::nullopt;
    const Vec3 drawn = h * (2 * wh) - fixed;
    if (!(drawn.z > 0)) return std::nullopt;
    return drawn;
}

double GgxShape::pdf(const Vec3& drawn, const Vec3& fixed) const {
    if (!(drawn.z > 0) || !(fixed.z > 0)) return 0;
    const Vec3 sum = drawn + fixed;
    const double l = length(sum);
    if (!(l > 0)) return 0;
    const Vec3 h = sum / l;
    const double wh = dot(fixed, h);
    if (!(wh > 0)) return 0;
    return finite_or_zero(distribution(h) * h.z / (4 * wh));
}

GgxLobe::GgxLobe(double alpha_x, double alpha_y, std::vector<double> amplitude)
    : m_shape(alpha_x, alpha_y), m_amplitude(std::move(amplitude)) {}

Spectrum GgxLobe::f(const Vec3& wi, const Vec3& wo) const {
    return scaled(m_amplitude, shape(wi, wo));
}

double GgxLobe::pdf(const Vec3& wi, const Vec3& wo) const {
    return m_shape.pdf(wi, wo);
}

std::optional<BsdfSample> GgxLobe::sample(const Vec3& wo, double, double u1, double u2) const {
    const std::optional<Vec3> wi = m_shape.sample(wo, u1, u2);
    if (!wi) return std::nullopt;
    return make_sample(*wi, eval(*wi, wo));
}

Spectrum LambertLobe::f(const Vec3& wi, const Vec3& wo) const {
    return scaled(m_albedo, (wi.z > 0 && wo.z > 0) ? kInvPi : 0.0);
}

double LambertLobe::pdf(const Vec3& wi, const Vec3& wo) const {
    return wo.z > 0 ? cosine_hemisphere_pdf(wi.z) : 0.0;
}

std::optional<BsdfSample> LambertLobe::sample(const Vec3& wo, double, double u1, double u2) const {
    if (!(wo.z > 0)) return std::nullopt;
    const Vec3 wi = sample_cosine_hemisphere(u1, u2);
    return make_sample(wi, eval(wi, wo));
}

}  // namespace folio
