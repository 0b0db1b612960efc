#include "folio/table_builder.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "folio/conventions.h"
#include "folio/error.h"
#include "folio/spherical_polygon.h"

namespace folio {

namespace {

// The four children of a spherical triangle, as GeodesicDome::split makes them.
std::array<std::array<Vec3, 3>, 4> children_of(const std::array<Vec3, 3>& v) {
    const Vec3 ab = normalize(v[0] + v[1]), bc = normalize(v[1] + v[2]), ca = normalize(v[2] + v[0]);
    return {std::array<Vec3, 3>{v[0], ab, ca}, std::array<Vec3, 3>{ab, v[1], bc},
            std::array<Vec3, 3>{ca, bc, v[2]}, std::array<Vec3, 3>{ab, bc, ca}};
}

bool inside(const std::array<Vec3, 3>& t, const Vec3& w) {
    constexpr double kTolerance = -1e-12;
    return dot(cross(t[0], t[1]), w) >= kTolerance && dot(cross(t[1], t[2]), w) >= kTolerance &&
           dot(cross(t[2], t[0]), w) >= kTolerance;
}

}  // namespace

TableBuilder::TableBuilder(std::vector<double> wavelengths_nm,
                           std::vector<std::pair<double, double>> incidences_deg, CaptureSettings settings)
    : m_wavelengths(std::move(wavelengths_nm)), m_incidences(std::move(incidences_deg)),
      m_settings(settings) {
    if (m_settings.max_depth < 0 || m_settings.max_depth > kGbrdfMaxDepth)
        throw Error("capture.max_depth must lie in [0, " + std::to_string(kGbrdfMaxDepth) + "]");
    m_settings.base_depth = std::min(m_settings.base_depth, m_settings.max_depth);
    for (const auto& [theta, phi] : m_incidences) {
        m_reflection_frames.push_back(SpecularFrame::reflection(radians(theta), radians(phi)));
        m_transmission_frames.push_back(SpecularFrame::transmission(radians(theta), radians(phi)));
    }
    m_results.resize(m_incidences.size());
    m_reflection_tallies.resize(m_incidences.size());
    m_transmission_tallies.resize(m_incidences.size());
    m_reflection_dome = GeodesicDome(m_settings.base_depth);
    m_transmission_dome = GeodesicDome(m_settings.base_depth);
}

void TableBuilder::add_pilot(size_t incidence, bool transmitted, const Vec3& w, double weight) {
    if (transmitted && !m_settings.transmission) return;
    auto& list = transmitted ? m_pilot_transmission : m_pilot_reflection;
    list.push_back({frame(incidence, transmitted).to_frame(w), weight, static_cast<uint32_t>(incidence)});
}

void TableBuilder::set_ray_counts(uint64_t pilot_rays, uint64_t main_rays) {
    m_pilot_rays = std::max<uint64_t>(1, pilot_rays);
    m_main_rays = std::max<uint64_t>(1, main_rays);
}

void TableBuilder::refine() {
    refine_dome(m_reflection_dome, m_pilot_reflection, false);
    if (m_settings.transmission) refine_dome(m_transmission_dome, m_pilot_transmission, true);
}

void TableBuilder::refine_dome(GeodesicDome& dome, std::vector<Pilot>& pilots, bool transmitted) {
    const size_t I = m_incidences.size();
    std::vector<Vec3> normals;
    for (size_t k = 0; k < I; ++k) {
        const Vec3 up = frame(k, transmitted).to_frame(Vec3{0, 0, transmitted ? -1.0 : 1.0});
        normals.push_back(up);
    }
    const double target = m_settings.target_rel_error;
    const double min_final_rays = 4.0 / (target * target);
    const double scale = static_cast<double>(m_main_rays) / static_cast<double>(m_pilot_rays);
    const double chi2_threshold = 3.0 + 3.0 * std::sqrt(6.0);
    const double band_cos = std::sin(radians(kHorizonBandDeg));  // cos theta at the band's edge
    const auto at_horizon = [&](const GeodesicDome::Node& n, size_t k) {
        double lowest = 1, highest = -1;
        for (const Vec3& c : n.v) {
            lowest = std::min(lowest, dot(c, normals[k]));
            highest = std::max(highest, dot(c, normals[k]));
        }
        return n.depth <= m_settings.base_depth && lowest < band_cos && highest > 0;
    };

    // Pilot exits per leaf of the base dome.
    std::vector<std::vector<uint32_t>> in_leaf(static_cast<size_t>(dome.leaf_count()));
    for (uint32_t i = 0; i < pilots.size(); ++i)
        in_leaf[static_cast<size_t>(dome.locate(pilots[i].v))].push_back(i);
    std::vector<std::pair<int32_t, std::vector<uint32_t>>> work;
    for (int32_t l = 0; l < dome.leaf_count(); ++l)
        work.emplace_back(dome.leaves()[l], std::move(in_leaf[l]));

    while (!work.empty()) {
        auto [node, members] = std::move(work.back());
        work.pop_back();
        const GeodesicDome::Node n = dome.nodes()[node];
        if (n.depth >= m_settings.max_depth || members.empty()) continue;
        const auto kids = children_of(n.v);
        std::array<std::vector<uint32_t>, 4> child_members;
        for (uint32_t i : members) {
            int c = 3;
            for (int k = 0; k < 3; ++k)
                if (inside(kids[k], pilots[i].v)) {
                    c = k;
                    break;
                }
            child_members[c].push_back(i);
        }
        bool split = false;
        for (size_t k = 0; k < I && !split; ++k) {
            double E = 0, Q = 0, count = 0;
            std::array<double, 4> Ec{}, Op{};
            for (int c = 0; c < 4; ++c) {
                Op[c] = projected_solid_angle_above(kids[c][0], kids[c][1], kids[c][2], normals[k]);
                for (uint32_t i : child_members[c]) {
                    if (pilots[i].incidence != k) continue;
                    Ec[c] += pilots[i].weight;
                    E += pilots[i].weight;
                    Q += pilots[i].weight * pilots[i].weight;
                    count += 1;
                }
            }
            const double Op_total = Op[0] + Op[1] + Op[2] + Op[3];
            if (count == 0 || !(Op_total > 0) || !(E > 0)) continue;
            if (count * scale < min_final_rays) continue;  // the children could not be resolved
            double chi2 = 0, rel_dev = 0;
            const double f = E / Op_total;
            for (int c = 0; c < 4; ++c) {
                if (!(Op[c] > 0)) continue;
                const double expected = E * Op[c] / Op_total;
                const double variance = std::max(Q * Op[c] / Op_total, 1e-300);
                chi2 += (Ec[c] - expected) * (Ec[c] - expected) / variance;
                rel_dev = std::max(rel_dev, std::fabs(Ec[c] / Op[c] - f) / f);
            }
            split = (chi2 > chi2_threshold && rel_dev > target) || at_horizon(n, k);
        }
        if (!split) continue;
        dome.split(node);
        for (int c = 0; c < 4; ++c)
            work.emplace_back(dome.nodes()[node].children[c], std::move(child_members[c]));
    }
    dome.renumber_leaves_depth_first();
    pilots.clear();
    pilots.shrink_to_fit();
}

void TableBuilder::set_domes(GeodesicDome reflection, GeodesicDome transmission) {
    m_reflection_dome = std::move(reflection);
    m_transmission_dome = std::move(transmission);
    m_reflection_dome.renumber_leaves_depth_first();
    m_transmission_dome.renumber_leaves_depth_first();
}

void TableBuilder::set_result(size_t incidence, uint64_t rays, const DomeTally& reflection,
                              const DomeTally* transmission, const std::vector<double>& albedo,
                              const std::vector<double>& albedo_stderr,
                              const std::vector<double>& transmittance,
                              const std::vector<double>& transmittance_stderr,
                              const std::vector<int64_t>& rays_per_wavelength,
                              const std::vector<BatchCount>& batch_counts) {
    const bool batched = reflection.batched() || (transmission && transmission->batched());
    if (batched && batch_counts.size() != m_wavelengths.size())
        throw Error("TableBuilder::set_result: batched tallies of incidence " + std::to_string(incidence) +
                    " need batch counts for " + std::to_string(m_wavelengths.size()) + " wavelengths, got " +
                    std::to_string(batch_counts.size()));
    TableIncidence& r = m_results.at(incidence);
    r.theta_deg = m_incidences[incidence].first;
    r.phi_deg = m_incidences[incidence].second;
    r.rays = rays;
    r.albedo = albedo;
    r.albedo_stderr = albedo_stderr;
    r.transmittance = transmittance;
    r.transmittance_stderr = transmittance_stderr;
    m_rays_per_wavelength.resize(m_incidences.size());
    m_rays_per_wavelength[incidence] = rays_per_wavelength;
    m_batch_counts.resize(m_incidences.size());
    m_batch_counts[incidence] = batch_counts;
    m_reflection_tallies[incidence] = reflection;
    if (transmission) m_transmission_tallies[incidence] = *transmission;
}

TaggedDome TableBuilder::make_dome(bool transmitted) const {
    const size_t W = m_wavelengths.size(), I = m_incidences.size();
    TaggedDome d;
    d.dome = dome(transmitted);
    const int32_t leaves = d.dome.leaf_count();
    d.leaf_begin.assign(static_cast<size_t>(leaves) + 1, 0);
    const auto& tallies = transmitted ? m_transmission_tallies : m_reflection_tallies;
    for (int32_t l = 0; l < leaves; ++l) {
        const auto& v = d.dome.leaf(l).v;
        for (size_t k = 0; k < I; ++k) {
            const DomeTally& t = tallies[k];
            if (t.stats.empty()) continue;
            bool any = false;
            for (size_t w = 0; w < W; ++w)
                any = any || t.stats[static_cast<size_t>(l) * W + w].n > 0;
            if (!any) continue;
            const Vec3 up = frame(k, transmitted).to_frame(Vec3{0, 0, transmitted ? -1.0 : 1.0});
            const double omega_p = projected_solid_angle_above(v[0], v[1], v[2], up);
            const std::vector<int64_t>& carried =
                k < m_rays_per_wavelength.size() ? m_rays_per_wavelength[k] : std::vector<int64_t>{};
            const auto trials = [&](size_t w) {
                return std::max<int64_t>(1, carried.empty() ? static_cast<int64_t>(m_results[k].rays)
                                                            : carried[w]);
            };
            if (!(omega_p > 0)) {
                for (size_t w = 0; w < W; ++w)
                    m_dropped += t.stats[static_cast<size_t>(l) * W + w].with_zeros(trials(w)).mean;
                continue;
            }
            d.tag.push_back(static_cast<uint16_t>(k));
            for (size_t w = 0; w < W; ++w) {
                // BRDF averaged over the facet: f = E / (N Op), E the energy through it; its
                // standard error from the variance of the rays' contributions (zeros included).
                // Batched rays: the error from the spread between batches instead.
                const size_t i = static_cast<size_t>(l) * W + w;
                const RunningStats all = t.stats[i].with_zeros(trials(w));
                d.value.push_back(all.mean / omega_p);
                const double se = t.batched() ? batch_stderr(t.stats[i].sum(), trials(w), t.batch_sums[i],
                                                             m_batch_counts[k][w])
                                              : std::sqrt(all.variance() / static_cast<double>(all.n));
                d.stderr_.push_back(se / omega_p);
            }
        }
        d.leaf_begin[static_cast<size_t>(l) + 1] = static_cast<uint32_t>(d.tag.size());
    }
    return d;
}

TableData TableBuilder::finish(const std::string& name, uint64_t seed, Polarization polarization,
                               bool isotropic, bool isotropy_assumed) const {
    TableData t;
    t.name = name;
    t.seed = seed;
    t.polarization = polarization;
    t.isotropic = isotropic;
    t.isotropy_assumed = isotropic && isotropy_assumed;
    t.has_transmission = m_settings.transmission;
    t.max_depth = m_settings.max_depth;
    t.wavelengths_nm = m_wavelengths;
    t.incidences = m_results;
    m_dropped = 0;
    t.reflection = make_dome(false);
    if (t.has_transmission) t.transmission = make_dome(true);
    return t;
}

}  // namespace folio
