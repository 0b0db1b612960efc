#include "folio/dome_reconstruction.h"

#include <algorithm>
#include <cmath>

#include "folio/conventions.h"
#include "folio/spherical_polygon.h"

namespace folio {

namespace {

/// The range kernel's width in standard errors of the difference (see the header).
constexpr double kRangeSigmas = 2.0;
/// A corner value is at most this many times the smallest leaf at it.
constexpr double kCornerLimit = 1.5;
/// The share of the leaf's sampling density drawn uniformly over its flat triangle.
constexpr double kUniformShare = 0.1;

/// Radon's 7-point rule on a triangle, exact for polynomials of degree 5 (Radon 1948; the
/// barycentric nodes and area weights as tabulated by Dunavant 1985, "High degree efficient
/// symmetrical Gaussian quadrature rules for the triangle"): {b0, b1, b2, weight}.
constexpr double kRadon7[7][4] = {
    {1.0 / 3, 1.0 / 3, 1.0 / 3, 0.225},
    {0.059715871789770, 0.470142064105115, 0.470142064105115, 0.132394152788506},
    {0.470142064105115, 0.059715871789770, 0.470142064105115, 0.132394152788506},
    {0.470142064105115, 0.470142064105115, 0.059715871789770, 0.132394152788506},
    {0.797426985353087, 0.101286507323456, 0.101286507323456, 0.125939180544827},
    {0.101286507323456, 0.797426985353087, 0.101286507323456, 0.125939180544827},
    {0.101286507323456, 0.101286507323456, 0.797426985353087, 0.125939180544827}};

double mean_of(const double* v, size_t n) {
    double s = 0;
    for (size_t i = 0; i < n; ++i)
        s += v[i];
    return s / static_cast<double>(n);
}

/// Density proportional to (1 - x) a + x b on [0, 1], from u (stable where a ~ b; pbrt-v4's
/// SampleLinear, Pharr, Jakob & Humphreys 2023, "Physically Based Rendering", 4th ed., A.4).
double sample_linear(double u, double a, double b) {
    if (u == 0 && a == 0) return 0;
    const double x = u * (a + b) / (a + std::sqrt((1 - u) * a * a + u * b * b));
    return std::min(x, 1.0);
}

/// f near p as a + g . u, u the offset of a point from p in the tangent plane at p, fitted by
/// least squares with weights w_i to values at the points c_i; on return w holds lambda_i with
/// a = sum_i lambda_i y_i (summing to 1). Exact for linear data, where the weighted mean is off by
/// the gradient times the offset of the points' mean from p (large at T-junctions, at the
/// icosahedron's five-leaf vertices and at the horizon, where only one side has points). The
/// weighted mean where the points do not span a plane.
void plane_fit_weights(const Vec3& p, const std::vector<Vec3>& c, std::vector<double>& w) {
    const size_t n = c.size();
    double total = 0;
    for (double x : w)
        total += x;
    if (!(total > 0)) return;
    for (double& x : w)
        x /= total;
    if (n < 3) return;
    const Basis basis(p);
    double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    std::vector<std::array<double, 3>> rows(n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3 d = c[i] - p;
        rows[i] = {1.0, dot(d, basis.s), dot(d, basis.t)};
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                M[a][b] += w[i] * rows[i][a] * rows[i][b];
    }
    // The first row of M^-1 (cofactors), then lambda_i = w_i (M^-1 row_i)_0.
    const double c0 = M[1][1] * M[2][2] - M[1][2] * M[2][1];
    const double c1 = M[1][2] * M[2][0] - M[1][0] * M[2][2];
    const double c2 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
    const double det = M[0][0] * c0 + M[0][1] * c1 + M[0][2] * c2;
    const double scale = M[1][1] + M[2][2];
    if (!(std::fabs(det) > 1e-9 * scale * scale)) return;  // the points (nearly) on a line
    for (size_t i = 0; i < n; ++i)
        w[i] *= (c0 * rows[i][0] + c1 * rows[i][1] + c2 * rows[i][2]) / det;
}

}  // namespace

DomeReconstruction::DomeReconstruction(const TaggedDome& d, const std::vector<Vec3>& up,
                                       const std::vector<uint64_t>& rays, size_t wavelengths,
                                       TableLookup lookup)
    : m_lookup(lookup), m_W(wavelengths), m_leaves(static_cast<size_t>(d.dome.leaf_count())),
      m_incidences(up.size()), m_mesh(d.dome), m_locator(d.dome) {
    m_vertices = static_cast<size_t>(m_mesh.vertex_count());
    const size_t L = m_leaves, W = m_W, I = m_incidences;
    m_solid_angle.resize(L);
    m_corner.resize(L);
    m_dual.resize(L);
    m_plane_normal.resize(L);
    m_plane_distance.resize(L);
    m_area.resize(L);
    m_centre.resize(L);
    for (size_t l = 0; l < L; ++l) {
        m_centre[l] = d.dome.centre(static_cast<int32_t>(l));
        const auto& v = d.dome.leaf(static_cast<int32_t>(l)).v;
        m_corner[l] = v;
        // b_0 = det(v, v1, v2) / det(v0, v1, v2) = v . (v1 x v2) / det, and so on round.
        const double det = dot(v[0], cross(v[1], v[2]));
        m_dual[l] = {cross(v[1], v[2]) / det, cross(v[2], v[0]) / det, cross(v[0], v[1]) / det};
        m_solid_angle[l] = d.dome.solid_angle(static_cast<int32_t>(l));
        const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
        m_area[l] = 0.5 * length(n);
        m_plane_normal[l] = n / length(n);
        m_plane_distance[l] = dot(m_plane_normal[l], v[0]);
    }
    m_value.assign(I * L * W, 0.0);
    m_stderr.assign(I * L * W, 0.0);
    m_omega_p.assign(I * L, 0.0);
    m_energy.assign(I * L, 0.0);
    m_visible_centre.resize(I * L);
    for (size_t k = 0; k < I; ++k)
        for (size_t l = 0; l < L; ++l) {
            const auto& c = m_corner[l];
            m_omega_p[k * L + l] = projected_solid_angle_above(c[0], c[1], c[2], up[k]);
            // Where the values of a leaf the horizon cuts sit: the centre of its part above.
            m_visible_centre[k * L + l] = m_centre[l];
            if (std::min({dot(up[k], c[0]), dot(up[k], c[1]), dot(up[k], c[2])}) < 0) {
                Vec3 sum;
                for (const Vec3& q : clip_to_hemisphere({c[0], c[1], c[2]}, up[k]))
                    sum += q;
                if (length(sum) > 0) m_visible_centre[k * L + l] = normalize(sum);
            }
        }
    // The stored averages, dense; a leaf no ray of k reached holds 0 with the resolution of one ray.
    for (size_t l = 0; l < L; ++l)
        for (uint32_t e = d.leaf_begin[l]; e < d.leaf_begin[l + 1]; ++e)
            for (size_t w = 0; w < W; ++w) {
                m_value[(static_cast<size_t>(d.tag[e]) * L + l) * W + w] = d.value[e * W + w];
                m_stderr[(static_cast<size_t>(d.tag[e]) * L + l) * W + w] = d.stderr_[e * W + w];
            }
    for (size_t k = 0; k < I; ++k)
        for (size_t l = 0; l < L; ++l) {
            const double op = m_omega_p[k * L + l];
            if (!(op > 0)) continue;
            const double one_ray = 1.0 / (static_cast<double>(std::max<uint64_t>(1, rays[k])) * op);
            for (size_t w = 0; w < W; ++w)
                if (!(m_value[(k * L + l) * W + w] > 0) && !(m_stderr[(k * L + l) * W + w] > 0))
                    m_stderr[(k * L + l) * W + w] = one_ray;
        }

    if (lookup == TableLookup::Smooth || lookup == TableLookup::Reciprocal) {
        m_raw_stderr = m_stderr;
        // The ring of each leaf: the leaves sharing a corner with it (itself included).
        m_ring_begin.assign(L + 1, 0);
        for (size_t l = 0; l < L; ++l) {
            std::vector<int32_t> ring;
            for (int32_t c : m_mesh.corners(static_cast<int32_t>(l)))
                for (int32_t m : m_mesh.leaves_at(c))
                    ring.push_back(m);
            std::sort(ring.begin(), ring.end());
            ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
            m_ring.insert(m_ring.end(), ring.begin(), ring.end());
            m_ring_begin[l + 1] = m_ring.size();
        }
        smooth();
    }
    for (size_t k = 0; k < I; ++k)
        for (size_t l = 0; l < L; ++l)
            m_energy[k * L + l] = mean_of(&m_value[(k * L + l) * W], W) * m_omega_p[k * L + l];
    if (lookup != TableLookup::Facets) {
        m_unit.assign(m_vertices, 1.0);
        m_mesh.constrain_hanging(m_unit, 1);
        build_vertices();
        build_bubbles(up);
    }
}

void DomeReconstruction::smooth() {
    const size_t L = m_leaves, W = m_W, R = m_ring.size();
    std::vector<double> value(m_value.size()), var(m_value.size()), weight(R), plane(R), lambda;
    std::vector<Vec3> points;
    m_share.assign(m_incidences * R * W, 0.0);
    m_scale.assign(m_incidences * W, 1.0);
    m_smoothed.assign(m_incidences * L, 0);
    for (size_t k = 0; k < m_incidences; ++k) {
        const auto mean_value = [&](size_t l) { return mean_of(&m_value[(k * L + l) * W], W); };
        const auto mean_stderr = [&](size_t l) { return mean_of(&m_stderr[(k * L + l) * W], W); };
        const auto visible = [&](size_t l) { return m_omega_p[k * L + l] > 0; };
        // The weights (normalised per leaf) and the smoothed values.
        std::fill(weight.begin(), weight.end(), 0.0);
        std::fill(plane.begin(), plane.end(), 0.0);
        for (size_t l = 0; l < L; ++l) {
            if (!visible(l)) continue;  // below the sheet: never looked up
            const double y = mean_value(l), s = mean_stderr(l);
            const size_t begin = m_ring_begin[l], n = m_ring_begin[l + 1] - begin;
            double total = 0;
            for (size_t i = 0; i < n; ++i) {
                const size_t m = static_cast<size_t>(m_ring[begin + i]);
                if (!visible(m)) continue;
                const double dy = mean_value(m) - y, sm = mean_stderr(m);
                const double s2 = kRangeSigmas * kRangeSigmas * (s * s + sm * sm);
                const double range = s2 > 0 ? std::exp(-dy * dy / (2 * s2)) : (dy == 0 ? 1.0 : 0.0);
                weight[begin + i] = m_omega_p[k * L + m] * range;
                total += weight[begin + i];
            }
            for (size_t i = 0; i < n; ++i)
                weight[begin + i] /= total;
            // The plane through the ring with those weights, at the leaf: a gradient (the horizon
            // fall-off, a lobe's flank) does not shift the value as the plain mean would.
            points.resize(n);
            lambda.assign(weight.begin() + static_cast<long>(begin),
                          weight.begin() + static_cast<long>(begin + n));
            for (size_t i = 0; i < n; ++i)
                points[i] = m_visible_centre[k * L + static_cast<size_t>(m_ring[begin + i])];
            plane_fit_weights(m_visible_centre[k * L + l], points, lambda);
            std::copy(lambda.begin(), lambda.end(), plane.begin() + static_cast<long>(begin));
            for (size_t i = 0; i < n; ++i)
                if (static_cast<size_t>(m_ring[begin + i]) != l && weight[begin + i] > 0)
                    m_smoothed[k * L + l] = 1;
            for (size_t w = 0; w < W; ++w) {
                double v = 0;
                for (size_t i = 0; i < n; ++i)
                    v += lambda[i] * m_value[(k * L + static_cast<size_t>(m_ring[begin + i])) * W + w];
                value[(k * L + l) * W + w] = std::max(0.0, v);
            }
        }
        // The coefficients of y'_L on each y_N, the range kernel's own dependence on the data
        // included (the delta method). For weighted least squares d a / d ln w_M = lambda_M r_M,
        // r_M = y_M - (the fitted plane at M), so
        //   d y'_L / d y_N = lambda_N + sum_M lambda_M r_M d ln w_M / d y_N,
        //   d ln w_M / d y_L = -d ln w_M / d y_M = (y_M - y_L) / S_M^2,  S_M^2 = kappa^2 (s_L^2 + s_M^2):
        // the weights follow the data, and a neighbour that happens to lie near y_L counts more,
        // which ties y'_L to y_L. The product r_M (y_M - y_L) is taken at its expectation where
        // the plane fits, s_M^2 (M's own noise in both), not at its realisation, a noisy square.
        for (size_t l = 0; l < L; ++l) {
            if (!visible(l)) continue;
            const double s = mean_stderr(l);
            const size_t begin = m_ring_begin[l], n = m_ring_begin[l + 1] - begin;
            size_t self = 0;
            for (size_t i = 0; i < n; ++i)
                if (static_cast<size_t>(m_ring[begin + i]) == l) self = i;
            double* c = &m_share[(k * R + begin) * W];
            for (size_t i = 0; i < n; ++i) {
                const double lambda_i = plane[begin + i];
                if (lambda_i == 0) continue;
                const size_t m = static_cast<size_t>(m_ring[begin + i]);
                double pull = 0;
                if (i != self) {
                    const double sm = mean_stderr(m);
                    const double s2 = kRangeSigmas * kRangeSigmas * (s * s + sm * sm);
                    pull = s2 > 0 ? lambda_i * sm * sm / s2 : 0.0;
                }
                for (size_t w = 0; w < W; ++w) {
                    c[i * W + w] += lambda_i - pull;
                    c[self * W + w] += pull;
                }
            }
            for (size_t w = 0; w < W; ++w) {
                double v2 = 0;
                for (size_t i = 0; i < n; ++i) {
                    const double sm = m_stderr[(k * L + static_cast<size_t>(m_ring[begin + i])) * W + w];
                    v2 += c[i * W + w] * c[i * W + w] * sm * sm;
                }
                var[(k * L + l) * W + w] = v2;
            }
        }
        // One scale per wavelength over the leaves the smoothing changed keeps the incidence's
        // albedo (a leaf no neighbour joined -- a peak -- keeps its value).
        for (size_t w = 0; w < W; ++w) {
            double before = 0, after = 0;
            for (size_t l = 0; l < L; ++l) {
                if (!m_smoothed[k * L + l]) continue;
                before += m_value[(k * L + l) * W + w] * m_omega_p[k * L + l];
                after += value[(k * L + l) * W + w] * m_omega_p[k * L + l];
            }
            const double scale = after > 0 ? before / after : 1.0;
            m_scale[k * W + w] = scale;
            for (size_t l = 0; l < L; ++l) {
                if (!m_smoothed[k * L + l]) continue;
                value[(k * L + l) * W + w] *= scale;
                var[(k * L + l) * W + w] *= scale * scale;
            }
        }
    }
    m_value = std::move(value);
    for (size_t i = 0; i < var.size(); ++i)
        m_stderr[i] = std::sqrt(var[i]);
}

void DomeReconstruction::vertex_weights(size_t k, int32_t v, const std::vector<int32_t>& leaves,
                                        std::vector<double>& lambda) const {
    // The plane through the leaves at v (weighted by their projected solid angles, a leaf's share
    // of the rays: a sliver the horizon cuts counts little), at v.
    std::vector<Vec3> points(leaves.size());
    lambda.resize(leaves.size());
    for (size_t i = 0; i < leaves.size(); ++i) {
        points[i] = m_visible_centre[index(static_cast<uint16_t>(k), leaves[i])];
        lambda[i] = m_omega_p[index(static_cast<uint16_t>(k), leaves[i])];
    }
    plane_fit_weights(m_mesh.vertex(v), points, lambda);
}

void DomeReconstruction::build_vertices() {
    const size_t L = m_leaves, W = m_W, V = m_vertices;
    m_vertex.assign(m_incidences * V * W, 0.0);
    std::vector<double> values(V * W), lambda;
    std::vector<int32_t> visible;
    m_lambda_begin.assign(V + 1, 0);
    for (size_t v = 0; v < V; ++v)
        m_lambda_begin[v + 1] = m_lambda_begin[v] + m_mesh.leaves_at(static_cast<int32_t>(v)).size();
    m_lambda.assign(m_incidences * m_lambda_begin.back() * W, 0.0);
    m_hanging_of.assign(V, -1);
    for (size_t h = 0; h < m_mesh.hanging().size(); ++h)
        m_hanging_of[static_cast<size_t>(m_mesh.hanging()[h].vertex)] = static_cast<int32_t>(h);
    for (size_t k = 0; k < m_incidences; ++k) {
        std::fill(values.begin(), values.end(), 0.0);
        for (size_t v = 0; v < V; ++v) {
            if (m_mesh.is_hanging(static_cast<int32_t>(v))) continue;
            // The leaves at v that the sheet's side of the dome reaches (a leaf wholly below the
            // horizon is never looked up and holds no estimate, not a zero).
            std::vector<int32_t>& at = visible;
            at.clear();
            const std::vector<int32_t>& all = m_mesh.leaves_at(static_cast<int32_t>(v));
            for (int32_t l : all)
                if (m_omega_p[k * L + static_cast<size_t>(l)] > 0) at.push_back(l);
            if (at.empty()) continue;
            vertex_weights(k, static_cast<int32_t>(v), at, lambda);
            // Per wavelength the estimate, limited; the weights its error propagates with are
            // those of what was kept (a limit binds one leaf's value, times the limit).
            double* kept = &m_lambda[(k * m_lambda_begin.back() + m_lambda_begin[v]) * W];
            for (size_t w = 0; w < W; ++w) {
                double estimate = 0, smallest = HUGE_VAL, largest = -HUGE_VAL;
                size_t at_smallest = 0, at_largest = 0;
                for (size_t i = 0; i < at.size(); ++i) {
                    const double y = m_value[(k * L + static_cast<size_t>(at[i])) * W + w];
                    estimate += lambda[i] * y;
                    if (y < smallest) smallest = y, at_smallest = i;
                    if (y > largest) largest = y, at_largest = i;
                }
                const double upper = std::min(largest, kCornerLimit * smallest);
                const double x = std::clamp(estimate, 0.0, upper);
                values[v * W + w] = x;
                for (size_t i = 0, j = 0; i < all.size(); ++i) {
                    if (!(m_omega_p[k * L + static_cast<size_t>(all[i])] > 0)) continue;
                    double c = lambda[j];
                    if (!(x > 0))
                        c = 0;
                    else if (estimate > upper)
                        c = upper == largest ? (j == at_largest ? 1.0 : 0.0)
                                             : (j == at_smallest ? kCornerLimit : 0.0);
                    kept[i * W + w] = c;
                    ++j;
                }
            }
        }
        m_mesh.constrain_hanging(values, W);
        std::copy(values.begin(), values.end(), m_vertex.begin() + static_cast<long>(k * V * W));
    }
}

void DomeReconstruction::build_bubbles(const std::vector<Vec3>& up) {
    const size_t L = m_leaves, W = m_W;
    m_bubble.assign(m_incidences * L * W, 0.0);
    m_bubble_gain.assign(m_incidences * L, 0.0);
    m_bubble_drop.assign(m_incidences * L, {0, 0, 0});
    m_sampling.assign(m_incidences * L, {1, 1, 1, 0});
    // Cosine-weighted moments over the leaf by Radon's 7-point rule on sub-triangles of the flat
    // triangle, projected (dw = dA h / |p|^3).
    struct Node {
        Vec3 w;
        double weight, bubble;
        std::array<double, 3> b;
    };
    std::vector<Node> shared, clipped;
    using Uv = std::array<double, 2>;  // (beta_1, beta_2) on the flat triangle
    for (size_t l = 0; l < L; ++l) {
        const auto& c = m_corner[l];
        // n x n sub-triangles, n about one per two degrees of the leaf's circumradius.
        const Vec3 centre = normalize(c[0] + c[1] + c[2]);
        const double radius_deg = degrees(std::acos(std::clamp(dot(centre, c[0]), -1.0, 1.0)));
        const int n = std::clamp(static_cast<int>(std::ceil(radius_deg / 2)), 2, 12);
        // Radon's rule on each of the n x n sub-triangles of the (beta_1, beta_2) triangle t.
        const auto integrate_over = [&](const std::array<Uv, 3>& t, std::vector<Node>& nodes) {
            const double t_area = std::fabs((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) -
                                            (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]));
            const double sub_area = m_area[l] * t_area / (n * n);  // t_area: share of the unit triangle
            const auto at = [&](double i, double j) {
                const double a = i / n, b = j / n;
                return Uv{t[0][0] + a * (t[1][0] - t[0][0]) + b * (t[2][0] - t[0][0]),
                          t[0][1] + a * (t[1][1] - t[0][1]) + b * (t[2][1] - t[0][1])};
            };
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n - i; ++j)
                    for (int flip = 0; flip < 2; ++flip) {
                        if (flip == 1 && i + j == n - 1) continue;
                        const std::array<Uv, 3> x =
                            flip ? std::array<Uv, 3>{at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)}
                                 : std::array<Uv, 3>{at(i, j), at(i + 1, j), at(i, j + 1)};
                        for (const auto& q : kRadon7) {
                            const double bi = q[0] * x[0][0] + q[1] * x[1][0] + q[2] * x[2][0];
                            const double bj = q[0] * x[0][1] + q[1] * x[1][1] + q[2] * x[2][1];
                            const Vec3 p = c[0] * (1 - bi - bj) + c[1] * bi + c[2] * bj;
                            const double r = length(p);
                            Node node;
                            node.w = p / r;
                            const Point pt = point(static_cast<int32_t>(l), node.w);
                            node.weight = q[3] * sub_area * m_plane_distance[l] / (r * r * r);
                            node.b = pt.b;
                            node.bubble = pt.bubble;
                            nodes.push_back(node);
                        }
                    }
        };
        shared.clear();
        integrate_over({Uv{0, 0}, Uv{1, 0}, Uv{0, 1}}, shared);
        for (size_t k = 0; k < m_incidences; ++k) {
            const size_t kl = k * L + l;
            if (!(m_omega_p[kl] > 0)) continue;
            const double g[3] = {dot(up[k], c[0]), dot(up[k], c[1]), dot(up[k], c[2])};
            const std::vector<Node>* nodes = &shared;
            if (std::min({g[0], g[1], g[2]}) < 0) {
                // The horizon cuts the leaf along a straight line of the flat triangle (the plane
                // up . w = 0 through the centre meets the triangle's plane in a line): integrate
                // over the part above it exactly, clipped (Sutherland-Hodgman) and fanned.
                const Uv corner_uv[3] = {Uv{0, 0}, Uv{1, 0}, Uv{0, 1}};
                std::vector<Uv> poly;
                for (int e = 0; e < 3; ++e) {
                    const int f = (e + 1) % 3;
                    if (g[e] >= 0) poly.push_back(corner_uv[e]);
                    if ((g[e] >= 0) != (g[f] >= 0)) {
                        const double s = g[e] / (g[e] - g[f]);
                        poly.push_back(Uv{corner_uv[e][0] + s * (corner_uv[f][0] - corner_uv[e][0]),
                                          corner_uv[e][1] + s * (corner_uv[f][1] - corner_uv[e][1])});
                    }
                }
                clipped.clear();
                for (size_t e = 1; e + 1 < poly.size(); ++e)
                    integrate_over({poly[0], poly[e], poly[e + 1]}, clipped);
                nodes = &clipped;
            }
            double op = 0, mb = 0;
            std::array<double, 3> mi{0, 0, 0};
            for (const Node& node : *nodes) {
                const double cos_w = std::max(0.0, dot(up[k], node.w)) * node.weight;
                op += cos_w;
                mb += cos_w * node.bubble;
                for (int i = 0; i < 3; ++i)
                    mi[i] += cos_w * node.b[i];
            }
            const auto& corner = m_mesh.corners(static_cast<int32_t>(l));
            for (int i = 0; i < 3; ++i)
                m_sampling[kl][i] =
                    mean_of(&m_vertex[vertex_index(static_cast<uint16_t>(k), corner[i]) * W], W);
            if (!(mb > 0) || !(op > 0)) continue;
            m_bubble_gain[kl] = op / mb;
            for (int i = 0; i < 3; ++i)
                m_bubble_drop[kl][i] = mi[i] / mb;
            for (size_t w = 0; w < W; ++w) {
                double linear = 0, corners = 0;
                for (int i = 0; i < 3; ++i) {
                    const double x = m_vertex[vertex_index(static_cast<uint16_t>(k), corner[i]) * W + w];
                    linear += mi[i] * x;
                    corners += x / 3;
                }
                // On a whole leaf c = 60 (y - xbar) (the bubble's mean is 1/60). Where the horizon
                // leaves only a sliver of the leaf above it, the bubble is small there and c would
                // grow without bound -- and other incidences, whose horizons differ, look the rest
                // of the leaf up: c is held to that whole-leaf range, and the sliver keeps its
                // average only as far as that allows (its share of the energy is its tiny Op).
                const double bound = 60 * std::max(m_value[kl * W + w], corners);
                m_bubble[kl * W + w] = std::clamp((m_value[kl * W + w] * op - linear) / mb, -bound, bound);
            }
            m_sampling[kl][3] = std::max(0.0, mean_of(&m_bubble[kl * W], W));
        }
    }
}

DomeReconstruction::Point DomeReconstruction::point(int32_t leaf, const Vec3& v) const {
    Point p;
    p.leaf = leaf;
    if (m_lookup == TableLookup::Facets) return p;
    const auto& dual = m_dual[static_cast<size_t>(leaf)];
    p.b = {dot(dual[0], v), dot(dual[1], v), dot(dual[2], v)};
    for (double& b : p.b)
        b = std::max(0.0, b);  // a direction located on an edge may fall a rounding outside
    const auto& corner = m_mesh.corners(leaf);
    p.norm = 0;
    for (int i = 0; i < 3; ++i)
        p.norm += p.b[i] * m_unit[static_cast<size_t>(corner[i])];
    if (!(p.norm > 0)) p.norm = 1;
    p.bubble = p.b[0] * p.b[1] * p.b[2] / p.norm;
    for (double& b : p.b)
        b /= p.norm;
    return p;
}

void DomeReconstruction::values(uint16_t k, const Point& p, double* out) const {
    const size_t kl = index(k, p.leaf), W = m_W;
    if (m_lookup == TableLookup::Facets) {
        std::copy(&m_value[kl * W], &m_value[kl * W] + W, out);
        return;
    }
    const auto& corner = m_mesh.corners(p.leaf);
    const double* x0 = &m_vertex[vertex_index(k, corner[0]) * W];
    const double* x1 = &m_vertex[vertex_index(k, corner[1]) * W];
    const double* x2 = &m_vertex[vertex_index(k, corner[2]) * W];
    const double* c = &m_bubble[kl * W];
    for (size_t l = 0; l < W; ++l)
        out[l] = std::max(0.0, c[l] * p.bubble + p.b[0] * x0[l] + p.b[1] * x1[l] + p.b[2] * x2[l]);
}

double DomeReconstruction::value(uint16_t k, const Point& p, size_t l) const {
    const size_t kl = index(k, p.leaf);
    if (m_lookup == TableLookup::Facets) return m_value[kl * m_W + l];
    const auto& corner = m_mesh.corners(p.leaf);
    double f = m_bubble[kl * m_W + l] * p.bubble;
    for (int i = 0; i < 3; ++i)
        f += p.b[i] * m_vertex[vertex_index(k, corner[i]) * m_W + l];
    return std::max(0.0, f);
}

double DomeReconstruction::value_stderr(uint16_t k, const Point& p, size_t l) const {
    const size_t kl = index(k, p.leaf);
    if (m_lookup == TableLookup::Facets) return m_stderr[kl * m_W + l];
    // f at p is linear in the leaves' values (the limits on the corners aside):
    //   f = sum_i x_i (b_i - B m_i / m_B) + y'_L B Op / m_B,  x_v = sum_M lambda_vM y'_M
    // (a hanging vertex: (x_a + x_b) / |a + b|), and under smoothing y'_M = s_w sum_N share_MN y_N
    // with the stored, independent y_N. Its variance is sum_N A_N^2 sigma_N^2, A the coefficients
    // collected over that chain.
    std::vector<std::pair<int32_t, double>> smoothed;  // (leaf M, coefficient on y'_M)
    const auto add = [](std::vector<std::pair<int32_t, double>>& to, int32_t leaf, double c) {
        for (auto& e : to)
            if (e.first == leaf) {
                e.second += c;
                return;
            }
        to.emplace_back(leaf, c);
    };
    const auto expand = [&](auto&& self, int32_t v, double q) -> void {
        const int32_t h = m_hanging_of[static_cast<size_t>(v)];
        if (h >= 0) {
            const DomeMesh::Hanging& hv = m_mesh.hanging()[static_cast<size_t>(h)];
            const double s = 1.0 / length(m_mesh.vertex(hv.a) + m_mesh.vertex(hv.b));
            self(self, hv.a, q * s);
            self(self, hv.b, q * s);
            return;
        }
        const std::vector<int32_t>& at = m_mesh.leaves_at(v);
        const double* lambda =
            &m_lambda[(k * m_lambda_begin.back() + m_lambda_begin[static_cast<size_t>(v)]) * m_W];
        for (size_t i = 0; i < at.size(); ++i)
            if (lambda[i * m_W + l] != 0) add(smoothed, at[i], q * lambda[i * m_W + l]);
    };
    const auto& corner = m_mesh.corners(p.leaf);
    for (int i = 0; i < 3; ++i)
        expand(expand, corner[i], p.b[i] - p.bubble * m_bubble_drop[kl][i]);
    add(smoothed, p.leaf, p.bubble * m_bubble_gain[kl]);
    double var = 0;
    if (m_lookup == TableLookup::Continuous) {
        for (const auto& [leaf, c] : smoothed) {
            const double s = c * m_stderr[index(k, leaf) * m_W + l];
            var += s * s;
        }
        return std::sqrt(var);
    }
    std::vector<std::pair<int32_t, double>> raw;  // (leaf N, coefficient on y_N)
    const size_t R = m_ring.size();
    for (const auto& [leaf, c] : smoothed) {
        const size_t m = static_cast<size_t>(leaf);
        const double* share = &m_share[(k * R + m_ring_begin[m]) * m_W];
        for (size_t i = 0; i < m_ring_begin[m + 1] - m_ring_begin[m]; ++i)
            if (share[i * m_W + l] != 0)
                add(raw, m_ring[m_ring_begin[m] + i],
                    c * share[i * m_W + l] * (m_smoothed[index(k, leaf)] ? m_scale[k * m_W + l] : 1.0));
    }
    for (const auto& [leaf, c] : raw) {
        const double s = c * m_raw_stderr[index(k, leaf) * m_W + l];
        var += s * s;
    }
    return std::sqrt(var);
}

double DomeReconstruction::density_in_leaf(uint16_t k, const Point& p, const Vec3& v) const {
    const size_t l = static_cast<size_t>(p.leaf);
    if (m_lookup == TableLookup::Facets) return 1.0 / m_solid_angle[l];
    const double cos_plane = dot(m_plane_normal[l], v);
    if (!(cos_plane > 0)) return 0;
    const double r = m_plane_distance[l] / cos_plane;  // |p|, p = v r on the plane
    // beta = b r (the homogeneous coordinates of v scaled onto the plane, so they sum to 1; p.b
    // holds them divided by p.norm).
    const std::array<double, 4>& s = m_sampling[index(k, p.leaf)];
    const double mass = (s[0] + s[1] + s[2]) / 3 + s[3] / 60;  // the shape's integral over A = 1
    double shape = 1;
    if (mass > 0) {
        const double b0 = p.b[0] * p.norm * r, b1 = p.b[1] * p.norm * r, b2 = p.b[2] * p.norm * r;
        shape = (b0 * s[0] + b1 * s[1] + b2 * s[2] + s[3] * b0 * b1 * b2) / mass;
    }
    const double area_density = ((1 - kUniformShare) * shape + kUniformShare) / m_area[l];
    return area_density * r * r * r / m_plane_distance[l];
}

namespace {

/// x in [0, 1] with cdf(x) = u, cdf increasing with derivative pdf: safeguarded Newton steps.
template <class Cdf, class Pdf> double invert_increasing(const Cdf& cdf, const Pdf& pdf, double u, double x) {
    double lo = 0, hi = 1;
    for (int it = 0; it < 60; ++it) {
        const double F = cdf(x) - u;
        if (F > 0)
            hi = x;
        else
            lo = x;
        const double dF = pdf(x);
        double next = dF > 0 ? x - F / dF : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::fabs(next - x) < 1e-14) return next;
        x = next;
    }
    return x;
}

}  // namespace

Vec3 DomeReconstruction::sample_in_leaf(uint16_t k, int32_t leaf, double u1, double u2) const {
    const size_t l = static_cast<size_t>(leaf);
    const auto& c = m_corner[l];
    if (m_lookup == TableLookup::Facets)
        return sample_spherical_triangle(c[0], c[1], c[2], m_solid_angle[l], u1, u2);
    const std::array<double, 4>& s = m_sampling[index(k, leaf)];
    const double linear_mass = (s[0] + s[1] + s[2]) / 3, bubble_mass = s[3] / 60;
    double beta[3];
    const double u = (u1 - kUniformShare) / (1 - kUniformShare);
    const double linear_share = linear_mass / (linear_mass + bubble_mass);
    if (u1 < kUniformShare || !(linear_mass + bubble_mass > 0)) {
        // Uniform over the flat triangle.
        const double r = std::sqrt(linear_mass + bubble_mass > 0 ? u1 / kUniformShare : u1);
        beta[0] = 1 - r;
        beta[1] = r * (1 - u2);
        beta[2] = r * u2;
    } else if (u < linear_share) {
        // Area density ~ sum beta_i s_i through p = (1 - t) c0 + t ((1 - q) c1 + q c2),
        // dA = 2 A t dt dq: the marginal of t is ~ t (s0 (1 - t) + m t), m = (s1 + s2) / 2, with
        // distribution function F(t) = s0 (t^2 / 2 - t^3 / 3) + m t^3 / 3; then q is linear
        // between its two ends.
        const double m = 0.5 * (s[1] + s[2]), total = s[0] / 6 + m / 3;
        const double t = invert_increasing(
            [&](double x) { return (s[0] * (x * x / 2 - x * x * x / 3) + m * x * x * x / 3) / total; },
            [&](double x) { return x * (s[0] * (1 - x) + m * x) / total; }, u / linear_share, std::sqrt(u));
        const double q = sample_linear(u2, s[0] * (1 - t) + t * s[1], s[0] * (1 - t) + t * s[2]);
        beta[0] = 1 - t;
        beta[1] = t * (1 - q);
        beta[2] = t * q;
    } else {
        // Area density ~ beta_0 beta_1 beta_2, the Dirichlet(2, 2, 2) distribution: beta_0 has
        // the Beta(2, 4) law, F(x) = 1 - 5 (1 - x)^4 + 4 (1 - x)^5, and beta_1 / (1 - beta_0) the
        // Beta(2, 2) law, F(x) = 3 x^2 - 2 x^3.
        const double ub = (u - linear_share) / (1 - linear_share);
        // (1 - x)^n by products: std::pow cost more than the rest of this function together.
        const double b0 = invert_increasing(
            [](double x) {
                const double y = 1 - x, y2 = y * y, y4 = y2 * y2;
                return 1 - 5 * y4 + 4 * y4 * y;
            },
            [](double x) {
                const double y = 1 - x;
                return 20 * x * y * y * y;
            },
            ub, 0.3);
        const double t = invert_increasing([](double x) { return x * x * (3 - 2 * x); },
                                           [](double x) { return 6 * x * (1 - x); }, u2, 0.5);
        beta[0] = b0;
        beta[1] = (1 - b0) * t;
        beta[2] = (1 - b0) * (1 - t);
    }
    return normalize(c[0] * beta[0] + c[1] * beta[1] + c[2] * beta[2]);
}

}  // namespace folio
