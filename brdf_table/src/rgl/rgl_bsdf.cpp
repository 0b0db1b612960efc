#include "folio/rgl/rgl_bsdf.h"

#include <algorithm>
#include <cmath>

#include "folio/conventions.h"
#include "folio/error.h"

namespace folio {
namespace {

std::string shape_text(const TensorField& f) {
    std::string s = "[";
    for (size_t k = 0; k < f.shape.size(); ++k)
        s += (k ? ", " : "") + std::to_string(f.shape[k]);
    return s + "]";
}

/// The field, required to be `type` of rank `rank`.
const TensorField& need(const TensorFile& file, const std::string& where, const std::string& name,
                        TensorType type, size_t rank) {
    const TensorField& f = file.field(name, where);
    if (f.type != type || f.shape.size() != rank)
        throw Error(where + ": field '" + name + "' is " + to_string(f.type) + " " + shape_text(f) +
                    ", expected " + to_string(type) + " of rank " + std::to_string(rank));
    return f;
}

std::vector<double> to_double(const std::vector<float>& v) {
    return {v.begin(), v.end()};
}

}  // namespace

double rgl_theta_to_u(double theta_rad) {
    return std::sqrt(std::max(0.0, theta_rad) * (2 / kPi));
}
double rgl_u_to_theta(double u) {
    return u * u * (kPi / 2);
}
double rgl_phi_to_u(double phi_rad) {
    return (phi_rad + kPi) / (2 * kPi);
}
double rgl_u_to_phi(double u) {
    return (2 * u - 1) * kPi;
}
double rgl_elevation(const Vec3& w) {
    const double d = std::sqrt(w.x * w.x + w.y * w.y + (w.z - 1) * (w.z - 1));
    return 2 * std::asin(std::min(1.0, 0.5 * d));
}

RglBsdf::RglBsdf(const TensorFile& file, const std::string& where) {
    const TensorField& description = need(file, where, "description", TensorType::UInt8, 1);
    m_description.assign(description.bytes.begin(), description.bytes.end());
    const TensorField& theta_i = need(file, where, "theta_i", TensorType::Float32, 1);
    const TensorField& phi_i = need(file, where, "phi_i", TensorType::Float32, 1);
    const TensorField& ndf = need(file, where, "ndf", TensorType::Float32, 2);
    const TensorField& sigma = need(file, where, "sigma", TensorType::Float32, 2);
    const TensorField& vndf = need(file, where, "vndf", TensorType::Float32, 4);
    const TensorField& luminance = need(file, where, "luminance", TensorType::Float32, 4);
    const TensorField& jacobian = need(file, where, "jacobian", TensorType::UInt8, 1);
    m_rgb = !file.has("spectra") && file.has("rgb");
    const TensorField& spectra = need(file, where, m_rgb ? "rgb" : "spectra", TensorType::Float32, 5);
    const uint64_t P = phi_i.shape[0], T = theta_i.shape[0];
    uint64_t channels = 3;
    if (!m_rgb) {
        const TensorField& wl = need(file, where, "wavelengths", TensorType::Float32, 1);
        m_wavelengths = to_double(wl.floats(where));
        channels = wl.shape[0];
    }
    const auto fail = [&](const std::string& what) { throw Error(where + ": " + what); };
    if (P == 0 || T == 0 || channels == 0)
        fail("phi_i, theta_i and the channels need at least one node each");
    if (vndf.shape[0] != P || vndf.shape[1] != T)
        fail("vndf is " + shape_text(vndf) + ", expected [phi_i, theta_i, ...] = [" + std::to_string(P) +
             ", " + std::to_string(T) + ", ...]");
    if (luminance.shape[0] != P || luminance.shape[1] != T || luminance.shape[2] != luminance.shape[3])
        fail("luminance is " + shape_text(luminance) + ", expected [phi_i, theta_i, n, n]");
    if (spectra.shape[0] != P || spectra.shape[1] != T || spectra.shape[2] != channels ||
        spectra.shape[3] != luminance.shape[2] || spectra.shape[4] != luminance.shape[3])
        fail(spectra.name + " is " + shape_text(spectra) + ", expected [phi_i, theta_i, " +
             (m_rgb ? std::string("3") : "wavelengths") +
             ", n, n] with luminance's n = " + std::to_string(luminance.shape[2]));
    if (jacobian.shape[0] != 1) fail("jacobian must hold one value");
    for (const TensorField* g : {&ndf, &sigma, &vndf, &luminance, &spectra})
        if (g->shape[g->shape.size() - 1] < 2 || g->shape[g->shape.size() - 2] < 2 ||
            g->shape[g->shape.size() - 1] > 4096 || g->shape[g->shape.size() - 2] > 4096)
            fail("field '" + g->name + "' " + shape_text(*g) + ": its grids need 2..4096 nodes a side");
    m_jacobian = jacobian.bytes[0] != 0;
    m_theta_i = to_double(theta_i.floats(where));
    m_phi_i = to_double(phi_i.floats(where));
    m_isotropic = P <= 2;
    if (!m_isotropic && std::lround(2 * kPi / (m_phi_i.back() - m_phi_i.front())) != 1)
        fail(
            "phi_i must span the whole circle (-180..180 deg) on an anisotropic file; symmetry-reduced files "
            "are not read");
    m_resolution = static_cast<int>(spectra.shape[3]);
    const auto grid = [&](const TensorField& g, std::vector<std::vector<double>> params, bool sampled) {
        const size_t r = g.shape.size();
        try {
            return BilinearWarp(static_cast<int>(g.shape[r - 1]), static_cast<int>(g.shape[r - 2]),
                                g.floats(where), std::move(params), sampled, sampled);
        } catch (const Error& e) {
            throw Error(where + ": field '" + g.name + "': " + e.what());
        }
    };
    // The azimuth of wi picks the slice as the renderers pick it, also on an isotropic file (its
    // phi_i one node, or two, between which they too interpolate by the absolute azimuth).
    const std::vector<double>& phi_nodes = m_phi_i;
    std::vector<double> channel_nodes = m_rgb ? std::vector<double>{0, 1, 2} : m_wavelengths;
    m_ndf = grid(ndf, {}, false);
    m_sigma = grid(sigma, {}, false);
    m_vndf = grid(vndf, {phi_nodes, m_theta_i}, true);
    m_luminance = grid(luminance, {phi_nodes, m_theta_i}, true);
    m_spectra = grid(spectra, {phi_nodes, m_theta_i, channel_nodes}, false);
}

RglBsdf RglBsdf::load(const std::string& path) {
    return RglBsdf(TensorFile::read(path), path);
}

RglBsdf::Lookup RglBsdf::lookup(const Vec3& wi, const Vec3& wo) const {
    Lookup q;
    if (!(wi.z > 0 && wo.z > 0)) return q;
    const Vec3 sum = wi + wo;
    const double len = length(sum);
    if (!(len > 0)) return q;
    q.wm = sum / len;
    const double theta_i = rgl_elevation(wi), phi_i = std::atan2(wi.y, wi.x);
    const double theta_m = rgl_elevation(q.wm), phi_m = std::atan2(q.wm.y, q.wm.x);
    q.params[0] = phi_i;
    q.params[1] = theta_i;
    q.u_i[0] = rgl_theta_to_u(theta_i);
    q.u_i[1] = rgl_phi_to_u(phi_i);
    q.u_m[0] = rgl_theta_to_u(theta_m);
    const double v = rgl_phi_to_u(m_isotropic ? phi_m - phi_i : phi_m);
    q.u_m[1] = v - std::floor(v);
    q.s = m_vndf.invert(q.u_m[0], q.u_m[1], q.params);
    q.valid = true;
    return q;
}

double RglBsdf::scale(const Lookup& q) const {
    if (!m_jacobian) return 1;
    const double sigma = m_sigma.eval(q.u_i[0], q.u_i[1]);
    return sigma > 0 ? m_ndf.eval(q.u_m[0], q.u_m[1]) / (4 * sigma) : 0;
}

std::vector<double> RglBsdf::f(const Vec3& wi, const Vec3& wo) const {
    return f_of(lookup(wi, wo), wo.z);
}

std::vector<double> RglBsdf::f_of(const Lookup& q, double cos_o) const {
    std::vector<double> out(channel_count(), 0.0);
    if (!q.valid) return out;
    const double k = scale(q) / cos_o;
    for (int c = 0; c < channel_count(); ++c) {
        const double p[3] = {q.params[0], q.params[1], m_rgb ? c : m_wavelengths[c]};
        out[c] = std::max(0.0, m_spectra.eval(q.s.x, q.s.y, p) * k);
    }
    return out;
}

double RglBsdf::f_at(const Vec3& wi, const Vec3& wo, double wavelength_nm) const {
    const Lookup q = lookup(wi, wo);
    if (!q.valid) return 0;
    const double p[3] = {q.params[0], q.params[1], wavelength_nm};
    return std::max(0.0, m_spectra.eval(q.s.x, q.s.y, p) * scale(q) / wo.z);
}

double RglBsdf::pdf(const Vec3& wi, const Vec3& wo) const {
    return pdf_of(lookup(wi, wo), wi);
}

double RglBsdf::pdf_of(const Lookup& q, const Vec3& wi) const {
    if (!q.valid) return 0;
    const double p_lum = m_luminance.eval(q.s.x, q.s.y, q.params);
    const double sin_m = std::sqrt(q.wm.x * q.wm.x + q.wm.y * q.wm.y);
    const double jac = 4 * dot(wi, q.wm) * std::max(2 * kPi * kPi * q.u_m[0] * sin_m, 1e-6);
    return jac > 0 ? q.s.pdf * p_lum / jac : 0;
}

std::optional<RglSample> RglBsdf::sample(const Vec3& wi, double u1, double u2) const {
    if (!(wi.z > 0)) return std::nullopt;
    const double theta_i = rgl_elevation(wi), phi_i = std::atan2(wi.y, wi.x);
    const double params[2] = {phi_i, theta_i};
    const WarpPoint s = m_luminance.sample(u1, u2, params);
    const WarpPoint m = m_vndf.sample(s.x, s.y, params);
    const double theta_m = rgl_u_to_theta(m.x), phi_m = rgl_u_to_phi(m.y) + (m_isotropic ? phi_i : 0.0);
    const Vec3 wm = spherical_direction(theta_m, phi_m);
    const Vec3 wo = 2 * dot(wi, wm) * wm - wi;
    if (!(wo.z > 0)) return std::nullopt;
    RglSample out;
    out.wo = normalize(wo);
    // The density is that of the direction as pdf() finds it (the warp inverted at wo's own
    // half vector), so sample() and pdf() agree to the last bit.
    const Lookup q = lookup(wi, out.wo);
    out.f = f_of(q, out.wo.z);
    out.pdf = pdf_of(q, wi);
    if (!(out.pdf > 0) || !std::isfinite(out.pdf)) return std::nullopt;
    return out;
}

RglMaterial::RglMaterial(RglBsdf file) : m_file(std::move(file)) {
    if (m_file.channel_count() > kMaxWavelengths)
        throw Error("RGL file with " + std::to_string(m_file.channel_count()) + " wavelengths: at most " +
                    std::to_string(kMaxWavelengths) + " can be rendered");
}

Spectrum RglMaterial::f(const Vec3& wi, const Vec3& wo) const {
    const std::vector<double> v = m_file.f(wo, wi);
    Spectrum out(static_cast<int>(v.size()));
    for (size_t c = 0; c < v.size(); ++c)
        out[static_cast<int>(c)] = v[c];
    return out;
}

std::optional<BsdfSample> RglMaterial::sample(const Vec3& wo, double /*uc*/, double u1, double u2) const {
    const std::optional<RglSample> s = m_file.sample(wo, u1, u2);
    if (!s) return std::nullopt;
    Spectrum f(static_cast<int>(s->f.size()));
    for (size_t c = 0; c < s->f.size(); ++c)
        f[static_cast<int>(c)] = s->f[c];
    return make_sample(s->wo, {f, s->pdf});
}

}  // namespace folio
