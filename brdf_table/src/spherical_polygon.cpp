#include "folio/spherical_polygon.h"

#include <algorithm>
#include <cmath>

namespace folio {

std::vector<Vec3> clip_to_hemisphere(const std::vector<Vec3>& poly, const Vec3& n) {
    std::vector<Vec3> out;
    const size_t count = poly.size();
    for (size_t i = 0; i < count; ++i) {
        const Vec3& a = poly[i];
        const Vec3& b = poly[(i + 1) % count];
        const double sa = dot(n, a), sb = dot(n, b);
        if (sa >= 0) out.push_back(a);
        if ((sa >= 0) != (sb >= 0)) {
            // The point of the arc on the horizon: sa b - sb a is on the arc's great circle and
            // on n.w = 0, and between a and b since sa and sb have opposite signs.
            const Vec3 p = b * sa - a * sb;
            const double l = length(p);
            if (l > 0) out.push_back(sa >= 0 ? p / l : -p / l);
        }
    }
    // Drop repeated vertices (vertices exactly on the horizon).
    std::vector<Vec3> clean;
    for (const Vec3& v : out)
        if (clean.empty() || length(v - clean.back()) > 1e-15) clean.push_back(v);
    if (clean.size() > 1 && length(clean.front() - clean.back()) <= 1e-15) clean.pop_back();
    if (clean.size() < 3) clean.clear();
    return clean;
}

double projected_solid_angle(const std::vector<Vec3>& poly, const Vec3& n) {
    double sum = 0;
    const size_t count = poly.size();
    for (size_t i = 0; i < count; ++i) {
        const Vec3& a = poly[i];
        const Vec3& b = poly[(i + 1) % count];
        const Vec3 c = cross(a, b);
        const double s = length(c);
        if (s <= 0) continue;
        const double theta = std::atan2(s, dot(a, b));
        sum += theta * dot(n, c / s);
    }
    return std::max(0.0, 0.5 * sum);
}

double projected_solid_angle_above(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n) {
    const std::vector<Vec3> clipped = clip_to_hemisphere({a, b, c}, n);
    return clipped.empty() ? 0.0 : projected_solid_angle(clipped, n);
}

Vec3 sample_spherical_triangle(const Vec3& A, const Vec3& B, const Vec3& C, double area, double u1,
                               double u2) {
    // Arvo's algorithm: pick the sub-triangle A B' C_hat of area u1 * area, then a point on the
    // arc from B to C_hat by u2 in cos(angle).
    const auto safe_normalize = [](const Vec3& v) {
        const double l = length(v);
        return l > 0 ? v / l : Vec3{0, 0, 1};
    };
    const double cos_c = dot(A, B), cos_b = dot(A, C);
    // Angle alpha at vertex A.
    const Vec3 nAB = safe_normalize(cross(A, B)), nAC = safe_normalize(cross(A, C));
    const double cos_alpha = std::clamp(dot(nAB, nAC), -1.0, 1.0);
    const double alpha = std::acos(cos_alpha);
    const double sin_alpha = std::sin(alpha);
    const double area_hat = u1 * area;
    const double s = std::sin(area_hat - alpha), t = std::cos(area_hat - alpha);
    const double u = t - cos_alpha;
    const double v = s + sin_alpha * cos_c;
    const double q_den = (v * s + u * t) * sin_alpha;
    double q = q_den != 0 ? ((v * t - u * s) * cos_alpha - v) / q_den : 1.0;
    q = std::clamp(q, -1.0, 1.0);
    const Vec3 C_perp = safe_normalize(C - A * cos_b);
    const Vec3 C_hat = A * q + C_perp * std::sqrt(std::max(0.0, 1 - q * q));
    const double z = 1 - u2 * (1 - dot(C_hat, B));
    const Vec3 Ch_perp = safe_normalize(C_hat - B * dot(C_hat, B));
    return safe_normalize(B * z + Ch_perp * std::sqrt(std::max(0.0, 1 - z * z)));
}

}  // namespace folio
