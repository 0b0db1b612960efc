#include "folio/theory/adding_doubling.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "folio/conventions.h"
#include "folio/optics/fresnel.h"
#include "folio/sampling.h"
#include "folio/theory/quadrature.h"

namespace folio::theory {

namespace {

/// A dense square matrix, row-major.
struct Matrix {
    int n = 0;
    std::vector<double> a;
    explicit Matrix(int size, double diagonal = 0) : n(size), a(static_cast<size_t>(size) * size, 0.0) {
        for (int i = 0; i < n; ++i)
            (*this)(i, i) = diagonal;
    }
    double& operator()(int i, int j) { return a[static_cast<size_t>(i) * n + j]; }
    double operator()(int i, int j) const { return a[static_cast<size_t>(i) * n + j]; }
};

Matrix operator*(const Matrix& x, const Matrix& y) {
    Matrix z(x.n);
    for (int i = 0; i < x.n; ++i)
        for (int k = 0; k < x.n; ++k) {
            const double xik = x(i, k);
            if (xik == 0) continue;
            for (int j = 0; j < x.n; ++j)
                z(i, j) += xik * y(k, j);
        }
    return z;
}

Matrix operator+(Matrix x, const Matrix& y) {
    for (size_t i = 0; i < x.a.size(); ++i)
        x.a[i] += y.a[i];
    return x;
}

Matrix operator-(Matrix x, const Matrix& y) {
    for (size_t i = 0; i < x.a.size(); ++i)
        x.a[i] -= y.a[i];
    return x;
}

/// x^-1 by Gauss-Jordan elimination with partial pivoting.
Matrix inverse(Matrix x) {
    const int n = x.n;
    Matrix inv(n, 1.0);
    for (int c = 0; c < n; ++c) {
        int pivot = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(x(r, c)) > std::abs(x(pivot, c))) pivot = r;
        if (!(std::abs(x(pivot, c)) > 1e-300)) throw std::runtime_error("adding-doubling: singular matrix");
        for (int j = 0; j < n; ++j) {
            std::swap(x(c, j), x(pivot, j));
            std::swap(inv(c, j), inv(pivot, j));
        }
        const double d = 1 / x(c, c);
        for (int j = 0; j < n; ++j) {
            x(c, j) *= d;
            inv(c, j) *= d;
        }
        for (int r = 0; r < n; ++r) {
            if (r == c || x(r, c) == 0) continue;
            const double f = x(r, c);
            for (int j = 0; j < n; ++j) {
                x(r, j) -= f * x(c, j);
                inv(r, j) -= f * inv(c, j);
            }
        }
    }
    return inv;
}

/// Solves x v = b (Gauss elimination through the inverse: the systems here are small).
std::vector<double> solve(const Matrix& x, const std::vector<double>& b) {
    const Matrix inv = inverse(x);
    std::vector<double> v(b.size(), 0.0);
    for (int i = 0; i < x.n; ++i)
        for (int j = 0; j < x.n; ++j)
            v[i] += inv(i, j) * b[j];
    return v;
}

/// The HG phase function averaged over the azimuth between directions of cosines mu_i and
/// sign * mu_j (sign +1: the same hemisphere), per steradian.
double azimuthal_hg(double g, double mu_i, double mu_j, double sign) {
    constexpr int kAzimuths = 720;  // midpoint rule in phi; the integrand is periodic and smooth
    const double si = std::sqrt(std::max(0.0, 1 - mu_i * mu_i)),
                 sj = std::sqrt(std::max(0.0, 1 - mu_j * mu_j));
    double sum = 0;
    for (int k = 0; k < kAzimuths; ++k) {
        const double phi = kPi * (k + 0.5) / kAzimuths;  // symmetric in phi: half the circle
        sum += henyey_greenstein_pdf(g, sign * mu_i * mu_j + si * sj * std::cos(phi));
    }
    return sum / kAzimuths;
}

}  // namespace

namespace {

/// The streams of a slab's shape (g, indices, count): cosines, weights and, per incoming stream
/// j, the shares of its scattered light sent into each stream i forward and backward (the
/// azimuth-averaged phase function, renormalised so the quadrature conserves energy). What the
/// inversion keeps while it varies tau and the albedo.
struct Streams {
    std::vector<double> mu, w;
    std::vector<double> forward, backward;  // [j * N + i]
    int N = 0;
};

Streams make_streams(const SlabSpec& slab) {
    Streams st;
    std::vector<double>& mu = st.mu;
    std::vector<double>& w = st.w;
    // The streams: Gauss-Legendre on (0, 1), or -- where the faces totally reflect beyond a
    // critical cosine mu_c -- separately on (0, mu_c) and (mu_c, 1), so that no quadrature
    // interval straddles the jump of the Fresnel reflectance there.
    const double ratio = slab.n_outside / slab.n_slab;
    if (ratio < 1) {
        const double mu_c = std::sqrt(1 - ratio * ratio);
        const Quadrature q = gauss_legendre_unit(slab.streams / 2);
        for (size_t i = 0; i < q.x.size(); ++i) {
            mu.push_back(mu_c * q.x[i]);
            w.push_back(mu_c * q.w[i]);
        }
        for (size_t i = 0; i < q.x.size(); ++i) {
            mu.push_back(mu_c + (1 - mu_c) * q.x[i]);
            w.push_back((1 - mu_c) * q.w[i]);
        }
    } else {
        const Quadrature q = gauss_legendre_unit(slab.streams);
        mu = q.x;
        w = q.w;
    }

    const int N = static_cast<int>(mu.size());
    st.N = N;
    mu.push_back(1.0);  // the collimated stream, index N: no solid angle
    w.push_back(0.0);
    st.forward.assign(static_cast<size_t>((N + 1) * N), 0.0);
    st.backward.assign(static_cast<size_t>((N + 1) * N), 0.0);
    for (int j = 0; j <= N; ++j) {
        double total = 0;
        for (int i = 0; i < N; ++i) {
            const size_t k = static_cast<size_t>(j * N + i);
            st.forward[k] = 2 * kPi * w[i] * azimuthal_hg(slab.g, mu[i], mu[j], +1);
            st.backward[k] = 2 * kPi * w[i] * azimuthal_hg(slab.g, mu[i], mu[j], -1);
            total += st.forward[k] + st.backward[k];
        }
        for (int i = 0; i < N; ++i) {
            st.forward[static_cast<size_t>(j * N + i)] /= total;
            st.backward[static_cast<size_t>(j * N + i)] /= total;
        }
    }
    return st;
}

/// What leaves the slab in each stream k (both polarisations summed; k = N the collimated one):
/// upwards through the top and downwards through the floor, per unit incident flux, and the top
/// face's own (specular) reflection of the beam.
struct SlabExits {
    std::vector<double> up, down;
    double specular = 0;
};

SlabExits solve_exits(const SlabSpec& slab, const Streams& st) {
    const std::vector<double>& mu = st.mu;
    const int N = st.N, S = N + 1;
    const int M = 2 * S;  // (stream, polarisation): index 2 k + pol, pol 0 = s
    const auto at = [](int stream, int pol) { return 2 * stream + pol; };

    // Thin layer, its scattering per unit optical depth.
    int doublings = 0;
    double delta = slab.tau;
    while (delta > 1e-7 && doublings < 60) {
        delta /= 2;
        ++doublings;
    }
    Matrix R(M), T(M);
    for (int j = 0; j < S; ++j) {
        // The share of the stream that interacts in the thin layer, 1 - exp(-delta / mu_j)
        // (delta / mu_j to first order), so that with the unscattered exp(-delta / mu_j) a
        // conservative layer passes on exactly what it receives.
        const double interacting = -std::expm1(-delta / mu[j]);
        for (int i = 0; i < N; ++i) {
            const double f = slab.albedo * interacting * st.forward[static_cast<size_t>(j * N + i)];
            const double b = slab.albedo * interacting * st.backward[static_cast<size_t>(j * N + i)];
            for (int pi = 0; pi < 2; ++pi)
                for (int pj = 0; pj < 2; ++pj) {
                    T(at(i, pi), at(j, pj)) += 0.5 * f;  // scattered light is unpolarised
                    R(at(i, pi), at(j, pj)) += 0.5 * b;
                }
        }
        for (int p = 0; p < 2; ++p)
            T(at(j, p), at(j, p)) += std::exp(-delta / mu[j]);
    }
    const Matrix I(M, 1.0);
    for (int k = 0; k < doublings; ++k) {
        const Matrix G = inverse(I - R * R);
        const Matrix TG = T * G;
        R = R + TG * R * T;
        T = TG * T;
    }

    // The faces: each stream reflected by its Fresnel R_s or R_p, seen from inside.
    Matrix B(M);
    for (int k = 0; k < S; ++k) {
        const optics::FresnelIntensities f = optics::fresnel_intensities(
            mu[k], std::complex<double>(slab.n_slab), std::complex<double>(slab.n_outside));
        B(at(k, 0), at(k, 0)) = f.Rs;
        B(at(k, 1), at(k, 1)) = f.Rp;
    }
    const optics::FresnelIntensities entry = optics::fresnel_intensities(
        1.0, std::complex<double>(slab.n_outside), std::complex<double>(slab.n_slab));
    // Down just inside the top D, up just above the floor after its reflection U:
    //   D = v + B (R D + T U),   U = B (T D + R U).
    std::vector<double> v(static_cast<size_t>(M), 0.0);
    v[at(N, 0)] = 0.5 * entry.Ts;
    v[at(N, 1)] = 0.5 * entry.Tp;
    Matrix A(2 * M);
    std::vector<double> rhs(static_cast<size_t>(2 * M), 0.0);
    const Matrix BR = B * R, BT = B * T;
    for (int i = 0; i < M; ++i) {
        rhs[i] = v[i];
        for (int j = 0; j < M; ++j) {
            A(i, j) = (i == j) - BR(i, j);
            A(i, M + j) = -BT(i, j);
            A(M + i, j) = -BT(i, j);
            A(M + i, M + j) = (i == j) - BR(i, j);
        }
    }
    const std::vector<double> x = solve(A, rhs);
    SlabExits out;
    out.specular = entry.R_unpolarized();
    out.up.assign(static_cast<size_t>(S), 0.0);
    out.down.assign(static_cast<size_t>(S), 0.0);
    for (int i = 0; i < M; ++i) {
        double up_top = 0, down_floor = 0;
        for (int j = 0; j < M; ++j) {
            up_top += R(i, j) * x[j] + T(i, j) * x[M + j];
            down_floor += T(i, j) * x[j] + R(i, j) * x[M + j];
        }
        out.up[static_cast<size_t>(i / 2)] += (1 - B(i, i)) * up_top;
        out.down[static_cast<size_t>(i / 2)] += (1 - B(i, i)) * down_floor;
    }
    return out;
}

/// The totals of the exits: all the reflected and all the transmitted light.
SlabRT totals_of(const SlabExits& e) {
    SlabRT out;
    out.reflectance = e.specular;
    for (size_t k = 0; k < e.up.size(); ++k) {
        out.reflectance += e.up[k];
        out.transmittance += e.down[k];
    }
    return out;
}

SlabRT solve_slab(const SlabSpec& slab, const Streams& st) {
    return totals_of(solve_exits(slab, st));
}

}  // namespace

SlabRT adding_doubling_slab(const SlabSpec& slab) {
    return solve_slab(slab, make_streams(slab));
}

SlabAngular adding_doubling_angular(const SlabSpec& slab) {
    if (slab.n_slab != slab.n_outside)
        throw std::invalid_argument("adding_doubling_angular: the slab must be index-matched");
    const Streams st = make_streams(slab);
    const SlabExits e = solve_exits(slab, st);
    // A stream's flux F_k = 2 pi w_k mu_k I(mu_k): the quadrature of the flux integral.
    SlabAngular out;
    for (int k = 0; k < st.N; ++k) {
        const size_t i = static_cast<size_t>(k);
        const double per_radiance = 2 * kPi * st.w[i] * st.mu[i];
        out.mu.push_back(st.mu[i]);
        out.weight.push_back(st.w[i]);
        out.reflected.push_back(e.up[i] / per_radiance);
        out.transmitted.push_back(e.down[i] / per_radiance);
    }
    out.unscattered = e.down[static_cast<size_t>(st.N)];
    out.totals = totals_of(e);
    return out;
}

double SlabAngular::band_flux(const std::vector<double>& radiance, double mu_lo, double mu_hi) const {
    // Stream k's flux 2 pi w_k mu_k I_k belongs to its cell of the partition of [0, 1] by the
    // cumulative weights, which holds its cosine (the separation theorem of Chebyshev, Markov
    // and Stieltjes for Gauss quadrature); spread evenly over the cell's width w_k it has the
    // density 2 pi mu_k I_k per unit of mu, and a band takes the part of the cell inside it. The
    // bands of a partition thus add up to the streams' total exactly.
    double flux = 0, cell_lo = 0;
    for (size_t k = 0; k < mu.size(); ++k) {
        const double cell_hi = cell_lo + weight[k];
        const double inside = std::min(cell_hi, mu_hi) - std::max(cell_lo, mu_lo);
        if (inside > 0) flux += 2 * kPi * mu[k] * radiance[k] * inside;
        cell_lo = cell_hi;
    }
    return flux;
}

SlabFit inverse_adding_doubling(double reflectance, double transmittance, const SlabSpec& shape) {
    const Streams st = make_streams(shape);  // fixed while tau and the albedo vary
    SlabSpec slab = shape;
    const auto rt = [&](double tau, double albedo) {
        slab.tau = tau;
        slab.albedo = albedo;
        return solve_slab(slab, st);
    };
    // A root of the increasing function f on [lo, hi] by the Illinois variant of regula falsi
    // (superlinear, and never leaves the bracket); clamps to an end when f has no sign change.
    const auto root = [](auto f, double lo, double hi, double tolerance) {
        double flo = f(lo), fhi = f(hi);
        if (flo >= 0) return lo;
        if (fhi <= 0) return hi;
        int side = 0;
        for (int it = 0; it < 100 && hi - lo > tolerance; ++it) {
            const double x = (lo * fhi - hi * flo) / (fhi - flo);
            const double fx = f(x);
            if (fx == 0) return x;
            if (fx < 0) {
                lo = x;
                flo = fx;
                if (side == -1) fhi *= 0.5;
                side = -1;
            } else {
                hi = x;
                fhi = fx;
                if (side == +1) flo *= 0.5;
                side = +1;
            }
        }
        return 0.5 * (lo + hi);
    };
    // The depth whose transmittance is T at this albedo: T falls with tau (searched in log tau).
    const auto depth_for_t = [&](double albedo) {
        return std::exp(
            root([&](double log_tau) { return transmittance - rt(std::exp(log_tau), albedo).transmittance; },
                 std::log(1e-6), std::log(1e4), 1e-10));
    };
    SlabFit fit;
    fit.albedo =
        root([&](double albedo) { return rt(depth_for_t(albedo), albedo).reflectance - reflectance; }, 0.0,
             1.0, 1e-10);
    fit.tau = depth_for_t(fit.albedo);
    fit.achieved = rt(fit.tau, fit.albedo);
    fit.converged = std::abs(fit.achieved.reflectance - reflectance) < 1e-6 &&
                    std::abs(fit.achieved.transmittance - transmittance) < 1e-6;
    return fit;
}

}  // namespace folio::theory
