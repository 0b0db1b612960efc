#include "folio/capture/tally.h"

#include <cmath>
#include <cstring>

#include "folio/byte_io.h"

namespace folio {

IncidenceTally::IncidenceTally(int wavelengths, DomeCapture top, DomeCapture bottom)
    : m_wavelengths(wavelengths), m_top(top), m_bottom(bottom) {
    const size_t W = static_cast<size_t>(wavelengths);
    m_carried.assign(W, 0);
    for (auto* v : {&m_r, &m_t, &m_l, &m_a})
        v->assign(W, RunningStats{});
    for (auto [capture, tally] : {std::pair{&m_top, &m_dome_top}, std::pair{&m_bottom, &m_dome_bottom}}) {
        if (!capture->dome) continue;
        tally->stats.assign(static_cast<size_t>(capture->dome->leaf_count()) * W, RunningStats{});
    }
}

void IncidenceTally::add(const PathOutcome& o) {
    ++m_rays;
    m_segments += o.segments;
    std::vector<RunningStats>* left_to = o.kind == ExitKind::Top      ? &m_r
                                         : o.kind == ExitKind::Bottom ? &m_t
                                         : o.kind == ExitKind::Lost   ? &m_l
                                                                      : nullptr;
    // A ray brings energy 1 to each wavelength it carries (all of them, or one of a dispersive
    // model's); each wavelength's estimates are means over the rays that carried it.
    for (int i = 0; i < o.wavelength_count; ++i) {
        const size_t l = static_cast<size_t>(o.first_wavelength + i);
        ++m_carried[l];
        const double left = left_to ? o.weight[static_cast<size_t>(i)] : 0.0;
        if (left_to && left != 0) (*left_to)[l].add(left);
        const double absorbed = 1.0 - left;
        if (absorbed != 0) m_a[l].add(absorbed);
    }
    const DomeCapture* capture = o.kind == ExitKind::Top      ? &m_top
                                 : o.kind == ExitKind::Bottom ? &m_bottom
                                                              : nullptr;
    if (capture && capture->dome) {
        DomeTally& t = o.kind == ExitKind::Top ? m_dome_top : m_dome_bottom;
        const int32_t leaf = capture->dome->locate(capture->frame.to_frame(o.direction));
        for (int i = 0; i < o.wavelength_count; ++i) {
            const double w = o.weight[static_cast<size_t>(i)];
            if (w == 0) continue;
            t.stats[static_cast<size_t>(leaf) * static_cast<size_t>(m_wavelengths) +
                    static_cast<size_t>(o.first_wavelength + i)]
                .add(w);
        }
    }
}

void IncidenceTally::merge(const IncidenceTally& other) {
    m_rays += other.m_rays;
    m_segments += other.m_segments;
    for (size_t l = 0; l < m_carried.size() && l < other.m_carried.size(); ++l)
        m_carried[l] += other.m_carried[l];
    const auto add = [](std::vector<RunningStats>& a, const std::vector<RunningStats>& b) {
        for (size_t i = 0; i < a.size() && i < b.size(); ++i)
            a[i].merge(b[i]);
    };
    add(m_r, other.m_r);
    add(m_t, other.m_t);
    add(m_l, other.m_l);
    add(m_a, other.m_a);
    add(m_dome_top.stats, other.m_dome_top.stats);
    add(m_dome_bottom.stats, other.m_dome_bottom.stats);
}

namespace {

void put_stats(std::vector<uint8_t>& out, const std::vector<RunningStats>& v) {
    put_value<uint64_t>(out, v.size());
    for (const RunningStats& s : v) {
        put_value<int64_t>(out, s.n);
        put_value<double>(out, s.mean);
        put_value<double>(out, s.m2);
    }
}

bool get_stats(ByteReader& r, std::vector<RunningStats>& v) {
    uint64_t n = 0;
    if (!r.get(n) || n != v.size()) return false;
    for (RunningStats& s : v)
        if (!r.get(s.n) || !r.get(s.mean) || !r.get(s.m2)) return false;
    return true;
}

}  // namespace

void IncidenceTally::save(std::vector<uint8_t>& out) const {
    static_assert(sizeof(double) == 8, "checkpoints store IEEE doubles");
    put_value<int32_t>(out, m_wavelengths);
    put_value<int64_t>(out, m_rays);
    put_value<int64_t>(out, m_segments);
    put_value<uint64_t>(out, m_carried.size());
    for (int64_t c : m_carried)
        put_value<int64_t>(out, c);
    for (const auto* v : {&m_r, &m_t, &m_l, &m_a, &m_dome_top.stats, &m_dome_bottom.stats})
        put_stats(out, *v);
}

bool IncidenceTally::load(const uint8_t* data, size_t size) {
    ByteReader r(data, size);
    int32_t w = 0;
    uint64_t carried = 0;
    if (!r.get(w) || w != m_wavelengths || !r.get(m_rays) || !r.get(m_segments) || !r.get(carried) ||
        carried != m_carried.size())
        return false;
    for (int64_t& c : m_carried)
        if (!r.get(c)) return false;
    for (auto* v : {&m_r, &m_t, &m_l, &m_a, &m_dome_top.stats, &m_dome_bottom.stats})
        if (!get_stats(r, *v)) return false;
    return r.remaining() == 0;
}

Estimate IncidenceTally::of(const std::vector<RunningStats>& v, int l) const {
    return estimate(v[static_cast<size_t>(l)], rays_carrying(l), rays_carrying(l));
}
Estimate IncidenceTally::reflectance(int l) const {
    return of(m_r, l);
}
Estimate IncidenceTally::transmittance(int l) const {
    return of(m_t, l);
}
Estimate IncidenceTally::absorptance(int l) const {
    return of(m_a, l);
}
Estimate IncidenceTally::lost(int l) const {
    return of(m_l, l);
}

}  // namespace folio
