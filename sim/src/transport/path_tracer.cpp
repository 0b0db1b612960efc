#include "folio/transport/path_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "folio/conventions.h"
#include "folio/exponential_ziggurat.h"
#include "folio/optics/fresnel.h"
#include "folio/sampling.h"

namespace folio {

const char* to_string(PolarizationMode m) {
    switch (m) {
    case PolarizationMode::Stokes:
        return "stokes";
    case PolarizationMode::ScalarS:
        return "scalar-s";
    case PolarizationMode::ScalarP:
        return "scalar-p";
    case PolarizationMode::ScalarSP:
        return "scalar-s-and-p";
    default:
        return "scalar-normal";
    }
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The per-wavelength energy a path carries: intensities, or Stokes vectors when kStokes.
template <bool kStokes> struct Carrier {
    int first = 0, count = 1;
    // Only the first `count` entries are ever set or read: left uninitialised, a ray does not
    // pay for clearing 64 wavelengths' Stokes vectors it does not carry.
    std::array<double, kMaxWavelengths> w;
    std::array<optics::Stokes, kStokes ? kMaxWavelengths : 1> s;
    Vec3 e_ref;  // Stokes reference axis (s), perpendicular to the direction

    double intensity(int i) const { return kStokes ? s[i][0] : w[i]; }
    double max_intensity() const {
        double m = 0;
        for (int i = 0; i < count; ++i)
            m = std::max(m, intensity(i));
        return m;
    }
    double total() const {
        double t = 0;
        for (int i = 0; i < count; ++i)
            t += intensity(i);
        return t;
    }
    void scale(int i, double f) {
        if constexpr (kStokes) {
            for (double& c : s[i])
                c *= f;
        } else {
            w[i] *= f;
        }
    }
    void scale_all(double f) {
        for (int i = 0; i < count; ++i)
            scale(i, f);
    }
    void copy_to(PathOutcome& out) const {
        for (int i = 0; i < count; ++i)
            out.weight[i] = intensity(i);
    }
};

/// Orthonormal completion: a unit vector perpendicular to d, as close to `hint` as possible.
Vec3 perpendicular_axis(const Vec3& d, const Vec3& hint) {
    Vec3 a = hint - d * dot(hint, d);
    const double l = length(a);
    if (l > 1e-9) return a / l;
    return Basis(d).s;
}

template <bool kStokes> class Tracer {
  public:
    Tracer(const SampleScene& scene, const PathSetup& setup, Rng& rng, const PathDraws* draws)
        : m_scene(scene), m_setup(setup), m_rng(rng), m_exponential(exponential_ziggurat()), m_draws(draws) {}

    void run(int64_t ray_index, PathOutcome& out) {
        Carrier<kStokes> c;
        // Which wavelength and which polarisation a ray carries. Dispersive: ray r carries
        // wavelength r mod W; unpolarised light as s and p traced separately alternates s and p
        // over consecutive rays *of the same wavelength* (r div W even: s), so every
        // wavelength gets s and p in equal shares for any W, any chunking and any thread count.
        const int64_t wavelengths = m_setup.wavelengths;
        int64_t rank_in_wavelength = ray_index;
        if (m_setup.dispersive) {
            c.first = static_cast<int>(ray_index % wavelengths);
            c.count = 1;
            rank_in_wavelength = ray_index / wavelengths;
        } else {
            c.first = 0;
            c.count = static_cast<int>(wavelengths);
        }
        if (m_setup.mode == PolarizationMode::ScalarSP)
            m_channel = (rank_in_wavelength % 2 == 0) ? PolarizationMode::ScalarS : PolarizationMode::ScalarP;
        else
            m_channel = m_setup.mode;
        for (int i = 0; i < c.count; ++i) {
            c.w[i] = 1.0;
            if constexpr (kStokes) c.s[i] = m_setup.incident_stokes;
        }
        Vec3 d = -m_setup.wi;
        c.e_ref = perpendicular_axis(d, m_setup.s_axis);
        const double W = m_scene.tile_x_um(), H = m_scene.tile_y_um();
        const double offset = m_scene.offset_um();
        const double ux = first_draw(), uy = first_draw();
        Vec3 p{ux * W, uy * H, m_scene.z_top_um() + 4 * offset};
        int32_t medium = kAirMedium;
        int64_t wraps = 0;
        // Reset in place (no 64-wavelength temporary): the carried wavelengths' weights are
        // all a reader looks at.
        out.kind = ExitKind::Absorbed;
        out.direction = Vec3();
        out.segments = 0;
        std::fill(out.weight.begin(), out.weight.begin() + c.count, 0.0);
        // The wavelengths this ray carries, whatever ends it (an exit, a loss, the roulette or
        // the black backing), so the tally books its energy to them alone.
        out.first_wavelength = c.first;
        out.wavelength_count = c.count;
        if (m_setup.from_below && !enter_floor(c, p, d, medium, offset, out)) {
            leave(c, ExitKind::Bottom, d, out);
            return;
        }

        for (;;) {
            if (out.segments >= m_setup.limits.max_segments || wraps > m_setup.limits.max_wraps) {
                out.kind = ExitKind::Lost;
                c.copy_to(out);
                return;
            }
            if (d.z > 0 && p.z >= m_scene.z_top_um() && medium == kAirMedium) {
                if (m_sheet == 0) {
                    leave(c, ExitKind::Top, d, out);
                    return;
                }
                up_into_sheet_above(c, p, d, medium, offset, out);
                continue;
            }
            // In a turbid medium the ray flies until it has crossed an optical depth (in mu_s,
            // at the ray's first wavelength: a spectral mu_s or g makes the transport
            // dispersive) drawn from Exp(1) at its last scattering -- carried across walls,
            // interfaces and media, so a flight cut short by a wall or a surface continues with
            // what is left of it (drawing afresh there would scatter too often: the draw was
            // already known to exceed the cut).
            const Medium& here = m_scene.medium(medium);
            double mu_s = 0, free_path = kInf;
            double pending_um = 0;  // path in the slab whose absorption the leg below applies
            if (here.scattering) {
                mu_s = here.scattering_per_um[static_cast<size_t>(c.first)];
                if (here.is_slab()) {
                    const SlabFlight f = fly_in_slab(c, p, d, medium, here, out, pending_um);
                    if (f == SlabFlight::Absorbed) {
                        out.kind = ExitKind::Absorbed;
                        return;
                    }
                    if (f == SlabFlight::Capped) continue;  // the cap test above ends the path
                }
                if (m_depth_left < 0) m_depth_left = exponential_depth();
                if (mu_s > 0) free_path = m_depth_left / mu_s;
            }
            // Distances to the tile's side walls and to the floor.
            const double tx = d.x > 0 ? (W - p.x) / d.x : d.x < 0 ? -p.x / d.x : kInf;
            const double ty = d.y > 0 ? (H - p.y) / d.y : d.y < 0 ? -p.y / d.y : kInf;
            const double t_wall = std::max(0.0, std::min(tx, ty));
            const double t_floor = d.z < 0 ? std::max(0.0, p.z / -d.z) : kInf;
            double t_limit = std::min(t_wall, t_floor);
            if (d.z > 0 && medium == kAirMedium && p.z < m_scene.z_top_um())
                t_limit = std::min(t_limit, (m_scene.z_top_um() - p.z) / d.z + offset);
            SurfaceHit hit;
            ++out.segments;
            const bool got = m_scene.intersect(p, d, t_limit, hit);
            const double t = got ? hit.t : t_limit;
            if (free_path < t) {  // scattered before the surface, the wall or the floor
                attenuate(c, medium, pending_um + free_path);
                p = p + d * free_path;
                scatter(c, d, here);
                if (!roulette(c)) {
                    out.kind = ExitKind::Absorbed;
                    return;
                }
                continue;
            }
            if (!std::isfinite(t)) {  // horizontal ray with no wall ahead: cannot leave
                attenuate(c, medium, pending_um);
                out.kind = ExitKind::Lost;
                c.copy_to(out);
                return;
            }
            if (mu_s > 0) m_depth_left = std::max(0.0, m_depth_left - mu_s * t);
            attenuate(c, medium, pending_um + t);
            p = p + d * t;
            if (got) {
                interface(c, p, d, medium, hit, offset);
            } else if (t == t_floor && t_floor <= t_wall) {
                if (!floor(c, p, d, medium, offset, out)) return;
            } else if (t == t_wall) {
                ++wraps;
                wrap(p, d, tx, ty, t_wall, W, H);
            }  // else: reached the top plane; the escape test above takes it
            if (!roulette(c)) {
                out.kind = ExitKind::Absorbed;
                return;
            }
        }
    }

  private:
    void attenuate(Carrier<kStokes>& c, int32_t medium, double t) const {
        const Medium& m = m_scene.medium(medium);
        if (!m.absorbing || t <= 0) return;
        // Bouguer-Beer: I = I0 exp(-alpha d).
        for (int i = 0; i < c.count; ++i)
            c.scale(i, std::exp(-m.absorption_per_um[c.first + i] * t));
    }

    enum class SlabFlight { ToBoundary, Absorbed, Capped };

    /// Inside a bare turbid slab (nothing but its two planes) its boundary is known, so the
    /// flights that end before it -- most of them -- need no scene query: this loop scatters
    /// until a flight would reach the boundary (the caller then finds the surface there, with
    /// what is left of the flight's depth), the roulette ends the path, or the path cap is hit.
    /// The lateral position is wrapped into the tile once at the end: the slab is uniform.
    ///
    /// The absorption of the flights is applied when it matters, not after each: Bouguer-Beer over
    /// the summed path, exp(-mu_a sum s) = prod exp(-mu_a s), once when the loop ends -- and
    /// before a roulette that could end the path. The roulette looks only at a weight below its
    /// threshold; the pending factor is exp(-mu_a L) >= 1 - mu_a L (mu_a the largest of the
    /// carried wavelengths'), so while mu_a L <= 1 - threshold / m, m the largest weight before
    /// it, no weight can have fallen below the threshold and the roulette would pass without a
    /// draw (safe_path_um). The same decisions as attenuating after every flight, one exponential
    /// per visit instead of one per flight. A flight that reaches the boundary hands what is
    /// pending to the caller (pending_um), whose leg to the boundary applies it with its own
    /// before anything looks at the weight: one exponential for the whole visit.
    SlabFlight fly_in_slab(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t medium, const Medium& slab,
                           PathOutcome& out, double& pending_out_um) {
        const double mu_s = slab.scattering_per_um[static_cast<size_t>(c.first)];
        if (!(mu_s > 0)) return SlabFlight::ToBoundary;
        const double mean_free_path = 1 / mu_s;
        double mu_a = 0;
        if (slab.absorbing)
            for (int i = 0; i < c.count; ++i)
                mu_a = std::max(mu_a, slab.absorption_per_um[static_cast<size_t>(c.first + i)]);
        double pending_um = 0, safe_um = safe_path_um(c, mu_a);
        SlabFlight result = SlabFlight::ToBoundary;
        for (;;) {
            if (m_depth_left < 0) m_depth_left = exponential_depth();
            const double free_path = m_depth_left * mean_free_path;
            if (!(free_path < distance_to_slab_boundary(slab, p, d))) break;
            if (++out.segments >= m_setup.limits.max_segments) {
                result = SlabFlight::Capped;
                break;
            }
            pending_um += free_path;
            p = p + d * free_path;
            scatter(c, d, slab);
            if (pending_um > safe_um) {
                attenuate(c, medium, pending_um);
                pending_um = 0;
                if (!roulette(c)) return SlabFlight::Absorbed;
                safe_um = safe_path_um(c, mu_a);
            }
        }
        if (result == SlabFlight::Capped)
            attenuate(c, medium, pending_um);  // the cap test ends the path with this weight
        else
            pending_out_um = pending_um;
        wrap_into_tile(p, m_scene.tile_x_um(), m_scene.tile_y_um());
        return result;
    }

    /// How much more path (um) in a medium absorbing at most mu_a (1/um) the carrier can take
    /// before the roulette could have to draw: (1 - threshold / m) / mu_a, m its largest weight
    /// (negative, so at once, when m is below the threshold already).
    double safe_path_um(const Carrier<kStokes>& c, double mu_a) const {
        const double m = c.max_intensity(), threshold = m_setup.limits.roulette_threshold;
        if (!(m >= threshold)) return -1;
        return mu_a > 0 ? (1 - threshold / m) / mu_a : kInf;
    }

    /// An optical depth drawn from Exp(1), exactly, by the ziggurat (exponential_ziggurat.h): a
    /// logarithm per flight was 7.5 % of the instructions on a turbid slab.
    double exponential_depth() { return m_exponential(m_rng); }

    /// The path's next draw of those a quasi-random point sets (PathDraws), while it has some.
    double first_draw() {
        if (m_draws && m_next_draw < m_draws->count) return m_draws->u[static_cast<size_t>(m_next_draw++)];
        return m_rng.uniform();
    }

    /// Distance along d from p (inside) to the turbid slab's top or bottom plane.
    static double distance_to_slab_boundary(const Medium& slab, const Vec3& p, const Vec3& d) {
        if (d.z > 0) return std::max(0.0, (slab.slab_top_um - p.z) / d.z);
        if (d.z < 0) return std::max(0.0, (p.z - slab.slab_bottom_um) / -d.z);
        return kInf;
    }

    /// The periodic image of p inside the closed tile [0, W] x [0, H] (a flight inside a
    /// laterally uniform slab may cross any number of side walls). A point on a wall stays
    /// there, as wrap() leaves it: moved to the opposite wall it would face that wall at
    /// distance zero and be sent back, forever.
    static void wrap_into_tile(Vec3& p, double W, double H) {
        if (p.x < 0 || p.x > W) p.x -= W * std::floor(p.x / W);
        if (p.y < 0 || p.y > H) p.y -= H * std::floor(p.y / H);
    }

    /// Scattering in a turbid medium: a new direction about d from the Henyey-Greenstein phase
    /// function (azimuth uniform). Polarisation is scalar inside the medium: the scattered
    /// light is taken as unpolarised (the Stokes vector keeps its intensity only), the
    /// approximation of radiative-transfer codes that use a scalar phase function; what the
    /// slab's Fresnel boundaries do to it is polarised again. Absorption is by weight, along
    /// the flight (attenuate), as in every other medium.
    void scatter(Carrier<kStokes>& c, Vec3& d, const Medium& m) {
        m_depth_left = -1;  // the next flight draws its own depth
        const double g = m.hg_g[static_cast<size_t>(c.first)];
        // The angles need 32 random bits each (uniform32), not 53: half the generator's steps.
        const double mu = sample_henyey_greenstein_cos(g, m_rng.uniform32());
        const double sin_theta = std::sqrt(std::max(0.0, 1 - mu * mu));
        // A uniform azimuth without trigonometry (von Neumann 1951): a uniform point (a, b) of
        // the unit disk has a uniform angle psi, and (cos 2 psi, sin 2 psi) =
        // ((a^2 - b^2) / r^2, 2 a b / r^2); 4/pi tries on average.
        double a, b, r2;
        do {
            a = 2 * m_rng.uniform32() - 1;
            b = 2 * m_rng.uniform32() - 1;
            r2 = a * a + b * b;
        } while (r2 > 1 || r2 < 1e-300);
        const double cos_phi = (a * a - b * b) / r2, sin_phi = 2 * a * b / r2;
        const Basis frame(d);
        d = frame.s * (sin_theta * cos_phi) + frame.t * (sin_theta * sin_phi) + frame.n * mu;
        // Unit to rounding already (an orthonormal frame, unit coefficients); one Newton step
        // for 1/|d| keeps thousands of scatterings from drifting, without a sqrt or a division.
        d = d * (1.5 - 0.5 * dot(d, d));
        if constexpr (kStokes) {
            for (int i = 0; i < c.count; ++i)
                c.s[i] = {c.s[i][0], 0, 0, 0};
            // Any axis perpendicular to d will do for unpolarised light: the azimuthal one of
            // the old frame, -sin(phi) s + cos(phi) t, is unit and perpendicular to the new d.
            c.e_ref = frame.t * cos_phi - frame.s * sin_phi;
        }
    }

    static void wrap(Vec3& p, const Vec3& d, double tx, double ty, double t_wall, double W, double H) {
        if (tx == t_wall) p.x = d.x > 0 ? 0.0 : W;
        if (ty == t_wall) p.y = d.y > 0 ? 0.0 : H;
        // Keep the other coordinate inside the tile against rounding.
        if (p.x < 0 || p.x > W) p.x -= W * std::floor(p.x / W);
        if (p.y < 0 || p.y > H) p.y -= H * std::floor(p.y / H);
    }

    bool roulette(Carrier<kStokes>& c) {
        const double m = c.max_intensity();
        if (!(m > 0)) return false;
        if (m >= m_setup.limits.roulette_threshold) return true;
        const double survive = m / m_setup.limits.roulette_threshold;
        if (m_rng.uniform() >= survive) return false;
        c.scale_all(1.0 / survive);
        return true;
    }

    /// Fresnel interaction at the surface the ray hit (its front medium on the normal's side).
    void interface(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t& medium, const SurfaceHit& hit,
                   double offset) {
        const double dn = dot(d, hit.normal);
        const Vec3 nf = dn < 0 ? hit.normal : -hit.normal;  // faces the incoming ray
        const int32_t m1 = dn < 0 ? hit.front : hit.back;
        const int32_t m2 = dn < 0 ? hit.back : hit.front;
        fresnel(c, p, d, medium, nf, m1, m2, offset, hit.film);
    }

    /// The thin-film stack `film` as met going from m1 to m2 (nf faces the incoming ray):
    /// stored bottom up, met top down when the ray travels down.
    optics::FilmResponse film_at(int32_t film, int l, double cos_i, const Medium& a, const Medium& b,
                                 const Vec3& nf) const {
        const FilmStackSpec& spec = m_scene.films()[static_cast<size_t>(film)];
        const size_t n = spec.media.size();
        std::vector<optics::FilmLayerIndex> layers(n);
        const bool downwards = nf.z > 0;  // the ray comes from above
        for (size_t k = 0; k < n; ++k) {
            const size_t j = downwards ? n - 1 - k : k;
            layers[k] = {m_scene.medium(spec.media[j]).eta[static_cast<size_t>(l)], spec.thickness_nm[j],
                         spec.coherent[j]};
        }
        return optics::film_response(layers, a.eta[static_cast<size_t>(l)], b.eta[static_cast<size_t>(l)],
                                     cos_i, m_scene.wavelengths_nm()[static_cast<size_t>(l)],
                                     m_setup.film_mode, m_setup.film_tolerance);
    }

    /// An interface as the ray meets it: the media before (a) and beyond (b), the normal nf
    /// facing the ray, and the cosines of incidence and (real-index Snell) transmission.
    struct Crossing {
        const Medium& a;
        const Medium& b;
        Vec3 nf;
        int32_t film;
        double cos_i, cos_t, eta1, eta2;
    };

    /// What the interface does to each wavelength the ray carries, and the energies it would
    /// reflect and transmit: Mueller matrices with the new s axis (Stokes), or the ray's
    /// channel's R and T (scalar).
    struct Split {
        std::array<double, kMaxWavelengths> R{}, T{};
        std::array<optics::FresnelMueller, kStokes ? kMaxWavelengths : 1> mr{}, mt{};
        Vec3 e_s;
        double reflected = 0, transmitted = 0;
    };

    /// Stokes: the Fresnel amplitudes (or the film's) as Mueller matrices in the plane of
    /// incidence, after turning each Stokes vector onto that plane's s axis.
    void split_stokes(Carrier<kStokes>& c, const Vec3& d, const Crossing& x, Split& out) const {
        out.e_s = c.e_ref;
        const Vec3 sx = cross(d, x.nf);
        const double l = length(sx);
        if (l > 1e-12) out.e_s = sx / l;
        double c2 = 1, s2 = 0;
        if (m_setup.rotate_stokes) optics::rotation_double_angle(c.e_ref, out.e_s, d, c2, s2);
        for (int i = 0; i < c.count; ++i) {
            const int l_i = c.first + i;
            optics::FresnelAmplitudes amp;
            optics::FresnelIntensities f;
            if (x.film >= 0) {
                const optics::FilmResponse fr = film_at(x.film, l_i, x.cos_i, x.a, x.b, x.nf);
                amp = fr.amp;
                f = fr.f;
            } else {
                amp = optics::fresnel_amplitudes(x.cos_i, x.a.eta[l_i], x.b.eta[l_i]);
                // The ray follows the real-index Snell direction; where that is totally
                // reflected, so is the power, whatever the complex coefficients say.
                if (x.cos_t < 0 && x.b.eta[l_i].imag() == 0) amp.total_internal_reflection = true;
                f = optics::fresnel_intensities(amp);
            }
            out.mr[i] = optics::reflection_mueller(amp);
            out.mt[i] = optics::transmission_mueller(amp, f);
            c.s[i] = optics::rotate_stokes(c.s[i], c2, s2);
            out.reflected += out.mr[i].intensity(c.s[i]);
            out.transmitted += out.mt[i].intensity(c.s[i]);
        }
    }

    /// Scalar: R and T of the ray's channel (s, p, or their mean at normal incidence).
    void split_scalar(const Carrier<kStokes>& c, const Crossing& x, Split& out) const {
        out.e_s = c.e_ref;
        for (int i = 0; i < c.count; ++i) {
            const int l_i = c.first + i;
            const optics::FresnelIntensities f =
                x.film >= 0 ? film_at(x.film, l_i, x.cos_i, x.a, x.b, x.nf).f
                            : optics::fresnel_intensities(x.cos_i, x.a.eta[l_i], x.b.eta[l_i]);
            out.R[i] = m_channel == PolarizationMode::ScalarS ? f.Rs
                       : m_channel == PolarizationMode::ScalarP
                           ? f.Rp
                           : 0.5 * (f.Rs + f.Rp);  // ScalarNormal: Rs == Rp
            out.T[i] = m_channel == PolarizationMode::ScalarS   ? f.Ts
                       : m_channel == PolarizationMode::ScalarP ? f.Tp
                                                                : 0.5 * (f.Ts + f.Tp);
            out.reflected += c.w[i] * out.R[i];
            out.transmitted += c.w[i] * out.T[i];
        }
    }

    /// The ray's weights after the chosen event, divided by its probability `prob`.
    static void weigh(Carrier<kStokes>& c, const Split& sp, bool reflect, double prob) {
        for (int i = 0; i < c.count; ++i) {
            if constexpr (kStokes) {
                const optics::Stokes s = (reflect ? sp.mr[i] : sp.mt[i]).apply(c.s[i]);
                for (int k = 0; k < 4; ++k)
                    c.s[i][k] = s[k] / prob;
            } else {
                c.w[i] *= (reflect ? sp.R[i] : sp.T[i]) / prob;
            }
        }
    }

    /// Mirror or Snell direction after the event, the ray moved off the surface to its side.
    /// Returns true when the ray was transmitted.
    bool redirect(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t& medium, int32_t m2, const Crossing& x,
                  const Vec3& e_s, bool reflect, double offset) const {
        if (reflect) {
            d = normalize(d + x.nf * (2 * x.cos_i));
            p = p + x.nf * offset;
        } else if (x.cos_t < 0) {
            // Into an absorbing medium beyond the real-index critical angle: no propagating
            // direction; the transmitted power is absorbed at the surface.
            c.scale_all(0.0);
            return true;
        } else {
            // Snell in vector form: t = eta d + (eta cos_i - cos_t) n, eta = n1 / n2.
            const double eta = x.eta1 / x.eta2;
            d = normalize(d * eta + x.nf * (eta * x.cos_i - x.cos_t));
            p = p - x.nf * offset;
            medium = m2;
        }
        if constexpr (kStokes) c.e_ref = perpendicular_axis(d, e_s);
        return !reflect;
    }

    /// Fresnel reflection or transmission from medium m1 into m2 (nf facing the ray), chosen
    /// with probability in proportion to the energy each carries away; the weights are divided
    /// by that probability. Returns true when the ray was transmitted.
    bool fresnel(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t& medium, const Vec3& nf, int32_t m1,
                 int32_t m2, double offset, int32_t film = -1) {
        const Medium& a = m_scene.medium(m1);
        const Medium& b = m_scene.medium(m2);
        if (film < 0 && m_scene.index_matched(m1, m2)) {  // no interface for the light
            medium = m2;
            p = p - nf * offset;
            return true;
        }
        const double cos_i = std::min(1.0, -dot(d, nf));
        const double eta1 = a.eta[c.first].real(), eta2 = b.eta[c.first].real();
        const Crossing x{a, b, nf, film, cos_i, optics::snell_cos_t(cos_i, eta1, eta2), eta1, eta2};
        Split sp;
        if constexpr (kStokes)
            split_stokes(c, d, x, sp);
        else
            split_scalar(c, x, sp);
        const double energy = sp.reflected + sp.transmitted;
        double p_reflect = energy > 0 ? sp.reflected / energy : 1.0;
        if (x.cos_t < 0 && b.eta[c.first].imag() == 0) p_reflect = 1.0;  // total internal reflection
        p_reflect = std::clamp(p_reflect, 0.0, 1.0);
        const bool reflect = p_reflect >= 1.0 || (p_reflect > 0.0 && first_draw() < p_reflect);
        weigh(c, sp, reflect, reflect ? p_reflect : 1.0 - p_reflect);
        return redirect(c, p, d, medium, m2, x, sp.e_s, reflect, offset);
    }

    static void leave(const Carrier<kStokes>& c, ExitKind kind, const Vec3& d, PathOutcome& out) {
        out.kind = kind;
        out.direction = d;
        c.copy_to(out);
    }

    /// A random place of the tile at height z, in air: where light crossing the air between two
    /// sheets of a pad meets the next one (independent copies: no memory of where it left).
    void move_to_random_place(Vec3& p, int32_t& medium, double z) {
        p = {m_rng.uniform() * m_scene.tile_x_um(), m_rng.uniform() * m_scene.tile_y_um(), z};
        medium = kAirMedium;
    }

    /// Light from below meets the floor first: the interface from the air below into whatever
    /// lies on the floor at (x, y) -- found by the first surface straight above, seen from its
    /// lower side (air when there is none) -- and the floor's film met bottom up. Returns false
    /// when the light is reflected there (d then points down, away from the sheet).
    bool enter_floor(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t& medium, double offset,
                     PathOutcome& out) {
        p.z = 0;
        medium = m_scene.floor_medium();
        const Vec3 up{0, 0, 1};
        SurfaceHit above;
        ++out.segments;
        const int32_t on_floor = m_scene.intersect(p, up, m_scene.z_top_um() + offset, above)
                                     ? (dot(up, above.normal) < 0 ? above.front : above.back)
                                     : kAirMedium;
        if (fresnel(c, p, d, medium, -up, medium, on_floor, offset, m_scene.floor_film())) {
            p.z = std::max(p.z, offset);
            return true;
        }
        return false;
    }

    /// Pad: light that left sheet m_sheet upwards enters the one above through its floor; what
    /// that floor reflects goes back down into the top of sheet m_sheet.
    void up_into_sheet_above(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t& medium, double offset,
                             PathOutcome& out) {
        --m_sheet;
        move_to_random_place(p, medium, 0);
        if (enter_floor(c, p, d, medium, offset, out)) return;
        ++m_sheet;
        move_to_random_place(p, medium, m_scene.z_top_um() + 4 * offset);
    }

    /// Light that left the floor of sheet m_sheet downwards: the next sheet of the pad, the
    /// white reflector under the pad, or gone (returns false: the path left through the bottom).
    bool below_sheet(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t& medium, double offset,
                     PathOutcome& out) {
        if (m_sheet + 1 < m_setup.pad_sheets) {
            ++m_sheet;
            move_to_random_place(p, medium, m_scene.z_top_um() + 4 * offset);
            return true;
        }
        if (!m_setup.white_under_pad) {
            leave(c, ExitKind::Bottom, d, out);
            return false;
        }
        // The white reflector sends the light back up, cosine-distributed and depolarised, until
        // the floor lets it in (each return costs a segment, so the path limit holds).
        do {
            const double u1 = m_rng.uniform(), u2 = m_rng.uniform();
            d = sample_cosine_hemisphere(u1, u2);
            if constexpr (kStokes) {
                for (int i = 0; i < c.count; ++i)
                    c.s[i] = {c.s[i][0], 0, 0, 0};
                c.e_ref = perpendicular_axis(d, c.e_ref);
            }
            move_to_random_place(p, medium, 0);
            if (out.segments >= m_setup.limits.max_segments) {
                leave(c, ExitKind::Lost, d, out);
                return false;
            }
        } while (!enter_floor(c, p, d, medium, offset, out));
        return true;
    }

    /// The analytic floor at z = 0. Returns false when the path ended there.
    bool floor(Carrier<kStokes>& c, Vec3& p, Vec3& d, int32_t& medium, double offset, PathOutcome& out) {
        p.z = 0;
        switch (m_scene.backing()) {
        case Backing::Black:
            out.kind = ExitKind::Absorbed;
            return false;
        case Backing::White: {
            // Ideal Lambertian reflector of albedo 1: cosine-distributed, depolarised.
            const double u1 = m_rng.uniform(), u2 = m_rng.uniform();
            d = sample_cosine_hemisphere(u1, u2);
            p.z = offset;
            if constexpr (kStokes) {
                for (int i = 0; i < c.count; ++i)
                    c.s[i] = {c.s[i][0], 0, 0, 0};
                c.e_ref = perpendicular_axis(d, c.e_ref);
            }
            return true;
        }
        default: {
            const Vec3 up{0, 0, 1};
            if (fresnel(c, p, d, medium, up, medium, m_scene.floor_medium(), offset, m_scene.floor_film()))
                return below_sheet(c, p, d, medium, offset, out);
            p.z = std::max(p.z, offset);
            return true;
        }
        }
    }

    const SampleScene& m_scene;
    const PathSetup& m_setup;
    Rng& m_rng;
    const ExponentialZiggurat& m_exponential;
    const PathDraws* m_draws = nullptr;
    int m_next_draw = 0;
    PolarizationMode m_channel = PolarizationMode::Stokes;
    int m_sheet = 0;  // which sheet of the pad the path is in (0: the top one)
    // Turbid media: the optical depth (in mu_s) the ray still flies before it scatters; < 0
    // until it first enters a scattering medium and after each scattering.
    double m_depth_left = -1;
};

}  // namespace

void trace_path(const SampleScene& scene, const PathSetup& setup, int64_t ray_index, Rng& rng,
                PathOutcome& out, const PathDraws* draws) {
    if (setup.mode == PolarizationMode::Stokes) {
        Tracer<true> tracer(scene, setup, rng, draws);
        tracer.run(ray_index, out);
    } else {
        Tracer<false> tracer(scene, setup, rng, draws);
        tracer.run(ray_index, out);
    }
}

}  // namespace folio
