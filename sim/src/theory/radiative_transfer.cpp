#include "folio/theory/radiative_transfer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "folio/conventions.h"
#include "folio/sampling.h"
#include "folio/theory/quadrature.h"

namespace folio::theory {

namespace {

/// int_0^1 f(mu) d mu by Gauss-Legendre on `panels` equal panels (the HG peak near mu = +-1
/// and the exponentials near mu = 0 are smooth on each panel).
template <typename F> double integrate_unit(F f, int panels = 400) {
    static const Quadrature q = gauss_legendre_unit(8);
    double sum = 0;
    for (int p = 0; p < panels; ++p) {
        const double a = static_cast<double>(p) / panels, h = 1.0 / panels;
        for (size_t i = 0; i < q.x.size(); ++i)
            sum += h * q.w[i] * f(a + h * q.x[i]);
    }
    return sum;
}

}  // namespace

SingleScattering single_scattering_slab(double tau, double albedo, double g) {
    SingleScattering s;
    s.reflectance =
        albedo * 2 * kPi * integrate_unit([&](double mu) {
            // mu / (1 + mu) (1 - exp(-tau (1 + 1/mu))), written with expm1 for small tau.
            return henyey_greenstein_pdf(g, -mu) * mu / (1 + mu) * -std::expm1(-tau * (1 + 1 / mu));
        });
    s.transmittance = albedo * 2 * kPi * integrate_unit([&](double mu) {
                          // mu / (mu - 1) (exp(-tau/mu) - exp(-tau)) = tau exp(-tau) (1 - exp(-x)) / x,
                          // x = tau (1 - mu) / mu: no cancellation as mu -> 1.
                          const double x = tau * (1 - mu) / mu;
                          const double ratio = x > 1e-12 ? -std::expm1(-x) / x : 1.0;
                          return henyey_greenstein_pdf(g, mu) * tau * std::exp(-tau) * ratio;
                      });
    return s;
}

static const Quadrature& h_nodes() {
    static const Quadrature q = gauss_legendre_unit(96);
    return q;
}

ChandrasekharH::ChandrasekharH(double albedo)
    : m_albedo(std::clamp(albedo, 0.0, 1.0)), m_conservative_form(m_albedo >= 0.999) {
    const Quadrature& q = h_nodes();
    const size_t n = q.x.size();
    m_h.assign(n, 1.0);
    // Iterated from H = 1 on the nodes; each sweep increases H towards the solution.
    std::vector<double> next(n);
    const int sweeps = m_conservative_form ? 40000 : 5000;
    for (int it = 0; it < sweeps; ++it) {
        double change = 0;
        for (size_t i = 0; i < n; ++i) {
            next[i] = (*this)(q.x[i]);
            change = std::max(change, std::abs(next[i] - m_h[i]));
        }
        m_h.swap(next);
        if (change < 1e-13) break;
    }
}

double ChandrasekharH::operator()(double mu) const {
    const Quadrature& q = h_nodes();
    double sum = 0;
    if (m_conservative_form) {
        for (size_t j = 0; j < q.x.size(); ++j)
            sum += q.w[j] * m_h[j] / (mu + q.x[j]);
        return 1.0 / std::max(1e-300, 1 - 0.5 * m_albedo * mu * sum);
    }
    for (size_t j = 0; j < q.x.size(); ++j)
        sum += q.w[j] * q.x[j] * m_h[j] / (mu + q.x[j]);
    return 1.0 / (std::sqrt(1 - m_albedo) + 0.5 * m_albedo * sum);
}

double semi_infinite_isotropic_albedo(double albedo, double mu0) {
    return 1 - ChandrasekharH(albedo)(mu0) * std::sqrt(std::max(0.0, 1 - albedo));
}

double similar_isotropic_albedo(double albedo, double g) {
    return albedo * (1 - g) / (1 - albedo * g);
}

}  // namespace folio::theory
