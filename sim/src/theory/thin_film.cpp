#include "folio/theory/thin_film.h"

#include <cmath>

namespace folio::theory {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// N cos(theta) in a medium of index N by Snell's invariant, the decaying root.
Complex n_cos(Complex n, double n0, double cos_theta0) {
    const double s0 = n0 * std::sqrt(std::max(0.0, 1 - cos_theta0 * cos_theta0));
    Complex nc = std::sqrt(n * n - s0 * s0);
    // A propagating wave carries energy away (Re > 0), an evanescent one decays (Im > 0); the
    // sign of a tiny imaginary part alone (an absorbing incidence medium) must not decide.
    const bool evanescent = std::fabs(nc.imag()) > std::fabs(nc.real());
    if (evanescent ? nc.imag() < 0 : nc.real() < 0) nc = -nc;
    return nc;
}

Complex admittance(Complex n, Complex nc, bool s) {
    return s ? nc : n * n / nc;
}

// Fresnel amplitude from medium a to b, written with the tilted admittances.
Complex interface_r(Complex ea, Complex eb) {
    return (ea - eb) / (ea + eb);
}

}  // namespace

FilmRT characteristic_matrix(double n0, const std::vector<FilmLayerSpec>& layers, Complex n_sub,
                             double cos_theta0, double lambda_nm, bool s) {
    const Complex eta0 = admittance(n0, n_cos(n0, n0, cos_theta0), s);
    const Complex nc_sub = n_cos(n_sub, n0, cos_theta0);
    const Complex eta_sub = admittance(n_sub, nc_sub, s);
    // [B; C] = M_1 M_2 ... M_q [1; eta_sub], applied from the substrate up.
    Complex B = 1.0, C = eta_sub;
    for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
        const Complex nc = n_cos(it->n, n0, cos_theta0);
        const Complex eta = admittance(it->n, nc, s);
        Complex delta = kTwoPi * nc * it->thickness_nm / lambda_nm;
        delta = Complex(std::fmod(delta.real(), kTwoPi), delta.imag());  // the phase, reduced
        const Complex c = std::cos(delta), sn = std::sin(delta);
        const Complex b2 = c * B - Complex(0, 1) * sn / eta * C;
        const Complex c2 = -Complex(0, 1) * eta * sn * B + c * C;
        B = b2;
        C = c2;
    }
    FilmRT out;
    const Complex den = eta0 * B + C;
    out.r = (eta0 * B - C) / den;
    out.t = 2.0 * eta0 / den;
    out.R = std::norm(out.r);
    out.T = 4.0 * eta0.real() * eta_sub.real() / std::norm(den);
    return out;
}

FilmRT airy_single_film(double n0, Complex n1, double d_nm, Complex n2, double cos_theta0, double lambda_nm,
                        bool s) {
    const Complex e0 = admittance(n0, n_cos(n0, n0, cos_theta0), s);
    const Complex nc1 = n_cos(n1, n0, cos_theta0), nc2 = n_cos(n2, n0, cos_theta0);
    const Complex e1 = admittance(n1, nc1, s), e2 = admittance(n2, nc2, s);
    const Complex r01 = interface_r(e0, e1), r12 = interface_r(e1, e2);
    const Complex t01 = 2.0 * e0 / (e0 + e1), t12 = 2.0 * e1 / (e1 + e2);
    const Complex phase = std::exp(Complex(0, 2) * (kTwoPi * nc1 * d_nm / lambda_nm));
    const Complex half = std::exp(Complex(0, 1) * (kTwoPi * nc1 * d_nm / lambda_nm));
    FilmRT out;
    out.r = (r01 + r12 * phase) / (1.0 + r01 * r12 * phase);
    out.t = t01 * t12 * half / (1.0 + r01 * r12 * phase);
    out.R = std::norm(out.r);
    // T = Re(eta2) / Re(eta0) |t|^2 with the admittance-normalised amplitude (the t above is the
    // admittance form: t_s = 2 e0 / (e0 + e1) etc.)
    out.T = e2.real() / e0.real() * std::norm(out.t);
    return out;
}

FilmRT incoherent_single_film(double n0, Complex n1, double d_nm, Complex n2, double cos_theta0,
                              double lambda_nm, bool s) {
    const Complex e0 = admittance(n0, n_cos(n0, n0, cos_theta0), s);
    const Complex nc1 = n_cos(n1, n0, cos_theta0), nc2 = n_cos(n2, n0, cos_theta0);
    const Complex e1 = admittance(n1, nc1, s), e2 = admittance(n2, nc2, s);
    const double R01 = std::norm(interface_r(e0, e1)), R12 = std::norm(interface_r(e1, e2));
    const double T01 = 1 - R01, T12 = 1 - R12;
    // single pass: |exp(i delta)|^2 = exp(-2 Im delta)
    const double a = std::exp(-2.0 * (kTwoPi * nc1 * d_nm / lambda_nm).imag());
    FilmRT out;
    const double den = 1 - R01 * R12 * a * a;
    out.R = R01 + T01 * T01 * R12 * a * a / den;
    out.T = T01 * T12 * a / den;
    return out;
}

}  // namespace folio::theory
