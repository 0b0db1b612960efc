#include "folio/optics/film_stack.h"

#include <cmath>
#include <functional>

namespace folio::optics {
namespace {

constexpr double kTwoPi = 6.283185307179586;

struct Wave {  // per medium: N cos(theta) and the admittance for s and p
    Complex nc, eta_s, eta_p;
};

Wave wave_in(Complex n, Complex n_in, double cos_i) {
    const Complex s0 = n_in * std::sqrt(std::max(0.0, 1 - cos_i * cos_i));
    Complex nc = std::sqrt(n * n - s0 * s0);
    // A propagating wave carries energy away (Re > 0), an evanescent one decays (Im > 0); the
    // sign of a tiny imaginary part alone (an absorbing incidence medium) must not decide.
    const bool evanescent = std::fabs(nc.imag()) > std::fabs(nc.real());
    if (evanescent ? nc.imag() < 0 : nc.real() < 0) nc = -nc;
    return {nc, nc, n * n / nc};
}

// Phase thickness, its real part reduced modulo 2 pi (very thick films keep their precision).
Complex phase(const Wave& w, double d_nm, double lambda_nm) {
    const Complex d = kTwoPi * w.nc * d_nm / lambda_nm;
    return {std::fmod(d.real(), kTwoPi), d.imag()};
}

struct Coherent {
    Complex r, t;
};

// Rouard's recursion over media m[0] (incidence) .. m[q+1] (exit), layers 1..q.
Coherent rouard(const std::vector<Wave>& m, const std::vector<double>& d, double lambda_nm, bool s) {
    const size_t q = m.size() - 2;
    const auto eta = [&](size_t i) { return s ? m[i].eta_s : m[i].eta_p; };
    Complex r = (eta(q) - eta(q + 1)) / (eta(q) + eta(q + 1));
    Complex t = 2.0 * eta(q) / (eta(q) + eta(q + 1));
    for (size_t j = q; j-- > 0;) {  // interface between m[j] and m[j+1], layer j+1 below it
        const Complex rho = (eta(j) - eta(j + 1)) / (eta(j) + eta(j + 1));
        const Complex tau = 2.0 * eta(j) / (eta(j) + eta(j + 1));
        const Complex e1 = std::exp(Complex(0, 1) * phase(m[j + 1], d[j], lambda_nm));
        const Complex e2 = e1 * e1;
        const Complex den = 1.0 + rho * r * e2;
        t = tau * t * e1 / den;
        r = (rho + r * e2) / den;
    }
    return {r, t};
}

// Every partial wave, pruned below `tol` in amplitude.
Coherent branch(const std::vector<Wave>& m, const std::vector<double>& d, double lambda_nm, bool s,
                double tol, uint64_t& waves) {
    const size_t last = m.size() - 1;
    const auto eta = [&](size_t i) { return s ? m[i].eta_s : m[i].eta_p; };
    std::vector<Complex> prop(m.size(), 1.0);
    for (size_t j = 1; j < last; ++j)
        prop[j] = std::exp(Complex(0, 1) * phase(m[j], d[j - 1], lambda_nm));
    Coherent out{0.0, 0.0};
    // A wave of amplitude a in medium j travelling down (towards last) or up, about to meet the
    // interface below (down) or above (up) it.
    std::function<void(size_t, bool, Complex, int)> follow = [&](size_t j, bool down, Complex a, int depth) {
        ++waves;
        if (std::abs(a) < tol || depth > 10000) return;
        const size_t k = down ? j + 1 : j - 1;  // the medium across the interface
        const Complex r = (eta(j) - eta(k)) / (eta(j) + eta(k));
        const Complex t = 2.0 * eta(j) / (eta(j) + eta(k));
        // transmitted part
        const Complex at = a * t;
        if (k == last)
            out.t += at;
        else if (k == 0)
            out.r += at;
        else
            follow(k, down, at * prop[k], depth + 1);
        // reflected part stays in j, turns round, crosses j again
        const Complex ar = a * r;
        if (j == 0) {
            out.r += ar;
            return;
        }  // reflected at the first interface, back into the incidence medium
        follow(j, !down, ar * prop[j], depth + 1);
    };
    follow(0, true, 1.0, 0);
    return out;
}

struct Intensities {
    double Rd, Td, Ru, Tu;
};  // from above (down) and from below (up)

}  // namespace

bool film_is_coherent(const FilmLayerIndex& layer, double lambda_nm) {
    return layer.coherent && 2.0 * layer.n.real() * layer.thickness_nm <= lambda_nm * lambda_nm / 10.0;
}

FilmResponse film_response(const std::vector<FilmLayerIndex>& layers, Complex n_in, Complex n_out,
                           double cos_i, double lambda_nm, FilmMode mode, double tol) {
    FilmResponse out;
    // Fresnel's amplitudes between the outer media give the conventions (and the TIR flag).
    const FresnelAmplitudes bare = fresnel_amplitudes(cos_i, n_in, n_out);
    std::vector<Wave> m;
    m.push_back(wave_in(n_in, n_in, cos_i));
    std::vector<double> d;
    bool all_coherent = true;
    for (const FilmLayerIndex& l : layers) {
        m.push_back(wave_in(l.n, n_in, cos_i));
        d.push_back(l.thickness_nm);
        all_coherent = all_coherent && film_is_coherent(l, lambda_nm);
    }
    m.push_back(wave_in(n_out, n_in, cos_i));
    const double eta_in_s = m.front().eta_s.real(), eta_in_p = m.front().eta_p.real();
    if (all_coherent) {
        Coherent cs, cp;
        if (mode == FilmMode::Analytic) {
            cs = rouard(m, d, lambda_nm, true);
            cp = rouard(m, d, lambda_nm, false);
        } else {
            cs = branch(m, d, lambda_nm, true, tol, out.partial_waves);
            cp = branch(m, d, lambda_nm, false, tol, out.partial_waves);
        }
        out.f.Rs = std::min(1.0, std::norm(cs.r));
        out.f.Rp = std::min(1.0, std::norm(cp.r));
        out.f.Ts = std::clamp(m.back().eta_s.real() / eta_in_s * std::norm(cs.t), 0.0, 1.0 - out.f.Rs);
        out.f.Tp = std::clamp(m.back().eta_p.real() / eta_in_p * std::norm(cp.t), 0.0, 1.0 - out.f.Rp);
        // fresnel_amplitudes' p convention: r_p = -r(admittance); t keeps its phase.
        out.amp.rs = cs.r;
        out.amp.rp = -cp.r;
        out.amp.ts = cs.t;
        out.amp.tp = cp.t;
    } else {
        // Coherent groups between incoherent films, combined by intensities from the bottom.
        const auto group = [&](size_t from, size_t to,
                               bool s) {  // media from..to (inclusive), layers between
            std::vector<Wave> g(m.begin() + static_cast<long>(from), m.begin() + static_cast<long>(to) + 1);
            std::vector<double> gd(d.begin() + static_cast<long>(from),
                                   d.begin() + static_cast<long>(to) - 1);
            std::vector<Wave> rev(g.rbegin(), g.rend());
            std::vector<double> rd(gd.rbegin(), gd.rend());
            const Coherent a = rouard(g, gd, lambda_nm, s), b = rouard(rev, rd, lambda_nm, s);
            const auto eta = [&](const Wave& w) { return (s ? w.eta_s : w.eta_p).real(); };
            return Intensities{std::norm(a.r), eta(g.back()) / eta(g.front()) * std::norm(a.t),
                               std::norm(b.r), eta(g.front()) / eta(g.back()) * std::norm(b.t)};
        };
        for (bool s : {true, false}) {
            // split points: incoherent layers (media indices 1..q)
            std::vector<size_t> cuts;
            for (size_t j = 0; j < layers.size(); ++j)
                if (!film_is_coherent(layers[j], lambda_nm)) cuts.push_back(j + 1);
            // composite from the bottom: the group below the last incoherent layer, then up
            size_t hi = m.size() - 1;
            Intensities acc{0, 1, 0, 1};
            bool first = true;
            for (size_t c = cuts.size() + 1; c-- > 0;) {
                const size_t lo = c == 0 ? 0 : cuts[c - 1];
                const Intensities g = group(lo, hi, s);
                if (first) {
                    acc = g;
                    first = false;
                } else {
                    // through the incoherent layer `hi` (between group g above and acc below)
                    const double a = std::exp(-2.0 * phase(m[hi], d[hi - 1], lambda_nm).imag());
                    const double den = 1.0 - g.Ru * a * a * acc.Rd;
                    const Intensities n{g.Rd + g.Td * a * a * acc.Rd * g.Tu / den, g.Td * a * acc.Td / den,
                                        acc.Ru +
                                            acc.Tu * a * a * g.Ru * acc.Td / (1.0 - acc.Rd * a * a * g.Ru),
                                        acc.Tu * a * g.Tu / (1.0 - acc.Rd * a * a * g.Ru)};
                    acc = n;
                }
                hi = lo;
            }
            (s ? out.f.Rs : out.f.Rp) = std::clamp(acc.Rd, 0.0, 1.0);
            (s ? out.f.Ts : out.f.Tp) = std::clamp(acc.Td, 0.0, 1.0 - acc.Rd);
        }
        out.amp.rs = std::sqrt(out.f.Rs);
        out.amp.rp = std::sqrt(out.f.Rp);
        out.amp.ts = std::sqrt(out.f.Ts);
        out.amp.tp = std::sqrt(out.f.Tp);
    }
    out.amp.cos_t = bare.cos_t;
    out.amp.total_internal_reflection = bare.total_internal_reflection;
    if (bare.total_internal_reflection) {
        // no propagating wave leaves into n_out: the stack's transmission is evanescent
        out.f.Ts = out.f.Tp = 0;
    }
    return out;
}

}  // namespace folio::optics
