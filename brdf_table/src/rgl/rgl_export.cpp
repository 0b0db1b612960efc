#include "folio/rgl/rgl_export.h"

#include <algorithm>
#include <cmath>

#include "folio/cie.h"
#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/quantiles.h"
#include "folio/rng.h"

namespace folio {
namespace {

constexpr double kTopThetaDeg = 89;           // the last theta_i node
constexpr double kRetroThetaLimitDeg = 89.5;  // retro-reflection looked up no closer to grazing
constexpr double kNdfFloor = 1e-4, kLuminanceFloor = 1e-6;

/// What one table value becomes in the file: its wavelengths, or linear sRGB (clamped at 0:
/// the file's values must be non-negative), and the luminance of either.
struct Channels {
    SpectralWeights weights;
    bool rgb = false;
    int count() const { return rgb ? 3 : static_cast<int>(weights.y.size()); }
    void of(const Spectrum& f, double* out) const {
        const std::vector<double> v = f.to_vector();
        if (!rgb) {
            for (size_t l = 0; l < v.size(); ++l)
                out[l] = std::max(0.0, v[l]);
            return;
        }
        const Rgb3 c = spectrum_to_linear_srgb(weights, v.data());
        for (int k = 0; k < 3; ++k)
            out[k] = std::max(0.0, c[k]);
    }
    double luminance(const double* values) const {
        if (rgb) return linear_srgb_luminance(values[0], values[1], values[2]);
        double y = 0;
        for (size_t l = 0; l < weights.y.size(); ++l)
            y += weights.y[l] * values[l];
        return y;
    }
};

/// The direction of the unit-square point (x, y) of the format.
Vec3 direction_of(double x, double y) {
    return spherical_direction(rgl_u_to_theta(x), rgl_u_to_phi(y));
}

/// Quadrature of the NDF grid's interpolant over the hemisphere: half vectors and their
/// weights D(m) d omega (d omega = 2 pi^2 u sin theta du dv), k x k midpoints a cell.
struct NdfQuadrature {
    std::vector<Vec3> m;
    std::vector<double> weight;  // per point: d omega, without D
    std::vector<double> d;       // per point: D(m), bilinear from the nodes
    void build(int n) {
        const int k = n <= 32 ? 2 : 1;
        const double h = 1.0 / (n - 1);
        for (int y = 0; y + 1 < n; ++y)
            for (int x = 0; x + 1 < n; ++x)
                for (int b = 0; b < k; ++b)
                    for (int a = 0; a < k; ++a) {
                        const double u = (x + (a + 0.5) / k) * h, v = (y + (b + 0.5) / k) * h;
                        const double theta = rgl_u_to_theta(u);
                        m.push_back(direction_of(u, v));
                        weight.push_back(2 * kPi * kPi * u * std::sin(theta) * h * h / (k * k));
                    }
    }
    void set(const std::vector<double>& nodes, int n) {
        const int k = n <= 32 ? 2 : 1;
        d.clear();
        for (int y = 0; y + 1 < n; ++y)
            for (int x = 0; x + 1 < n; ++x)
                for (int b = 0; b < k; ++b)
                    for (int a = 0; a < k; ++a) {
                        const double s = (a + 0.5) / k, t = (b + 0.5) / k;
                        const double* r0 = &nodes[static_cast<size_t>(y) * n + x];
                        const double* r1 = r0 + n;
                        d.push_back((1 - t) * ((1 - s) * r0[0] + s * r0[1]) +
                                    t * ((1 - s) * r1[0] + s * r1[1]));
                    }
    }
    /// int D(m) <w . m> d omega.
    double projected(const Vec3& w) const {
        double sum = 0;
        for (size_t p = 0; p < m.size(); ++p)
            sum += d[p] * weight[p] * std::max(0.0, dot(w, m[p]));
        return sum;
    }
};

/// sigma at every node direction of the n x n grid (an isotropic one computed along a row).
std::vector<double> projected_area(const NdfQuadrature& q, int n, bool isotropic) {
    std::vector<double> sigma(static_cast<size_t>(n) * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const size_t k = static_cast<size_t>(y) * n + x;
            sigma[k] =
                isotropic && y > 0 ? sigma[x] : q.projected(direction_of(x / (n - 1.0), y / (n - 1.0)));
        }
    return sigma;
}

double peak_of(const std::vector<double>& v) {
    double p = 0;
    for (double x : v)
        p = std::max(p, x);
    return p;
}

std::vector<float> to_float(const std::vector<double>& v) {
    return {v.begin(), v.end()};
}

}  // namespace

TensorFile export_rgl(const BrdfTable& table, const RglExportOptions& o, RglExportSummary* summary) {
    const TableData& d = table.data();
    const int n = o.resolution;
    if (n < 4 || n > 256) throw Error("--resolution " + std::to_string(n) + ": expected 4..256 nodes a side");
    const int T = o.theta_count ? o.theta_count : n + 1;
    if (T < 2 || T > 256) throw Error("--theta-count " + std::to_string(T) + ": expected 2..256");
    const bool iso = d.isotropic;
    const int P = iso ? 1 : (o.phi_count ? o.phi_count : n / 2 + 1);
    if (P < 1 || (!iso && (P < 3 || P > 256)))
        throw Error("--phi-count " + std::to_string(P) + ": expected 3..256");
    if (o.ndf_iterations < 1 || o.ndf_iterations > 100) throw Error("ndf iterations: expected 1..100");
    Channels ch{spectral_weights(d.wavelengths_nm), o.rgb};
    const int C = ch.count();
    const size_t nn = static_cast<size_t>(n) * n;
    std::vector<double> value(C);

    // 1. The NDF by power iteration on the retro-reflection.
    std::vector<double> retro_cos(nn);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const size_t k = static_cast<size_t>(y) * n + x;
            if (iso && y > 0) {
                retro_cos[k] = retro_cos[x];
                continue;
            }
            const double u = x / (n - 1.0), theta = rgl_u_to_theta(u);
            const Vec3 w = spherical_direction(std::min(theta, radians(kRetroThetaLimitDeg)),
                                               rgl_u_to_phi(y / (n - 1.0)));
            ch.of(table.f(w, w), value.data());
            retro_cos[k] = std::max(0.0, ch.luminance(value.data())) * std::max(0.0, std::cos(theta));
        }
    NdfQuadrature q;
    q.build(n);
    std::vector<double> D = retro_cos;
    if (peak_of(D) <= 0) std::fill(D.begin(), D.end(), 1.0);  // a black table
    const auto normalise = [&](std::vector<double>& nodes) {
        q.set(nodes, n);
        double integral = 0;
        for (size_t p = 0; p < q.m.size(); ++p)
            integral += q.d[p] * q.weight[p] * q.m[p].z;
        for (double& v : nodes)
            v = integral > 0 ? v / integral : 1.0;
        q.set(nodes, n);
    };
    normalise(D);
    double change = 0;
    for (int it = 0; it < o.ndf_iterations; ++it) {
        const std::vector<double> sigma = projected_area(q, n, iso);
        std::vector<double> next(nn);
        for (size_t k = 0; k < nn; ++k)
            next[k] = retro_cos[k] * sigma[k];
        if (peak_of(next) <= 0) break;
        normalise(next);
        const double peak = peak_of(next);
        change = 0;
        for (size_t k = 0; k < nn; ++k)
            change = std::max(change, std::fabs(next[k] - D[k]) / peak);
        D = std::move(next);
    }
    const double peak = peak_of(D);
    for (double& v : D)
        v = std::max(v, kNdfFloor * peak);
    q.set(D, n);
    const std::vector<float> ndf = to_float(D), sigma = to_float(projected_area(q, n, iso));
    const BilinearWarp ndf_grid(n, n, ndf, {}, false, false), sigma_grid(n, n, sigma, {}, false, false);

    // 2-4. Per incidence: the VNDF, the spectra on its warped grid and their luminance.
    std::vector<float> theta_i(T), phi_i(P);
    for (int t = 0; t < T; ++t)
        theta_i[t] = static_cast<float>(radians(kTopThetaDeg) * t / (T - 1));
    for (int p = 0; p < P; ++p)
        phi_i[p] = iso ? 0.0f : static_cast<float>(-kPi + 2 * kPi * p / (P - 1));
    std::vector<float> vndf(static_cast<size_t>(P) * T * nn), luminance(vndf.size()),
        spectra(static_cast<size_t>(P) * T * C * nn);
    std::vector<double> slice(nn), lum(nn);
    for (int p = 0; p < P; ++p)
        for (int t = 0; t < T; ++t) {
            const double th = theta_i[t], ph = phi_i[p];
            const Vec3 wi = spherical_direction(th, ph);
            const size_t at = static_cast<size_t>(p) * T + t;
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const double u = x / (n - 1.0), v = y / (n - 1.0);
                    const Vec3 m = spherical_direction(rgl_u_to_theta(u), rgl_u_to_phi(v) + (iso ? ph : 0.0));
                    slice[static_cast<size_t>(y) * n + x] = ndf_grid.eval(u, v) * std::max(0.0, dot(wi, m)) *
                                                            2 * kPi * kPi * u * std::sin(rgl_u_to_theta(u));
                }
            const std::vector<float> slice_f = to_float(slice);
            std::copy(slice_f.begin(), slice_f.end(), vndf.begin() + at * nn);
            const BilinearWarp warp(n, n, slice_f, {}, true, true);
            const double sigma_i = sigma_grid.eval(rgl_theta_to_u(th), rgl_phi_to_u(ph));
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const size_t k = static_cast<size_t>(y) * n + x;
                    const WarpPoint um = warp.sample(x / (n - 1.0), y / (n - 1.0));
                    const Vec3 m =
                        spherical_direction(rgl_u_to_theta(um.x), rgl_u_to_phi(um.y) + (iso ? ph : 0.0));
                    const Vec3 wo = 2 * dot(wi, m) * m - wi;
                    std::fill(value.begin(), value.end(), 0.0);
                    if (wo.z > 1e-9) {
                        ch.of(table.f(wi, normalize(wo)), value.data());
                        const double scale = wo.z * 4 * sigma_i / ndf_grid.eval(um.x, um.y);
                        for (double& c : value)
                            c *= scale;
                    }
                    for (int c = 0; c < C; ++c)
                        spectra[(at * C + c) * nn + k] = static_cast<float>(value[c]);
                    lum[k] = std::max(0.0, ch.luminance(value.data()));
                }
            const double lum_peak = peak_of(lum);
            for (size_t k = 0; k < nn; ++k)
                luminance[at * nn + k] =
                    static_cast<float>(lum_peak > 0 ? std::max(lum[k], kLuminanceFloor * lum_peak) : 1.0);
        }

    TensorFile file;
    file.add_bytes("description", o.description.empty() ? "Folio BRDF table " + d.name : o.description);
    file.add_u8("jacobian", {1}, {1});
    file.add_floats("theta_i", {static_cast<uint64_t>(T)}, theta_i);
    file.add_floats("phi_i", {static_cast<uint64_t>(P)}, phi_i);
    file.add_floats("ndf", {static_cast<uint64_t>(n), static_cast<uint64_t>(n)}, ndf);
    file.add_floats("sigma", {static_cast<uint64_t>(n), static_cast<uint64_t>(n)}, sigma);
    const std::vector<uint64_t> grids = {static_cast<uint64_t>(P), static_cast<uint64_t>(T),
                                         static_cast<uint64_t>(n), static_cast<uint64_t>(n)};
    file.add_floats("vndf", grids, vndf);
    file.add_floats("luminance", grids, luminance);
    const std::vector<uint64_t> five = {grids[0], grids[1], static_cast<uint64_t>(C), grids[2], grids[3]};
    if (o.rgb) {
        file.add_floats("rgb", five, spectra);
    } else {
        file.add_floats("wavelengths", {static_cast<uint64_t>(C)}, to_float(d.wavelengths_nm));
        file.add_floats("spectra", five, spectra);
    }
    if (summary) {
        *summary = {};
        summary->theta_count = T;
        summary->phi_count = P;
        summary->resolution = n;
        summary->channels = C;
        summary->ndf_iterations = o.ndf_iterations;
        summary->ndf_last_change = change;
        if (d.has_transmission) summary->dropped.push_back("transmission (the format holds reflection only)");
        if (d.back) summary->dropped.push_back("the back side (the format holds one side)");
        if (d.polarization != Polarization::Unpolarized)
            summary->dropped.push_back(std::string("the polarisation of the simulated light (") +
                                       to_string(d.polarization) + "; the file is read as unpolarised)");
    }
    return file;
}

RglFidelity compare_rgl(const RglBsdf& file, const BrdfTable& table, int pairs, uint64_t seed,
                        double max_theta_deg) {
    if (pairs < 1) throw Error("compare: need at least one direction pair");
    const TableData& d = table.data();
    if (!file.rgb() && file.channel_count() != static_cast<int>(d.wavelength_count()))
        throw Error("compare: the file has " + std::to_string(file.channel_count()) +
                    " wavelengths, the table " + std::to_string(d.wavelength_count()));
    Channels ch{spectral_weights(d.wavelengths_nm), file.rgb()};
    std::vector<double> truth(ch.count());
    Rng rng(seed, 0x52474c);  // "RGL"
    const double cos_max = std::cos(radians(max_theta_deg));
    auto draw = [&] {
        const double c = 1 - rng.uniform() * (1 - cos_max), s = std::sqrt(std::max(0.0, 1 - c * c));
        const double phi = 2 * kPi * rng.uniform();
        return Vec3{s * std::cos(phi), s * std::sin(phi), c};
    };
    std::vector<double> rel;
    double retro2 = 0, mirror2 = 0;
    size_t retro_n = 0, mirror_n = 0;
    // The difference of a pair: |f_file - f_table| / |f_table| over the channels (the L2 norm), so
    // a channel in which the sheet is nearly black (cyan ink in the red) weighs by what it holds.
    auto difference = [&](const Vec3& wi, const Vec3& wo, double* r) {
        ch.of(table.f(wi, wo), truth.data());
        const std::vector<double> got = file.f(wi, wo);
        double d2 = 0, t2 = 0;
        for (size_t c = 0; c < truth.size(); ++c) {
            d2 += (got[c] - truth[c]) * (got[c] - truth[c]);
            t2 += truth[c] * truth[c];
        }
        if (!(t2 > 0)) return false;
        *r = std::sqrt(d2 / t2);
        return true;
    };
    for (int k = 0; k < pairs; ++k) {
        const Vec3 wi = draw(), wo = draw();
        double r = 0;
        if (difference(wi, wo, &r)) rel.push_back(r);
        if (difference(wi, wi, &r)) {
            retro2 += r * r;
            ++retro_n;
        }
        if (difference(wi, mirror_direction(wi), &r)) {
            mirror2 += r * r;
            ++mirror_n;
        }
    }
    RglFidelity out;
    out.pairs = pairs;
    out.max_theta_deg = max_theta_deg;
    double sum2 = 0;
    for (double r : rel)
        sum2 += r * r;
    if (!rel.empty()) {
        out.rms_rel = std::sqrt(sum2 / static_cast<double>(rel.size()));
        const MedianP90 q = median_and_p90(rel);
        out.median_abs_rel = q.median;
        out.p90_abs_rel = q.p90;
    }
    out.retro_rms_rel = retro_n ? std::sqrt(retro2 / static_cast<double>(retro_n)) : 0;
    out.mirror_rms_rel = mirror_n ? std::sqrt(mirror2 / static_cast<double>(mirror_n)) : 0;
    return out;
}

}  // namespace folio
