#include "folio/brdf_table.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "folio/error.h"
#include "folio/rng.h"
#include "folio/sampling.h"
#include "folio/spherical_polygon.h"

namespace folio {

namespace {

Vec3 rotate_z(const Vec3& w, double c, double s) {
    return {c * w.x - s * w.y, s * w.x + c * w.y, w.z};
}

/// The variable the interpolation across theta is a cubic in: 1 - sqrt(cos theta) (brdf_table.h,
/// "Why 1 - sqrt(cos theta)"), 0 at normal incidence, 1 at the horizon, increasing.
double theta_knot(double theta) {
    return 1 - std::sqrt(std::max(0.0, std::cos(theta)));
}

}  // namespace

BrdfTable::BrdfTable(TableData data, const std::string& where, TableLookup lookup) : m_data(std::move(data)) {
    const size_t W = m_data.wavelength_count();
    const size_t I = m_data.incidences.size();
    // The incidences must form a (theta x phi) grid.
    for (const TableIncidence& inc : m_data.incidences) {
        const double t = radians(inc.theta_deg), p = radians(inc.phi_deg);
        if (std::find(m_thetas.begin(), m_thetas.end(), t) == m_thetas.end()) m_thetas.push_back(t);
        if (std::find(m_phis.begin(), m_phis.end(), p) == m_phis.end()) m_phis.push_back(p);
        m_frames.push_back(SpecularFrame::reflection(t, p));
    }
    std::sort(m_thetas.begin(), m_thetas.end());
    for (double t : m_thetas) {
        m_theta_sin.push_back(std::sin(t));
        m_theta_cos.push_back(std::cos(t));
        m_theta_knot.push_back(theta_knot(t));
    }
    std::sort(m_phis.begin(), m_phis.end());
    for (double p : m_phis) {
        m_phi_sin.push_back(std::sin(p));
        m_phi_cos.push_back(std::cos(p));
    }
    m_grid.assign(m_thetas.size() * m_phis.size(), -1);
    m_theta_index.assign(I, 0);
    m_phi_index.assign(I, 0);
    for (size_t k = 0; k < I; ++k) {
        const size_t i = static_cast<size_t>(
            std::lower_bound(m_thetas.begin(), m_thetas.end(), radians(m_data.incidences[k].theta_deg)) -
            m_thetas.begin());
        const size_t j = static_cast<size_t>(
            std::lower_bound(m_phis.begin(), m_phis.end(), radians(m_data.incidences[k].phi_deg)) -
            m_phis.begin());
        m_theta_index[k] = i;
        m_phi_index[k] = j;
        if (m_grid[i * m_phis.size() + j] >= 0)
            throw Error(where + ": incidence " + std::to_string(k) + " appears twice");
        m_grid[i * m_phis.size() + j] = static_cast<int32_t>(k);
    }
    if (std::count(m_grid.begin(), m_grid.end(), -1) != 0)
        throw Error(where + ": the incidences do not form a theta x phi grid");
    if (m_data.isotropic != (m_phis.size() == 1))
        throw Error(where + ": a table is isotropic exactly when it has one phi");
    m_phi0_cos = std::cos(m_phis[0]);
    m_phi0_sin = std::sin(m_phis[0]);

    const TaggedDome& d = m_data.reflection;
    std::vector<uint64_t> rays(I);
    std::vector<Vec3> up(I), down(I);
    for (size_t k = 0; k < I; ++k) {
        rays[k] = m_data.incidences[k].rays;
        up[k] = m_frames[k].normal();
        down[k] = SpecularFrame::transmission(radians(m_data.incidences[k].theta_deg),
                                              radians(m_data.incidences[k].phi_deg))
                      .to_frame(Vec3{0, 0, -1});
    }
    m_reflection = DomeReconstruction(d, up, rays, W, lookup);
    if (m_data.has_transmission)
        m_transmission = DomeReconstruction(m_data.transmission, down, rays, W, lookup);
    m_sampling[0] = Sampling(m_reflection, I, d.dome.leaf_count());
    if (m_data.has_transmission)
        m_sampling[1] = Sampling(m_transmission, I, m_data.transmission.dome.leaf_count());
    if (m_data.back) m_back = std::make_shared<const BrdfTable>(*m_data.back, where + " (back side)", lookup);
    m_reciprocal = lookup == TableLookup::Reciprocal && m_data.polarization == Polarization::Unpolarized &&
                   m_thetas.size() > 1;
    if (m_reciprocal) {
        // The reciprocal's share falls off over the outer quarter of the last bracket and the
        // outer half of the first (only when it does not start at normal incidence).
        const size_t last = m_thetas.size() - 1;
        m_recip_lo = m_thetas[0];
        m_recip_lo_in = m_thetas[0] > 0 ? 0.5 * (m_thetas[0] + m_thetas[1]) : m_thetas[0];
        m_recip_hi = m_thetas[last];
        m_recip_hi_in = m_thetas[last] - 0.25 * (m_thetas[last] - m_thetas[last - 1]);
        build_reciprocal_gains();
    }
}

void BrdfTable::build_reciprocal_gains() {
    // brdf_table.h: h_k sum_s h(wo_s) F_R(s) = sum_s F_D(s) over exits drawn from the direct
    // reconstruction of incidence k, solved by the symmetric fixed point.
    const size_t I = m_data.incidences.size(), W = m_data.wavelength_count();
    constexpr int kExits = 4096, kRounds = 30;
    struct Exit {
        Neighbour n[4];
        int count = 0;
        double blend[kMaxWavelengths];  // F_R(s) before the gains
    };
    std::vector<std::vector<Exit>> exits(I);
    std::vector<double> target(I * W, 0.0);
    m_recip_gain.assign(I * W, 1.0);
    m_reciprocal = false;  // the draws and f_D from the direct lookup
    for (size_t k = 0; k < I; ++k) {
        const Vec3 wi = direction_deg(m_data.incidences[k].theta_deg, m_data.incidences[k].phi_deg);
        if (!(wi.z > 0)) continue;
        Rng rng(0x5eed, k);
        for (int s = 0; s < kExits; ++s) {
            // Stratified in the leaf choice (uc), random within.
            const double uc = (s + rng.uniform()) / kExits, u1 = rng.uniform(), u2 = rng.uniform();
            const std::optional<ExitSample> x = sample_exit(wi, uc, u1, u2);
            if (!x || !(x->pdf > 0)) continue;
            const double weight = x->wo.z / x->pdf / kExits;
            Exit e;
            double a = 1, b = 0;
            reciprocal_weights(wi, x->wo, a, b);
            Spectrum back(wavelength_count());
            if (b > 0) {
                const Query r = query(x->wo);
                interpolate(r, m_reflection, slot_points(r, wi), back);
            }
            for (size_t l = 0; l < W; ++l) {
                target[k * W + l] += x->f.v[l] * weight;
                e.blend[l] = (a * x->f.v[l] + b * back.v[l]) * weight;
            }
            e.count = neighbours(x->wo, e.n);
            exits[k].push_back(e);
        }
    }
    m_reciprocal = true;
    std::vector<double> next(I * W);
    for (int round = 0; round < kRounds; ++round) {
        for (size_t k = 0; k < I; ++k)
            for (size_t l = 0; l < W; ++l) {
                double integral = 0;
                for (const Exit& e : exits[k])
                    integral += e.blend[l] * gain_at(e.n, e.count, l);
                integral *= m_recip_gain[k * W + l];
                const double t = target[k * W + l];
                next[k * W + l] = integral > 0 && t > 0 ? m_recip_gain[k * W + l] * std::sqrt(t / integral)
                                                        : m_recip_gain[k * W + l];
            }
        m_recip_gain.swap(next);
    }
}

double BrdfTable::reciprocal_gain(const Vec3& w, int l) const {
    if (!m_reciprocal || l < 0 || l >= wavelength_count()) return 1.0;
    const Query q = query(w);
    return gain_at(q.n, q.count, static_cast<size_t>(l));
}

double BrdfTable::gain_at(const Neighbour* n, int count, size_t l) const {
    const size_t W = m_data.wavelength_count();
    double h = 0;
    for (int c = 0; c < count; ++c)
        h += n[c].weight * m_recip_gain[n[c].incidence * W + l];
    return h;
}

void BrdfTable::apply_reciprocal_gains(const Query& q, const Query& r, Spectrum& out) const {
    for (int l = 0; l < out.n; ++l) {
        const size_t w = static_cast<size_t>(l);
        out.v[l] *= gain_at(q.n, q.count, w) * gain_at(r.n, r.count, w);
    }
}

BrdfTable::Sampling::Sampling(const DomeReconstruction& r, size_t incidences, int32_t leaf_count)
    : energy(incidences, 0.0), leaves(incidences), cdf(incidences) {
    for (size_t k = 0; k < incidences; ++k)
        for (int32_t l = 0; l < leaf_count; ++l) {
            const double e = r.leaf_energy(static_cast<uint16_t>(k), l);
            if (!(e > 0)) continue;
            energy[k] += e;
            leaves[k].push_back(l);
            cdf[k].push_back(energy[k]);
        }
}

BrdfTable BrdfTable::load(const std::string& path, TableLookup lookup) {
    return BrdfTable(read_gbrdf(path), path, lookup);
}

BrdfTable::Query BrdfTable::query(const Vec3& wi) const {
    Query q;
    const double sin_t = std::sqrt(wi.x * wi.x + wi.y * wi.y), cos_t = std::max(wi.z, 0.0);
    const double norm = std::sqrt(sin_t * sin_t + cos_t * cos_t);
    const double theta = std::min(std::atan2(sin_t, cos_t), 0.5 * kPi);
    // The query's azimuth; undefined (and irrelevant: the frame is the identity) at the pole.
    const double cos_p = sin_t > 0 ? wi.x / sin_t : 1.0, sin_p = sin_t > 0 ? wi.y / sin_t : 0.0;
    double phi = 0;
    if (m_data.isotropic) {
        // Turn wi (and later wo) by phi_0 - phi_q about z.
        q.rot_cos = m_phi0_cos * cos_p + m_phi0_sin * sin_p;
        q.rot_sin = m_phi0_sin * cos_p - m_phi0_cos * sin_p;
        phi = m_phis[0];
        q.frame =
            SpecularFrame::reflection_towards(Vec3{sin_t * m_phi0_cos, sin_t * m_phi0_sin, cos_t} / norm);
    } else {
        phi = std::atan2(sin_p, cos_p);
        if (phi < 0) phi += 2 * kPi;
        q.frame = SpecularFrame::reflection_towards(Vec3{wi.x, wi.y, cos_t} / norm);
    }
    // Bracket theta (clamped to the sampled range).
    size_t i0 = 0, i1 = 0;
    double t = 0;
    if (theta >= m_thetas.back()) {
        i0 = i1 = m_thetas.size() - 1;
    } else if (theta > m_thetas.front()) {
        i1 =
            static_cast<size_t>(std::upper_bound(m_thetas.begin(), m_thetas.end(), theta) - m_thetas.begin());
        i0 = i1 - 1;
        t = (theta_knot(theta) - m_theta_knot[i0]) / (m_theta_knot[i1] - m_theta_knot[i0]);
    }
    // Bracket phi, periodic over [0, 2 pi).
    size_t j0 = 0, j1 = 0;
    double s = 0;
    const size_t P = m_phis.size();
    if (P > 1) {
        const size_t up =
            static_cast<size_t>(std::upper_bound(m_phis.begin(), m_phis.end(), phi) - m_phis.begin());
        if (up == 0 || up == P) {  // between the last and (wrapped) first sampled phi
            j0 = P - 1;
            j1 = 0;
            const double span = m_phis[0] + 2 * kPi - m_phis[P - 1];
            double offset = phi - m_phis[P - 1];
            if (offset < 0) offset += 2 * kPi;
            s = std::clamp(offset / span, 0.0, 1.0);
        } else {
            j0 = up - 1;
            j1 = up;
            s = (phi - m_phis[j0]) / (m_phis[j1] - m_phis[j0]);
        }
    }
    q.i0 = i0;
    q.i1 = i1;
    q.t = t;
    q.theta = theta;
    q.normal = q.frame.normal();
    q.j[0] = j0;
    q.j[1] = j1;
    q.wphi[0] = 1 - s;
    q.wphi[1] = s;
    // Each phi column is looked up with the query turned about the normal onto its azimuth (in
    // the frame: a turn about the pole by phi_j - phi).
    if (P > 1)
        for (int c = 0; c < 2; ++c) {
            const size_t j = q.j[c];  // cos and sin of phi_j - phi
            q.turn_cos[c] = m_phi_cos[j] * cos_p + m_phi_sin[j] * sin_p;
            q.turn_sin[c] = m_phi_sin[j] * cos_p - m_phi_cos[j] * sin_p;
        }
    const size_t is[2] = {i0, i1};
    const size_t js[2] = {j0, j1};
    const double wt[2] = {1 - t, t}, ws[2] = {1 - s, s};
    for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
            const double w = wt[a] * ws[b];
            if (w <= 0) continue;
            const uint16_t k = static_cast<uint16_t>(m_grid[is[a] * P + js[b]]);
            int found = -1;
            for (int c = 0; c < q.count; ++c)
                if (q.n[c].incidence == k) found = c;
            if (found >= 0)
                q.n[found].weight += w;
            else
                q.n[q.count++] = {k, w};
        }
    }
    return q;
}

int BrdfTable::neighbours(const Vec3& wi, Neighbour out[4]) const {
    const Query q = query(wi);
    for (int c = 0; c < q.count; ++c)
        out[c] = q.n[c];
    return q.count;
}

Vec3 BrdfTable::to_frame(const Query& q, const Vec3& wo) const {
    return q.frame.to_frame(m_data.isotropic ? rotate_z(wo, q.rot_cos, q.rot_sin) : wo);
}

Vec3 BrdfTable::from_frame(const Query& q, const Vec3& v) const {
    const Vec3 w = q.frame.to_sheet(v);
    return m_data.isotropic ? rotate_z(w, q.rot_cos, -q.rot_sin) : w;
}

namespace {

/// The cone about the mirror direction that the interpolation across theta turns rigidly with
/// the mirror (at most half the distance to either horizon).
constexpr double kMirrorConeRad = 15.0 * kPi / 180.0;

/// The angular distance from the pole of a specular frame to the sheet's horizon n . v = 0 (n the
/// normal in that frame) along the azimuth (ca, sa): on v = (sin rho ca, sin rho sa, cos rho),
/// n . v = 0 gives tan rho = -n_z / (n_x ca + n_y sa).
double horizon_distance(const Vec3& n, double ca, double sa) {
    return std::atan2(n.z, -(n.x * ca + n.y * sa));
}

}  // namespace

BrdfTable::WarpFrom BrdfTable::warp_from(const Vec3& normal, const Vec3& v) const {
    WarpFrom w;
    w.v = v;
    const double sxy = std::sqrt(v.x * v.x + v.y * v.y);
    w.rho = std::atan2(sxy, v.z);
    const double length = std::sqrt(sxy * sxy + v.z * v.z);
    w.sin_rho = length > 0 ? sxy / length : 0.0;  // sin(atan2(sxy, z)), without the sine
    w.ca = sxy > 0 ? v.x / sxy : 1.0;
    w.sa = sxy > 0 ? v.y / sxy : 0.0;
    // The horizon along alpha: tan D = -n_z / (n_x ca + n_y sa), the normal of the frame at
    // theta_k (the query's azimuth) being (sin theta_k u, cos theta_k), u the horizontal
    // direction of the query's own normal (any at normal incidence, where no theta is warped).
    const double nxy = std::sqrt(normal.x * normal.x + normal.y * normal.y);
    w.c = nxy > 0 ? (w.ca * normal.x + w.sa * normal.y) / nxy : 0.0;
    w.d_q = horizon_distance(normal, w.ca, w.sa);
    return w;
}

Vec3 BrdfTable::warp(const Query& q, const WarpFrom& w, size_t theta_index, double* jacobian,
                     bool inverse) const {
    if (jacobian) *jacobian = 1;
    if (m_thetas[theta_index] == q.theta) return w.v;
    // From the query's frame (distance rho from the pole at azimuth alpha) to k's: the mirror
    // cone turned rigidly, beyond it rho stretched linearly so that the query's horizon lands on
    // k's.
    const double d_k = std::atan2(m_theta_cos[theta_index], -m_theta_sin[theta_index] * w.c);
    const double d_from = inverse ? d_k : w.d_q, d_to = inverse ? w.d_q : d_k;
    const double cone = std::min(kMirrorConeRad, 0.5 * std::min(d_from, d_to));
    if (w.rho <= cone) return w.v;
    const double stretch = (d_to - cone) / (d_from - cone);
    const double rho_k = cone + (w.rho - cone) * stretch, sin_k = std::sin(rho_k);
    // d omega_k / d omega = stretch sin(rho_k) / sin(rho) (the shear of rho(alpha) adds no
    // determinant).
    if (jacobian) *jacobian = stretch * sin_k / w.sin_rho;
    return {sin_k * w.ca, sin_k * w.sa, std::cos(rho_k)};
}

BrdfTable::SlotPoints BrdfTable::slot_points(const Query& q, const Vec3& wo, bool jacobians) const {
    return slot_points(q, to_frame(q, wo), q.normal, false, m_reflection, jacobians);
}

BrdfTable::SlotPoints BrdfTable::slot_points(const Query& q, const Vec3& v_in, const Vec3& normal, bool flip,
                                             const DomeReconstruction& r, bool jacobians) const {
    // Transmission frames put the straight-through direction at the south pole: mirrored through
    // the frame's x-y plane it is the pole the warp works about, and the normal (n_x, n_y, -n_z)
    // mirrored and turned to the side the light leaves on, (-n_x, -n_y, n_z).
    const auto mirror = [&](const Vec3& u) { return flip ? Vec3{u.x, u.y, -u.z} : u; };
    SlotPoints out;
    const Vec3 v = mirror(v_in);
    const bool bracket = q.i0 != q.i1;
    const bool exists[4] = {bracket && q.i0 > 0, true, bracket, bracket && q.i1 + 1 < m_thetas.size()};
    const size_t index[4] = {q.i0 > 0 ? q.i0 - 1 : 0, q.i0, q.i1, q.i1 + 1};
    Vec3 warped[4];
    double jacobian[4] = {1, 1, 1, 1};
    const WarpFrom from = warp_from(flip ? Vec3{-normal.x, -normal.y, normal.z} : normal, v);
    for (int k = 0; k < 4; ++k)
        if (exists[k]) warped[k] = warp(q, from, index[k], jacobians ? &jacobian[k] : nullptr);
    int32_t hint = -1;  // the slots' directions lie close together: try the last one's leaf first
    for (int c = 0; c < 2; ++c) {
        if (!(q.wphi[c] > 0)) continue;
        for (int k = 0; k < 4; ++k) {
            if (!exists[k]) continue;
            out.v[c][k] = mirror(rotate_z(warped[k], q.turn_cos[c], q.turn_sin[c]));
            out.jacobian[c][k] = jacobian[k];
            hint = r.locate(out.v[c][k], hint);
            out.p[c][k] = r.point(hint, out.v[c][k]);
        }
    }
    return out;
}

void BrdfTable::slot_of(const Query& q, uint16_t incidence, int& column, int& slot) const {
    column = m_phi_index[incidence] == q.j[0] && q.wphi[0] > 0 ? 0 : 1;
    slot = m_theta_index[incidence] == q.i0 ? 1 : 2;
}

Spectrum BrdfTable::f(const Vec3& wi, const Vec3& wo) const {
    Spectrum out(wavelength_count());
    if (!(wi.z > 0) || !(wo.z > 0)) return out;
    const Query q = query(wi);
    reflection_value(q, wi, wo, slot_points(q, wo), out);
    return out;
}

namespace {

/// Linear from 1 at `one` to 0 at `zero` (either order), constant beyond both.
double ramp(double theta, double one, double zero) {
    if (one == zero) return (theta < one) == (zero > one) ? 1.0 : 0.0;
    return std::clamp((zero - theta) / (zero - one), 0.0, 1.0);
}

}  // namespace

void BrdfTable::reciprocal_weights(const Vec3& wi, const Vec3& wo, double& a, double& b) const {
    // b = s_o (1 - A s_i), a = 1 - b (brdf_table.h). Scaling shares rather than weights keeps the
    // fall gentle where the other weight, a cosine, is small itself (an exit near the horizon).
    // s_o: the reciprocal's incidence wo inside the sampled thetas (1 up to the outer quarter of
    // the last bracket, 0 at its end and beyond; likewise over the outer half of the first when
    // it is not normal incidence); s_i: the direct one's wi, 1 up to the last sampled theta and 0
    // half-way from it to the horizon (at a sampled theta the direct lookup is exact in theta).
    const double theta_i = theta_of(wi), theta_o = theta_of(wo);
    const double so = ramp(theta_o, m_recip_hi_in, m_recip_hi) * ramp(theta_o, m_recip_lo_in, m_recip_lo);
    const double si = ramp(theta_i, m_recip_hi, 0.5 * (m_recip_hi + 0.5 * kPi)) *
                      ramp(theta_i, m_recip_lo, 0.5 * m_recip_lo);
    const double ci = std::max(wi.z, 0.0), co = std::max(wo.z, 0.0);
    if (!(ci + co > 0)) {
        a = 1;
        b = 0;
        return;
    }
    const double A = co / (ci + co);
    b = so * (1 - A * si);
    a = 1 - b;
}

void BrdfTable::reflection_value(const Query& q, const Vec3& wi, const Vec3& wo, const SlotPoints& at,
                                 Spectrum& out) const {
    interpolate(q, m_reflection, at, out);
    if (!m_reciprocal) return;
    double a = 1, b = 0;
    reciprocal_weights(wi, wo, a, b);
    const Query r = query(wo);
    if (b > 0) {
        Spectrum back(wavelength_count());
        interpolate(r, m_reflection, slot_points(r, wi), back);
        for (int l = 0; l < out.n; ++l)
            out.v[l] = a * out.v[l] + b * back.v[l];
    }
    apply_reciprocal_gains(q, r, out);
}

namespace {

/// Fritsch-Carlson slope at a knot between intervals of widths h0, h1 and secant slopes d0, d1:
/// the weighted harmonic mean of the secants, 0 where they differ in sign (a local extremum).
double monotone_slope(double h0, double d0, double h1, double d1) {
    if (!(d0 * d1 > 0)) return 0;
    const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
    return (w0 + w1) / (w0 / d0 + w1 / d1);
}

/// The end slope of the last interval (width h, secant d) from the one before (hp, dp): the
/// three-point estimate, limited to keep the end monotone (0 against the secant's sign, at most
/// three times it).
double end_slope(double h, double d, double hp, double dp) {
    const double m = ((2 * h + hp) * d - h * dp) / (h + hp);
    if (!(m * d > 0)) return 0;
    return std::fabs(m) > 3 * std::fabs(d) ? 3 * d : m;
}

/// Cubic Hermite on [0, 1] with end values y0, y1 and end slopes m0, m1 (already times h).
double hermite(double t, double y0, double y1, double m0, double m1) {
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (3 * t2 - 2 * t3) * y1 + (t3 - t2) * m1;
}

/// The sampled incidences across theta that the interpolation at one phi column uses: [0] before
/// the bracket, [1] and [2] its ends, [3] after it; the bracket's width h and the widths before
/// and after it, in the interpolation's variable (theta_knot).
struct ThetaNodes {
    uint16_t incidence[4] = {0, 0, 0, 0};
    bool bracket = false;  // false: a sampled (or clamped) theta, node [1] alone
    bool prev = false, next = false;
    double h = 1, hp = 0, hn = 0;
};

/// The nodes of the bracket [i0, i1] of the sampled thetas at phi column j (knots: their
/// theta_knot; grid: incidence of (i, j)).
ThetaNodes theta_nodes(size_t i0, size_t i1, size_t j, const std::vector<double>& knots, size_t phis,
                       const std::vector<int32_t>& grid) {
    const auto incidence = [&](size_t i) { return static_cast<uint16_t>(grid[i * phis + j]); };
    ThetaNodes n;
    n.incidence[1] = incidence(i0);
    if (i0 == i1) return n;
    n.bracket = true;
    n.incidence[2] = incidence(i1);
    n.h = knots[i1] - knots[i0];
    if (i0 > 0) {
        n.prev = true;
        n.hp = knots[i0] - knots[i0 - 1];
        n.incidence[0] = incidence(i0 - 1);
    }
    if (i1 + 1 < knots.size()) {
        n.next = true;
        n.hn = knots[i1 + 1] - knots[i1];
        n.incidence[3] = incidence(i1 + 1);
    }
    return n;
}

/// The monotone cubic at t in [0, 1] through yp (if prev), y0, y1, yn (if next), in the variable
/// theta_knot. Interior knots take Fritsch-Carlson slopes, the ends the limited three-point
/// slope, or the secant when there is a single interval. (Normal incidence needs no condition of
/// its own: f is even in theta through the pole -- a sheet is the same under a half turn, fibres
/// are lines, not arrows -- and so is theta_knot, ~theta^2 / 4 there, in which f has a finite
/// slope.)
double monotone_cubic(const ThetaNodes& s, double t, const double y[4]) {
    const double dm = (y[2] - y[1]) / s.h;
    const double dp = s.prev ? (y[1] - y[0]) / s.hp : dm, dn = s.next ? (y[3] - y[2]) / s.hn : dm;
    const double m0 = s.prev ? monotone_slope(s.hp, dp, s.h, dm) : s.next ? end_slope(s.h, dm, s.hn, dn) : dm;
    const double m1 = s.next ? monotone_slope(s.h, dm, s.hn, dn) : s.prev ? end_slope(s.h, dm, s.hp, dp) : dm;
    return hermite(t, y[1], y[2], m0 * s.h, m1 * s.h);
}

/// The nodes' values at their points p[k], every wavelength, into node[k] (nodes that exist).
void node_spectra(const ThetaNodes& n, const DomeReconstruction& r, const DomeReconstruction::Point p[4],
                  double node[4][kMaxWavelengths]) {
    const bool exists[4] = {n.prev, true, n.bracket, n.next};
    for (int k = 0; k < 4; ++k)
        if (exists[k]) r.values(n.incidence[k], p[k], node[k]);
}

/// The four nodes' values at wavelength l (0 for a node that does not exist).
void node_values(const ThetaNodes& n, const double node[4][kMaxWavelengths], size_t l, double y[4]) {
    y[0] = n.prev ? node[0][l] : 0.0;
    y[1] = node[1][l];
    y[2] = n.bracket ? node[2][l] : 0.0;
    y[3] = n.next ? node[3][l] : 0.0;
}

}  // namespace

bool BrdfTable::share_a_leaf(const Query& q, const SlotPoints& p, const Query& r, const SlotPoints& s) const {
    // The (incidence, leaf) pairs a lookup reads: per phi column in use, its theta nodes.
    const auto read = [&](const Query& x, const SlotPoints& at, std::pair<uint16_t, int32_t> out[8]) {
        int count = 0;
        for (int c = 0; c < 2; ++c) {
            if (!(x.wphi[c] > 0)) continue;
            const ThetaNodes n = theta_nodes(x.i0, x.i1, x.j[c], m_theta_knot, m_phis.size(), m_grid);
            for (int k = 0; k < 4; ++k) {
                const bool used =
                    k == 1 || (n.bracket && (k == 2 || (k == 0 && n.prev) || (k == 3 && n.next)));
                if (used) out[count++] = {n.incidence[k], at.p[c][k].leaf};
            }
        }
        return count;
    };
    std::pair<uint16_t, int32_t> mine[8], theirs[8];
    const int m = read(q, p, mine), t = read(r, s, theirs);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < t; ++j)
            if (mine[i] == theirs[j]) return true;
    return false;
}

void BrdfTable::interpolate(const Query& q, const DomeReconstruction& r, const SlotPoints& p,
                            Spectrum& out) const {
    const size_t W = m_data.wavelength_count();
    double node[4][kMaxWavelengths];
    for (int c = 0; c < 2; ++c) {
        if (!(q.wphi[c] > 0)) continue;
        const ThetaNodes n = theta_nodes(q.i0, q.i1, q.j[c], m_theta_knot, m_phis.size(), m_grid);
        node_spectra(n, r, p.p[c], node);
        for (size_t l = 0; l < W; ++l) {
            if (!n.bracket) {
                out.v[l] += q.wphi[c] * node[1][l];
                continue;
            }
            double y[4];
            node_values(n, node, l, y);
            out.v[l] += q.wphi[c] * std::max(0.0, monotone_cubic(n, q.t, y));
        }
    }
}

Spectrum BrdfTable::f_at_incidence(uint16_t k, const Vec3& wo, Spectrum* stderr_out) const {
    const size_t W = m_data.wavelength_count();
    Spectrum out(wavelength_count());
    if (stderr_out) *stderr_out = Spectrum(wavelength_count());
    if (k >= m_data.incidences.size() || !(wo.z > 0)) return out;
    const TaggedDome& d = m_data.reflection;
    const int32_t leaf = d.dome.locate(m_frames[k].to_frame(wo));
    const int64_t e = d.find(leaf, k);
    if (e < 0) {
        const double omega_p = projected_solid_angle(k, leaf);
        if (stderr_out && omega_p > 0)
            *stderr_out = Spectrum(
                wavelength_count(),
                1.0 / (static_cast<double>(std::max<uint64_t>(1, m_data.incidences[k].rays)) * omega_p));
        return out;
    }
    for (size_t l = 0; l < W; ++l) {
        out.v[l] = d.value[static_cast<size_t>(e) * W + l];
        if (stderr_out) stderr_out->v[l] = d.stderr_[static_cast<size_t>(e) * W + l];
    }
    return out;
}

Spectrum BrdfTable::f_stderr(const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return Spectrum(wavelength_count());
    const Query q = query(wi);
    const SlotPoints at = slot_points(q, wo);
    Spectrum out = stderr_at(q, m_reflection, at);
    if (!m_reciprocal) return out;
    double a = 1, b = 0;
    reciprocal_weights(wi, wo, a, b);
    const Query r = query(wo);
    if (b > 0) {
        // var (a x + b y), a + b = 1, x and y independent unless they read a common leaf (then
        // taken as one: the errors add linearly).
        const SlotPoints back_at = slot_points(r, wi);
        const Spectrum back = stderr_at(r, m_reflection, back_at);
        const bool correlated = share_a_leaf(q, at, r, back_at);
        for (int l = 0; l < out.n; ++l) {
            const double x = a * out.v[l], y = b * back.v[l];
            out.v[l] = correlated ? x + y : std::sqrt(x * x + y * y);
        }
    }
    apply_reciprocal_gains(q, r, out);  // the gains scale the error as they scale f
    return out;
}

Spectrum BrdfTable::stderr_at(const Query& q, const DomeReconstruction& r, const SlotPoints& p) const {
    const size_t W = m_data.wavelength_count();
    Spectrum out(wavelength_count());
    double node[4][kMaxWavelengths];
    // A node's error: the reconstruction's at p (a leaf no ray of a node reached counts with the
    // resolution of one ray, 1 / (N Op), not no error at all).
    // f is interpolated from independent estimates: var f = sum_k (df/dy_k)^2 sigma_k^2, the
    // derivatives of the (data-dependent) monotone cubic taken by central differences.
    for (int c = 0; c < 2; ++c) {
        if (!(q.wphi[c] > 0)) continue;
        const ThetaNodes n = theta_nodes(q.i0, q.i1, q.j[c], m_theta_knot, m_phis.size(), m_grid);
        if (n.bracket) node_spectra(n, r, p.p[c], node);
        for (size_t l = 0; l < W; ++l) {
            if (!n.bracket) {
                const double s = q.wphi[c] * r.value_stderr(n.incidence[1], p.p[c][1], l);
                out.v[l] += s * s;
                continue;
            }
            double y[4];
            node_values(n, node, l, y);
            for (int k = 0; k < 4; ++k) {
                if ((k == 0 && !n.prev) || (k == 3 && !n.next)) continue;
                const double sk = r.value_stderr(n.incidence[k], p.p[c][k], l);
                if (!(sk > 0)) continue;
                const double step = 1e-6 * std::max(std::fabs(y[k]), sk);
                double up[4], down[4];
                std::copy(y, y + 4, up);
                std::copy(y, y + 4, down);
                up[k] += step;
                down[k] -= step;
                const double slope = (monotone_cubic(n, q.t, up) - monotone_cubic(n, q.t, down)) / (2 * step);
                const double s = q.wphi[c] * slope * sk;
                out.v[l] += s * s;
            }
        }
    }
    for (size_t l = 0; l < W; ++l)
        out.v[l] = std::sqrt(out.v[l]);
    return out;
}

BrdfTable::TransmissionFrame BrdfTable::transmission_frame(const Query& q, const Vec3& wi) const {
    const Vec3 w_turned = m_data.isotropic ? rotate_z(wi, q.rot_cos, q.rot_sin) : wi;
    TransmissionFrame t;
    t.frame = SpecularFrame::transmission_towards(
        normalize(Vec3{w_turned.x, w_turned.y, std::max(0.0, w_turned.z)}));
    t.normal = t.frame.normal();
    return t;
}

Vec3 BrdfTable::TransmissionFrame::to_sheet(const Vec3& v, const Query& q, bool isotropic) const {
    const Vec3 w = frame.to_sheet(v);
    return isotropic ? rotate_z(w, q.rot_cos, -q.rot_sin) : w;
}

BrdfTable::SlotPoints BrdfTable::transmission_points(const Query& q, const Vec3& wi, const Vec3& wo,
                                                     bool jacobians) const {
    const TransmissionFrame t = transmission_frame(q, wi);
    const Vec3 v = t.frame.to_frame(m_data.isotropic ? rotate_z(wo, q.rot_cos, q.rot_sin) : wo);
    return slot_points(q, v, t.normal, true, m_transmission, jacobians);
}

Spectrum BrdfTable::f_transmission(const Vec3& wi, const Vec3& wo) const {
    Spectrum out(wavelength_count());
    if (!m_data.has_transmission || !(wi.z > 0) || !(wo.z < 0)) return out;
    const Query q = query(wi);
    interpolate(q, m_transmission, transmission_points(q, wi, wo), out);
    return out;
}

Spectrum BrdfTable::f_transmission_stderr(const Vec3& wi, const Vec3& wo) const {
    if (!m_data.has_transmission || !(wi.z > 0) || !(wo.z < 0)) return Spectrum(wavelength_count());
    const Query q = query(wi);
    return stderr_at(q, m_transmission, transmission_points(q, wi, wo));
}

Spectrum BrdfTable::bsdf(const Vec3& wi, const Vec3& wo) const {
    if (wi.z > 0) return wo.z > 0 ? f(wi, wo) : f_transmission(wi, wo);
    if (!m_back || !(wi.z < 0)) return Spectrum(wavelength_count());
    return m_back->bsdf(flip_side(wi), flip_side(wo));
}

Spectrum BrdfTable::bsdf_stderr(const Vec3& wi, const Vec3& wo) const {
    if (wi.z > 0) return wo.z > 0 ? f_stderr(wi, wo) : f_transmission_stderr(wi, wo);
    if (!m_back || !(wi.z < 0)) return Spectrum(wavelength_count());
    return m_back->bsdf_stderr(flip_side(wi), flip_side(wo));
}

double BrdfTable::mixture_total(const Query& q, int part) const {
    double total = 0;
    for (int c = 0; c < q.count; ++c)
        total += q.n[c].weight * m_sampling[part].energy[q.n[c].incidence];
    return total;
}

std::optional<ExitSample> BrdfTable::sample_part(const Query& q, const Vec3& wi, int part, double uc,
                                                 double u1, double u2) const {
    const Sampling& sampling = m_sampling[part];
    if (sampling.energy.empty()) return std::nullopt;
    double p[4];
    for (int c = 0; c < q.count; ++c)
        p[c] = q.n[c].weight * sampling.energy[q.n[c].incidence];
    const double total = mixture_total(q, part);
    if (!(total > 0)) return std::nullopt;
    // Neighbour by uc, then uc re-used (rescaled) to pick the leaf.
    double u_leaf = 0;
    const int chosen = sample_discrete(p, q.count, uc, nullptr, &u_leaf);
    const uint16_t k = q.n[chosen].incidence;
    const std::vector<double>& cdf = sampling.cdf[k];
    if (cdf.empty()) return std::nullopt;
    const size_t pick = std::min(
        cdf.size() - 1,
        static_cast<size_t>(std::upper_bound(cdf.begin(), cdf.end(), u_leaf * cdf.back()) - cdf.begin()));
    const DomeReconstruction& r = part == 0 ? m_reflection : m_transmission;
    const Vec3 dir = r.sample_in_leaf(k, sampling.leaves[k][pick], u1, u2);
    ExitSample out;
    int column = 0, slot = 1;
    slot_of(q, k, column, slot);
    // Back through the turn onto k's column and the warp to k's theta, then out of the frame
    // (transmission: mirrored through the frame's x-y plane about the straight-through pole).
    const auto mirror = [&](const Vec3& u) { return part == 1 ? Vec3{u.x, u.y, -u.z} : u; };
    const TransmissionFrame tf = part == 1 ? transmission_frame(q, wi) : TransmissionFrame{};
    const Vec3 normal = part == 0 ? q.normal : Vec3{-tf.normal.x, -tf.normal.y, tf.normal.z};
    const Vec3 v =
        mirror(warp(q, warp_from(normal, rotate_z(mirror(dir), q.turn_cos[column], -q.turn_sin[column])),
                    m_theta_index[k], nullptr, true));
    out.wo = part == 0 ? from_frame(q, v) : tf.to_sheet(v, q, m_data.isotropic);
    if (part == 0 ? !(out.wo.z > 0) : !(out.wo.z < 0)) return std::nullopt;
    // The point of the sample, located again so that its density equals the pdf's exactly even
    // for a direction on a facet's edge.
    const SlotPoints at = part == 0 ? slot_points(q, out.wo, true) : transmission_points(q, wi, out.wo, true);
    out.pdf = density(q, at, total, part);
    if (!(out.pdf > 0)) return std::nullopt;
    out.f = Spectrum(wavelength_count());
    if (part == 0)
        reflection_value(q, wi, out.wo, at, out.f);
    else
        interpolate(q, r, at, out.f);
    return out;
}

std::optional<ExitSample> BrdfTable::sample_exit(const Vec3& wi, double uc, double u1, double u2) const {
    if (!(wi.z > 0)) return std::nullopt;
    return sample_part(query(wi), wi, 0, uc, u1, u2);
}

double BrdfTable::exit_pdf(const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return 0;
    const Query q = query(wi);
    const double total = mixture_total(q, 0);
    if (!(total > 0)) return 0;
    return density(q, slot_points(q, wo, true), total, 0);
}

BsdfEval BrdfTable::f_and_exit_pdf(const Vec3& wi, const Vec3& wo) const {
    if (!(wi.z > 0) || !(wo.z > 0)) return {Spectrum(wavelength_count()), 0};
    return eval_part(query(wi), wi, wo, 0);
}

BsdfEval BrdfTable::eval_part(const Query& q, const Vec3& wi, const Vec3& wo, int part) const {
    BsdfEval out{Spectrum(wavelength_count()), 0};
    const SlotPoints at = part == 1 ? transmission_points(q, wi, wo, true) : slot_points(q, wo, true);
    if (part == 0)
        reflection_value(q, wi, wo, at, out.f);
    else
        interpolate(q, m_transmission, at, out.f);
    const double total = mixture_total(q, part);
    out.pdf = total > 0 ? density(q, at, total, part) : 0.0;
    return out;
}

double BrdfTable::transmitted_share(const Vec3& wi) const {
    if (!(wi.z > 0) || !m_data.has_transmission) return 0;
    return share_of(query(wi));
}

double BrdfTable::share_of(const Query& q) const {
    if (!m_data.has_transmission) return 0;
    const double r = mixture_total(q, 0), t = mixture_total(q, 1);
    return r + t > 0 ? t / (r + t) : 0.0;
}

BsdfEval BrdfTable::scatter_eval(const Vec3& wi, const Vec3& wo) const {
    const bool transmitted = wo.z < 0;
    if (!(wi.z > 0) || !(wo.z != 0) || (transmitted && !m_data.has_transmission))
        return {Spectrum(wavelength_count()), 0};
    const Query q = query(wi);
    BsdfEval out = eval_part(q, wi, wo, transmitted ? 1 : 0);
    const double share = share_of(q);
    out.pdf *= transmitted ? share : 1 - share;
    return out;
}

std::optional<ExitSample> BrdfTable::sample_scatter(const Vec3& wi, double uc, double u1, double u2,
                                                    bool* transmitted) const {
    if (!(wi.z > 0)) return std::nullopt;
    const Query q = query(wi);
    const double share = share_of(q);
    const bool transmit = uc < share;
    // uc, rescaled onto [0, 1) within the part chosen, picks the neighbour and leaf.
    const double u = std::min(transmit ? uc / share : (uc - share) / (1 - share), std::nextafter(1.0, 0.0));
    std::optional<ExitSample> s = sample_part(q, wi, transmit ? 1 : 0, u, u1, u2);
    if (!s) return std::nullopt;
    s->pdf *= transmit ? share : 1 - share;
    if (!(s->pdf > 0)) return std::nullopt;
    if (transmitted) *transmitted = transmit;
    return s;
}

double BrdfTable::density(const Query& q, const SlotPoints& p, double total, int part) const {
    const DomeReconstruction& r = part == 0 ? m_reflection : m_transmission;
    double density = 0;
    for (int c = 0; c < q.count; ++c) {
        const uint16_t k = q.n[c].incidence;
        int column = 0, slot = 1;
        slot_of(q, k, column, slot);
        const DomeReconstruction::Point& at = p.p[column][slot];
        const double e = r.leaf_energy(k, at.leaf);
        if (!(e > 0)) continue;
        // P_k (E_kL / E_k) g_kL(v_k) |d omega_k / d omega| with P_k = w_k E_k / total: the E_k
        // cancel.
        density += q.n[c].weight * e / total * r.density_in_leaf(k, at, p.v[column][slot]) *
                   p.jacobian[column][slot];
    }
    return density;
}

double BrdfTable::table_albedo(uint16_t k, int wavelength) const {
    double a = 0;
    for (int32_t l = 0; l < m_data.reflection.dome.leaf_count(); ++l)
        a += m_reflection.leaf_value(k, l, static_cast<size_t>(wavelength)) *
             m_reflection.leaf_projected_solid_angle(k, l);
    return a;
}

double BrdfTable::projected_solid_angle(uint16_t k, int32_t leaf) const {
    return m_reflection.leaf_projected_solid_angle(k, leaf);
}

}  // namespace folio
