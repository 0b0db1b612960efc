#include "folio/baked_table.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <thread>

#include "folio/conventions.h"
#include "folio/error.h"

namespace folio {

namespace {

constexpr double kBelowFour = 4.0 - 4.0 * std::numeric_limits<double>::epsilon();

/// The pseudo-angle of (x, y) in [0, 4): y / (|x| + |y|) in the first quadrant, 1 + |x| / (|x| +
/// |y|) in the second, 2 + |y| / ... in the third, 3 + x / ... in the fourth; increasing with the
/// azimuth, 0 along +x, and 0 for the zero vector.
double pseudo_angle(double x, double y) {
    // On |x| + |y| = 1 the first quadrant's p = y = 1 - x and the second's 1 - x; the third's
    // 2 - y = 3 + x and the fourth's 3 + x: one choice on the sign of y.
    const double d = std::fabs(x) + std::fabs(y);
    const double xn = d > 0 ? x / d : 1.0;
    const double p = y >= 0 ? 1 - xn : 3 + xn;
    return std::min(p, kBelowFour);
}

/// Its inverse: the unit azimuth of the pseudo-angle p in [0, 4).
void azimuth_of(double p, double& x, double& y) {
    const int q = std::clamp(static_cast<int>(p), 0, 3);
    const double f = p - q;
    double a = 1 - f, b = f;  // the first quadrant's (x, y), on |x| + |y| = 1
    switch (q) {
    case 1:
        a = -f, b = 1 - f;
        break;
    case 2:
        a = f - 1, b = -f;
        break;
    case 3:
        a = f, b = f - 1;
        break;
    default:
        break;
    }
    const double n = 1 / std::sqrt(a * a + b * b);
    x = a * n;
    y = b * n;
}

/// dp / dalpha at the azimuth of (x, y): 1 / (|x| + |y|)^2 for the unit azimuth (in the first
/// quadrant p = tan / (1 + tan) of alpha; 1 at the pole, where the azimuth is arbitrary).
double pseudo_angle_rate(double x, double y) {
    const double r2 = x * x + y * y;
    if (!(r2 > 0)) return 1;
    const double l1 = std::fabs(x) + std::fabs(y);
    return r2 / (l1 * l1);
}

/// The variable the nodes across theta_i are spaced and interpolated in, from cos and sin theta_i:
/// (sin theta + 1 - sqrt(cos theta)) / 2. Near normal incidence it is ~theta / 2 (1 - sqrt(cos)
/// alone, ~theta^2 / 4, would leave 0-20 deg to one interval, across which the horizon turns by
/// 20 deg); near grazing 1 - sqrt(cos) takes over, its nodes closest where Fresnel's terms change
/// fastest (brdf_table.h).
double theta_knot(double c, double s) {
    return 0.5 * (s + 1 - std::sqrt(std::max(0.0, c)));
}

constexpr double kLastThetaDeg = 89.5;  // the last theta node; beyond, theta is clamped
constexpr size_t kKnotBins = 256;       // of the lookup from the knot to its interval
constexpr size_t kPhiBins = 256;        // and from phi to its interval
constexpr size_t kRingBins = 8192;      // and from sin(rho / 2) to its ring
constexpr size_t kPseudoBins = 1024;    // and from the pseudo-angle to the azimuth
constexpr double kHorizonZ = 1e-4;      // where a node beyond the horizon takes its value
constexpr double kUniformShare = 0.1;   // of each cell distribution: uniform in solid angle

/// floor(x) for x in [0, n] as an index, at most n (through a signed conversion: one instruction,
/// where converting a double to an unsigned 64-bit integer takes a branch on x86-64).
size_t bin_of(double x, size_t n) {
    return static_cast<size_t>(std::min(static_cast<int64_t>(std::max(0.0, x)), static_cast<int64_t>(n)));
}

/// Vose's alias table of the weights w (not all zero).
void alias_table(const std::vector<double>& w, float* probability, uint32_t* alias) {
    const size_t n = w.size();
    double total = 0;
    for (double x : w)
        total += x;
    std::vector<double> scaled(n);
    std::vector<uint32_t> small, large;
    for (size_t i = 0; i < n; ++i) {
        scaled[i] = w[i] / total * static_cast<double>(n);
        (scaled[i] < 1 ? small : large).push_back(static_cast<uint32_t>(i));
    }
    while (!small.empty() && !large.empty()) {
        const uint32_t s = small.back(), l = large.back();
        small.pop_back();
        probability[s] = static_cast<float>(scaled[s]);
        alias[s] = l;
        scaled[l] = scaled[l] + scaled[s] - 1;
        if (scaled[l] < 1) {
            large.pop_back();
            small.push_back(l);
        }
    }
    for (uint32_t i : large) {
        probability[i] = 1;
        alias[i] = i;
    }
    for (uint32_t i : small) {  // what rounding left
        probability[i] = 1;
        alias[i] = i;
    }
}

}  // namespace

double BakedTable::ring_angle(int i, int rings) {
    // rho(x) = rho_c (x / x_c)^2 up to x_c, then linear with the same slope s = 2 rho_c / x_c, and
    // rho(1) = pi: rho_c = s - pi, x_c = 2 rho_c / s; s = 1.1 pi.
    constexpr double slope = 1.1 * kPi, rho_c = slope - kPi, x_c = 2 * rho_c / slope;
    const double x = static_cast<double>(i) / (rings - 1);
    if (i + 1 >= rings) return kPi;
    return x <= x_c ? rho_c * (x / x_c) * (x / x_c) : rho_c + slope * (x - x_c);
}

BakedTable::BakedTable(std::shared_ptr<const BrdfTable> table, BakeResolution resolution, int threads)
    : BakedTable(table.get(), resolution, threads) {
    m_owner = std::move(table);
}

BakedTable::BakedTable(const BrdfTable* table, BakeResolution resolution, int threads)
    : m_table(table), m_res(resolution) {
    if (!m_table) throw Error("BakedTable: no table");
    if (m_res.thetas < 2 || m_res.rings < 3 || m_res.azimuths < 8)
        throw Error("BakedTable: the resolution must have thetas >= 2, rings >= 3 and azimuths >= 8, got " +
                    std::to_string(m_res.thetas) + ", " + std::to_string(m_res.rings) + " and " +
                    std::to_string(m_res.azimuths));
    const TableData& d = m_table->data();
    m_W = m_table->wavelength_count();
    m_isotropic = d.isotropic;
    m_transmits = d.has_transmission;
    for (const TableIncidence& inc : d.incidences) {
        const double p = radians(inc.phi_deg);
        if (std::find(m_phis.begin(), m_phis.end(), p) == m_phis.end()) m_phis.push_back(p);
    }
    std::sort(m_phis.begin(), m_phis.end());
    if (m_isotropic) m_phis.resize(1);
    // The theta nodes: the table's sampled thetas (where the bake is then exact in theta, as the
    // table is) and, between them, as many as keep every interval within 1 / (thetas - 1) of
    // the knot range.
    const auto knot_of = [](double theta) { return theta_knot(std::cos(theta), std::sin(theta)); };
    const double last = radians(kLastThetaDeg), range = knot_of(last);
    std::vector<double> fixed{0.0, last};
    for (const TableIncidence& inc : d.incidences)
        if (radians(inc.theta_deg) > 0 && radians(inc.theta_deg) < last)
            fixed.push_back(radians(inc.theta_deg));
    std::sort(fixed.begin(), fixed.end());
    fixed.erase(std::unique(fixed.begin(), fixed.end()), fixed.end());
    for (size_t i = 0; i + 1 < fixed.size(); ++i) {
        const double a = knot_of(fixed[i]), b = knot_of(fixed[i + 1]);
        const int pieces =
            std::max(1, static_cast<int>(std::ceil((b - a) / range * (m_res.thetas - 1) - 1e-9)));
        for (int p = 0; p < pieces; ++p) {
            // theta of the knot a + (b - a) p / pieces, by bisection in theta
            const double target = a + (b - a) * p / pieces;
            double lo = fixed[i], hi = fixed[i + 1];
            for (int it = 0; it < 60; ++it) {
                const double mid = 0.5 * (lo + hi);
                (knot_of(mid) < target ? lo : hi) = mid;
            }
            m_node_theta.push_back(p == 0 ? fixed[i] : 0.5 * (lo + hi));
        }
    }
    m_node_theta.push_back(last);
    for (double t : m_node_theta)
        m_node_knot.push_back(knot_of(t));
    m_knot_scale = static_cast<double>(kKnotBins) / range;
    m_knot_bin.resize(kKnotBins + 1);
    for (size_t b = 0, n = 0; b <= kKnotBins; ++b) {
        while (n + 2 < m_node_knot.size() && m_node_knot[n + 1] <= static_cast<double>(b) / m_knot_scale)
            ++n;
        m_knot_bin[b] = static_cast<uint16_t>(n);
    }
    for (size_t n = 0; n + 1 < m_node_knot.size(); ++n)
        m_knot_inverse_span.push_back(1 / (m_node_knot[n + 1] - m_node_knot[n]));
    const size_t P = m_phis.size();
    m_phi_ext.push_back(m_phis[P - 1] - 2 * kPi);
    m_phi_ext.insert(m_phi_ext.end(), m_phis.begin(), m_phis.end());
    m_phi_ext.push_back(m_phis[0] + 2 * kPi);
    for (size_t k = 0; k + 1 < m_phi_ext.size(); ++k)
        m_phi_inverse_span.push_back(1 / (m_phi_ext[k + 1] - m_phi_ext[k]));
    m_phi_scale = static_cast<double>(kPhiBins) / (2 * kPi);
    for (size_t b = 0; b <= kPseudoBins; ++b) {
        double x = 1, y = 0;
        azimuth_of(4.0 * static_cast<double>(b) / kPseudoBins, x, y);
        const double a = std::atan2(y, x);
        m_azimuth_of_bin.push_back(b == kPseudoBins ? 2 * kPi : a < 0 ? a + 2 * kPi : a);
    }
    m_phi_bin.resize(kPhiBins + 1);
    for (size_t b = 0, k = 0; b <= kPhiBins; ++b) {
        while (k + 1 < P + 1 && m_phi_ext[k + 1] <= static_cast<double>(b) / m_phi_scale)
            ++k;
        m_phi_bin[b] = static_cast<uint16_t>(k);
    }
    for (int i = 0; i < m_res.rings; ++i) {
        const double rho = ring_angle(i, m_res.rings);
        m_ring_z.push_back(i + 1 == m_res.rings ? -1.0 : std::cos(rho));
        m_ring_sin.push_back(i + 1 == m_res.rings ? 0.0 : std::sin(rho));
        m_ring_h.push_back(i + 1 == m_res.rings ? 1.0 : std::sin(0.5 * rho));
    }
    for (int i = 0; i + 1 < m_res.rings; ++i)
        m_ring_inverse_span.push_back(
            1 / (m_ring_h[static_cast<size_t>(i) + 1] - m_ring_h[static_cast<size_t>(i)]));
    m_ring_bin.resize(kRingBins + 1);
    for (size_t b = 0, i = 0; b <= kRingBins; ++b) {
        while (i + 2 < m_ring_h.size() && m_ring_h[i + 1] <= static_cast<double>(b) / kRingBins)
            ++i;
        m_ring_bin[b] = static_cast<uint16_t>(i);
    }
    for (int k = 0; k < m_res.azimuths; ++k) {
        double x = 0, y = 0;
        azimuth_of(4.0 * k / m_res.azimuths, x, y);
        m_azimuth_x.push_back(x);
        m_azimuth_y.push_back(y);
    }
    m_grid_stride =
        static_cast<size_t>(m_res.rings) * static_cast<size_t>(m_res.azimuths) * static_cast<size_t>(m_W);
    const auto t0 = std::chrono::steady_clock::now();
    bake(threads);
    m_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (m_table->back()) {
        m_back.reset(new BakedTable(m_table->back(), m_res, threads));
        m_seconds += m_back->m_seconds;
    }
}

inline BakedTable::Frame BakedTable::frame_of(const Vec3& wi) {
    // wi is a unit vector: no normalisation beyond clamping the cosine.
    Frame f;
    const double sxy = std::sqrt(wi.x * wi.x + wi.y * wi.y);
    f.c = std::clamp(wi.z, 0.0, 1.0);
    f.s = std::min(sxy, 1.0);
    if (sxy > 0) {
        const double inv = 1 / sxy;
        f.cp = wi.x * inv;
        f.sp = wi.y * inv;
    }
    return f;
}

inline Vec3 BakedTable::dome_direction(const Frame& f, const Vec3& wo, int part) {
    const double a = f.cp * wo.x + f.sp * wo.y, b = -f.sp * wo.x + f.cp * wo.y;  // R_z(-phi) wo
    if (part == 0) return {f.c * a + f.s * wo.z, b, -f.s * a + f.c * wo.z};      // R_y(theta)
    return {f.c * a - f.s * wo.z, b, -(f.s * a + f.c * wo.z)};                   // R_y(-theta), mirrored
}

Vec3 BakedTable::sheet_direction(const Frame& f, const Vec3& v, int part) {
    // The inverse: R_y(-theta) v (reflection) or R_y(theta) of v mirrored (transmission), then R_z(phi).
    const double a = f.c * v.x - f.s * v.z;
    const double z = part == 0 ? f.s * v.x + f.c * v.z : -f.s * v.x - f.c * v.z;
    return {f.cp * a - f.sp * v.y, f.sp * a + f.cp * v.y, z};
}

void BakedTable::bake(int threads) {
    const size_t T = m_node_theta.size(), R = static_cast<size_t>(m_res.rings),
                 A = static_cast<size_t>(m_res.azimuths), W = static_cast<size_t>(m_W);
    const size_t grids = m_phis.size() * T, C = cell_count();
    const int parts = m_transmits ? 2 : 1;
    for (int part = 0; part < parts; ++part) {
        Part& P = m_part[part];
        P.value.assign(grids * R * A * W, 0.0f);
        P.marked = 0;
        P.energy.assign(grids, 0.0);
        P.density.assign(grids * C, 0.0f);
        P.alias_probability.assign(grids * C, 1.0f);
        P.alias.assign(grids * C, 0);
    }
    // Per cell: its solid angle, the span of cos rho times that of the azimuth (rad); and the span of p.
    std::vector<double> omega(C);
    for (size_t k = 0; k < A; ++k) {
        const size_t k1 = (k + 1) % A;
        double span =
            std::atan2(m_azimuth_y[k1], m_azimuth_x[k1]) - std::atan2(m_azimuth_y[k], m_azimuth_x[k]);
        if (span <= 0) span += 2 * kPi;
        for (size_t i = 0; i + 1 < R; ++i)
            omega[i * A + k] = (m_ring_z[i] - m_ring_z[i + 1]) * span;
    }
    const double dp = 4.0 / static_cast<double>(A);
    std::atomic<size_t> next{0};
    std::mutex mark_mutex;
    const auto work = [&] {
        std::vector<double> cos_at(R * A), weight(C);
        for (size_t job; (job = next++) < grids * static_cast<size_t>(parts);) {
            const int part = static_cast<int>(job / grids);
            const size_t g = job % grids, column = g / T, n = g % T;
            Part& P = m_part[part];
            const double ct = std::cos(m_node_theta[n]), st = std::sin(m_node_theta[n]);
            const Vec3 wi{st * std::cos(m_phis[column]), st * std::sin(m_phis[column]), ct};
            const Frame frame{ct, st, std::cos(m_phis[column]), std::sin(m_phis[column])};
            const double side = part == 0 ? 1.0 : -1.0;
            // The table at the dome direction v (on the sheet's side: beyond the horizon, at the
            // closest point of it), its wavelength values into out; the cosine to the normal.
            const auto at = [&](const Vec3& v, float* out) {
                Vec3 wo = sheet_direction(frame, v, part);
                const double cosine = std::max(0.0, side * wo.z);
                if (side * wo.z < kHorizonZ) {
                    const double h = std::sqrt(wo.x * wo.x + wo.y * wo.y);
                    const double r = std::sqrt(1 - kHorizonZ * kHorizonZ);
                    wo = h > 0 ? Vec3{wo.x / h * r, wo.y / h * r, side * kHorizonZ}
                               : Vec3{r, 0, side * kHorizonZ};
                }
                const Spectrum f = part == 0 ? m_table->f(wi, wo) : m_table->f_transmission(wi, wo);
                for (size_t l = 0; l < W; ++l)
                    out[l] = std::isfinite(f.v[l]) ? static_cast<float>(std::max(0.0, f.v[l])) : 0.0f;
                return cosine;
            };
            for (size_t i = 0; i < R; ++i)
                for (size_t k = 0; k < A; ++k)
                    cos_at[i * A + k] =
                        at(Vec3{m_ring_sin[i] * m_azimuth_x[k], m_ring_sin[i] * m_azimuth_y[k], m_ring_z[i]},
                           &P.value[node(g, i, k)]);
            // The cell distribution: q_c = 0.9 E_c / E + 0.1 Omega_c / (4 pi).
            double energy = 0;
            for (size_t i = 0; i + 1 < R; ++i)
                for (size_t k = 0; k < A; ++k) {
                    const size_t k1 = (k + 1) % A;
                    const size_t corner[4] = {node(g, i, k), node(g, i, k1), node(g, i + 1, k),
                                              node(g, i + 1, k1)};
                    double fbar = 0;
                    for (size_t c : corner)
                        for (size_t l = 0; l < W; ++l)
                            fbar += static_cast<double>(P.value[c + l]);
                    fbar /= 4.0 * static_cast<double>(W);
                    const double cosine = 0.25 * (cos_at[i * A + k] + cos_at[i * A + k1] +
                                                  cos_at[(i + 1) * A + k] + cos_at[(i + 1) * A + k1]);
                    weight[i * A + k] = fbar * cosine * omega[i * A + k];
                    energy += weight[i * A + k];
                }
            P.energy[g] = energy;
            // Cells the bilinear grid cannot follow (baked_table.h): where the corners differ by
            // more than twice, the table at 4 x 4 points inside against the bilinear value there.
            const double floor = 0.01 * energy / kPi;
            std::vector<float> inside(W);
            std::vector<uint8_t> marked(C, 0);
            const auto mean_at = [&](size_t at_node) {
                double m = 0;
                for (size_t l = 0; l < W; ++l)
                    m += static_cast<double>(P.value[at_node + l]);
                return m / static_cast<double>(W);
            };
            for (size_t i = 0; i + 1 < R; ++i)
                for (size_t k = 0; k < A; ++k) {
                    const size_t k1 = (k + 1) % A;
                    const double corner[4] = {mean_at(node(g, i, k)), mean_at(node(g, i, k1)),
                                              mean_at(node(g, i + 1, k)), mean_at(node(g, i + 1, k1))};
                    const double lo = std::min({corner[0], corner[1], corner[2], corner[3]});
                    const double hi = std::max({corner[0], corner[1], corner[2], corner[3]});
                    if (!(hi > 2 * lo + floor)) continue;
                    for (int s = 0; s < 16 && !marked[i * A + k]; ++s) {
                        const double a = (s / 4 + 0.5) / 4, b = (s % 4 + 0.5) / 4;  // as locate interpolates
                        const double h = m_ring_h[i] + a * (m_ring_h[i + 1] - m_ring_h[i]);
                        const double z = 1 - 2 * h * h, sr = std::sqrt(std::max(0.0, 1 - z * z));
                        double ax = 1, ay = 0;
                        azimuth_of((static_cast<double>(k) + b) * dp, ax, ay);
                        if (!(at(Vec3{sr * ax, sr * ay, z}, inside.data()) > 0)) continue;
                        double table = 0;
                        for (size_t l = 0; l < W; ++l)
                            table += static_cast<double>(inside[l]);
                        table /= static_cast<double>(W);
                        const double grid = (1 - a) * ((1 - b) * corner[0] + b * corner[1]) +
                                            a * ((1 - b) * corner[2] + b * corner[3]);
                        if (std::fabs(grid - table) > table + floor) marked[i * A + k] = 1;
                    }
                }
            // A marked cell carries its mark in the sign of its first corner's first value.
            size_t count = 0;
            for (size_t c = 0; c < C; ++c)
                if (marked[c]) {
                    float& v = P.value[node(g, c / A, c % A)];
                    v = -v;
                    ++count;
                }
            {
                const std::lock_guard<std::mutex> lock(mark_mutex);  // the count alone, not the rest
                P.marked += count;
            }
            for (size_t i = 0; i + 1 < R; ++i)
                for (size_t k = 0; k < A; ++k) {
                    const size_t c = i * A + k;
                    const double uniform = omega[c] / (4 * kPi);
                    weight[c] = energy > 0
                                    ? (1 - kUniformShare) * weight[c] / energy + kUniformShare * uniform
                                    : uniform;
                    P.density[g * C + c] =
                        static_cast<float>(weight[c] / ((m_ring_z[i] - m_ring_z[i + 1]) * dp));
                }
            alias_table(weight, &P.alias_probability[g * C], &P.alias[g * C]);
        }
    };
    const int n_threads =
        std::max(1, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (int t = 1; t < n_threads; ++t)
        pool.emplace_back(work);
    work();
    for (std::thread& t : pool)
        t.join();
}

inline double BakedTable::azimuth_of_pseudo_angle(double p) const {
    // Linear between the bins' exact azimuths: within 1e-5 rad of atan2 (|d^2 alpha / dp^2| < 2.6
    // over bins 4 / 1024 wide).
    const double x = p * (static_cast<double>(kPseudoBins) / 4);
    const size_t b = bin_of(x, kPseudoBins - 1);
    return m_azimuth_of_bin[b] +
           (x - static_cast<double>(b)) * (m_azimuth_of_bin[b + 1] - m_azimuth_of_bin[b]);
}

inline void BakedTable::incidence(const Vec3& wi, const Frame& f, Lookup& l) const {
    // The theta interval from the bins of the knot range (one step further at most, as a rule).
    const size_t T = m_node_theta.size();
    const double x = theta_knot(f.c, f.s);
    size_t n0 = m_knot_bin[bin_of(x * m_knot_scale, kKnotBins)];
    while (n0 + 2 < T && m_node_knot[n0 + 1] <= x)
        ++n0;
    const double t = std::clamp((x - m_node_knot[n0]) * m_knot_inverse_span[n0], 0.0, 1.0);
    const double wt[2] = {1 - t, t};
    const size_t P = m_phis.size();
    l.grids = 0;
    if (P == 1) {
        for (size_t a = 0; a < 2; ++a)
            if (wt[a] > 0) {
                l.grid[l.grids] = n0 + a;
                l.weight[l.grids++] = wt[a];
            }
        return;
    }
    // The phi interval among the sampled azimuths extended by one period on either side
    // (m_phi_ext: phi_{P-1} - 2 pi, phi_0 .. phi_{P-1}, phi_0 + 2 pi), likewise from bins.
    const double phi = azimuth_of_pseudo_angle(pseudo_angle(wi.x, wi.y));
    size_t k = m_phi_bin[bin_of(phi * m_phi_scale, kPhiBins)];
    while (k + 1 < P + 1 && m_phi_ext[k + 1] <= phi)
        ++k;
    const double s = std::clamp((phi - m_phi_ext[k]) * m_phi_inverse_span[k], 0.0, 1.0);
    const size_t j[2] = {k == 0 ? P - 1 : k - 1, k == P ? 0 : k};
    const double ws[2] = {1 - s, s};
    for (size_t a = 0; a < 2; ++a)  // all four, some perhaps at weight 0: no branch on the weights
        for (size_t b = 0; b < 2; ++b) {
            l.grid[2 * a + b] = j[b] * T + n0 + a;
            l.weight[2 * a + b] = wt[a] * ws[b];
        }
    l.grids = 4;
}

inline void BakedTable::locate(Lookup& l) const {
    // The ring from h = sin(rho / 2) = sqrt((1 - z) / 2) (the nodes at h_i = sin(rho_i / 2)) by the bins
    // of [0, 1], linear in h across it; the azimuth from the pseudo-angle.
    const size_t R = static_cast<size_t>(m_res.rings), A = static_cast<size_t>(m_res.azimuths);
    const double h = std::sqrt(std::clamp(0.5 * (1 - l.v.z), 0.0, 1.0));
    size_t i = m_ring_bin[bin_of(h * static_cast<double>(kRingBins), kRingBins)];
    while (i + 2 < R && m_ring_h[i + 1] <= h)
        ++i;
    l.ring = i;
    l.a = std::clamp((h - m_ring_h[i]) * m_ring_inverse_span[i], 0.0, 1.0);
    const double y = pseudo_angle(l.v.x, l.v.y) * (static_cast<double>(A) / 4);
    l.azimuth = bin_of(y, A - 1);
    l.b = std::clamp(y - static_cast<double>(l.azimuth), 0.0, 1.0);
}

inline bool BakedTable::value(const Lookup& l, int part, Spectrum& out) const {
    const size_t W = static_cast<size_t>(m_W), A = static_cast<size_t>(m_res.azimuths);
    const size_t k1 = l.azimuth + 1 == A ? 0 : l.azimuth + 1;
    const size_t row = A * W, right = (k1 - l.azimuth) * W;  // strides to the next ring, to k1
    const float* v = m_part[part].value.data() + (l.ring * A + l.azimuth) * W;
    // Four grids always (the missing ones at weight 0 on the first), summed pairwise in float
    // (the grid's own precision): the grids' products stay independent of one another.
    const float* p[4];
    float c[4][4];
    const float a = static_cast<float>(l.a), b = static_cast<float>(l.b);
    for (int g = 0; g < 4; ++g) {
        const bool real = g < l.grids;
        p[g] = v + l.grid[real ? g : 0] * m_grid_stride;
        if (std::signbit(p[g][0])) return false;  // a marked cell (bake)
        const float w = real ? static_cast<float>(l.weight[g]) : 0.0f;
        c[g][0] = w * (1 - a) * (1 - b);
        c[g][1] = w * (1 - a) * b;
        c[g][2] = w * a * (1 - b);
        c[g][3] = w * a * b;
    }
    for (size_t i = 0; i < W; ++i) {
        float acc[4];
        for (int g = 0; g < 4; ++g)
            acc[g] = (c[g][0] * std::fabs(p[g][i]) + c[g][1] * std::fabs(p[g][i + right])) +
                     (c[g][2] * std::fabs(p[g][i + row]) + c[g][3] * std::fabs(p[g][i + row + right]));
        out.v[i] = static_cast<double>((acc[0] + acc[1]) + (acc[2] + acc[3]));
    }
    return true;
}

inline void BakedTable::part_value(const Vec3& wi, const Vec3& wo, const Lookup& l, int part,
                                   Spectrum& out) const {
    if (!value(l, part, out)) out = part == 0 ? m_table->f(wi, wo) : m_table->f_transmission(wi, wo);
}

double BakedTable::mixture_energy(const Lookup& l, int part) const {
    if (part == 1 && !m_transmits) return 0;
    double total = 0;
    for (int g = 0; g < l.grids; ++g)
        total += l.weight[g] * m_part[part].energy[l.grid[g]];
    return total;
}

double BakedTable::density(const Lookup& l, int part) const {
    const double total = mixture_energy(l, part);
    if (!(total > 0)) return 0;
    const Part& P = m_part[part];
    const size_t cell = l.ring * static_cast<size_t>(m_res.azimuths) + l.azimuth, C = cell_count();
    double d = 0;
    for (int g = 0; g < l.grids; ++g)
        d += l.weight[g] * P.energy[l.grid[g]] * static_cast<double>(P.density[l.grid[g] * C + cell]);
    return d / total * pseudo_angle_rate(l.v.x, l.v.y);
}

BsdfEval BakedTable::eval_at(const Vec3& wi, const Frame& frame, Lookup l, const Vec3& wo, int part) const {
    BsdfEval e{Spectrum(m_W), 0};
    l.v = dome_direction(frame, wo, part);
    locate(l);
    part_value(wi, wo, l, part, e.f);
    e.pdf = density(l, part);
    return e;
}

Spectrum BakedTable::part_f(const Vec3& wi, const Vec3& wo, int part) const {
    Lookup l;
    const Frame frame = frame_of(wi);
    incidence(wi, frame, l);
    l.v = dome_direction(frame, wo, part);
    locate(l);
    Spectrum out;  // value() writes all W
    out.n = m_W;
    part_value(wi, wo, l, part, out);
    return out;
}

Spectrum BakedTable::f(const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return Spectrum(m_W);
    return part_f(wi, wo, 0);
}

Spectrum BakedTable::f_transmission(const Vec3& wi, const Vec3& wo) const {
    if (!m_transmits || !(wi.z > 0) || !(wo.z < 0)) return Spectrum(m_W);
    return part_f(wi, wo, 1);
}

Spectrum BakedTable::bsdf(const Vec3& wi, const Vec3& wo) const {
    if (wi.z > 0) return wo.z > 0 ? f(wi, wo) : f_transmission(wi, wo);
    if (!m_back || !(wi.z < 0)) return Spectrum(m_W);
    return m_back->bsdf(flip_side(wi), flip_side(wo));
}

double BakedTable::share_of(const Lookup& l) const {
    if (!m_transmits) return 0;
    const double r = mixture_energy(l, 0), t = mixture_energy(l, 1);
    return r + t > 0 ? t / (r + t) : 0.0;
}

double BakedTable::transmitted_share(const Vec3& wi) const {
    if (!m_transmits || !(wi.z > 0)) return 0;
    Lookup l;
    incidence(wi, frame_of(wi), l);
    return share_of(l);
}

BsdfEval BakedTable::scatter_eval(const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || wo.z == 0 || (wo.z < 0 && !m_transmits)) return {Spectrum(m_W), 0};
    const int part = wo.z > 0 ? 0 : 1;
    Lookup l;
    const Frame frame = frame_of(wi);
    incidence(wi, frame, l);  // once, for the value, its density and the transmitted share
    BsdfEval e = eval_at(wi, frame, l, wo, part);
    if (m_transmits) {
        const double share = share_of(l);
        e.pdf *= part == 1 ? share : 1 - share;
    }
    return e;
}

std::optional<ExitSample> BakedTable::sample_part(const Vec3& wi, const Frame& frame, const Lookup& l,
                                                  int part, double uc, double u1, double u2) const {
    const double total = mixture_energy(l, part);
    if (!(total > 0)) return std::nullopt;
    const Part& P = m_part[part];
    // The node grid, by P_g = w_g E_g / total, and uc rescaled for the cell.
    int g = 0;
    double below = 0;
    for (; g + 1 < l.grids; ++g) {
        const double pg = l.weight[g] * P.energy[l.grid[g]] / total;
        if (uc < below + pg) break;
        below += pg;
    }
    const double pg = l.weight[g] * P.energy[l.grid[g]] / total;
    if (!(pg > 0)) return std::nullopt;
    const size_t C = cell_count(), A = static_cast<size_t>(m_res.azimuths);
    const double x = std::clamp((uc - below) / pg, 0.0, 1.0) * static_cast<double>(C);
    const size_t slot = bin_of(x, C - 1);
    const size_t base = l.grid[g] * C;
    const size_t cell = x - static_cast<double>(slot) < static_cast<double>(P.alias_probability[base + slot])
                            ? slot
                            : P.alias[base + slot];
    const size_t ring = cell / A, azimuth = cell % A;
    const double z = m_ring_z[ring] - u1 * (m_ring_z[ring] - m_ring_z[ring + 1]);
    double ax = 1, ay = 0;
    azimuth_of((static_cast<double>(azimuth) + u2) * (4.0 / static_cast<double>(A)), ax, ay);
    const double sr = std::sqrt(std::max(0.0, 1 - z * z));
    const Vec3 wo = normalize(sheet_direction(frame, Vec3{sr * ax, sr * ay, z}, part));
    if (part == 0 ? !(wo.z > 0) : !(wo.z < 0)) return std::nullopt;
    const BsdfEval e = eval_at(wi, frame, l, wo, part);
    if (!(e.pdf > 0)) return std::nullopt;
    return ExitSample{e.f, wo, e.pdf};
}

std::optional<ExitSample> BakedTable::sample_scatter(const Vec3& wi, double uc, double u1, double u2,
                                                     bool* transmitted) const {
    if (transmitted) *transmitted = false;
    if (!(wi.z > 0)) return std::nullopt;
    Lookup l;
    const Frame frame = frame_of(wi);
    incidence(wi, frame, l);  // once, for the share, the draw and the drawn exit's value
    const double share = share_of(l);
    if (share > 0 && uc < share) {
        if (transmitted) *transmitted = true;
        std::optional<ExitSample> s = sample_part(wi, frame, l, 1, uc / share, u1, u2);
        if (s) s->pdf *= share;
        return s;
    }
    std::optional<ExitSample> s =
        sample_part(wi, frame, l, 0, share > 0 ? (uc - share) / (1 - share) : uc, u1, u2);
    if (s) s->pdf *= 1 - share;
    return s;
}

size_t BakedTable::bytes() const {
    size_t b = 0;
    for (const Part& P : m_part)
        b += P.value.size() * sizeof(float) + P.energy.size() * sizeof(double) +
             P.density.size() * sizeof(float) + P.alias_probability.size() * sizeof(float) +
             P.alias.size() * sizeof(uint32_t);
    return b + (m_back ? m_back->bytes() : 0);
}

}  // namespace folio

namespace folio {

double BakedTable::table_share() const {
    size_t marked = 0, cells = 0;
    for (const Part& P : m_part) {
        cells += P.energy.size() * cell_count();
        marked += P.marked;
    }
    return cells ? static_cast<double>(marked) / static_cast<double>(cells) : 0.0;
}

}  // namespace folio
