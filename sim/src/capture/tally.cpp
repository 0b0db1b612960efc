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

template <class Tally> auto IncidenceTally::all_stats(Tally& t) {
    return std::array{std::pair{&t.m_r, &t.m_rb},
                      std::pair{&t.m_t, &t.m_tb},
                      std::pair{&t.m_l, &t.m_lb},
                      std::pair{&t.m_a, &t.m_ab},
                      std::pair{&t.m_dome_top.stats, &t.m_dome_top.batch_sums},
                      std::pair{&t.m_dome_bottom.stats, &t.m_dome_bottom.batch_sums}};
}

void IncidenceTally::start_batches() {
    size_t k = 0;
    for (auto [stats, sums] : all_stats(*this)) {
        sums->assign(stats->size(), BatchSums{});
        m_batch[k++].resize(stats->size());
    }
    m_counts.assign(m_carried.size(), BatchCount{});
    m_carried_before_batch = m_carried;
}

void IncidenceTally::close_batch() {
    std::vector<int64_t>& carried = m_carried_in_batch;
    carried.resize(m_carried.size());
    for (size_t l = 0; l < carried.size(); ++l) {
        carried[l] = m_carried[l] - m_carried_before_batch[l];
        if (carried[l] == 0) continue;
        ++m_counts[l].batches;
        m_counts[l].n2 += static_cast<double>(carried[l]) * static_cast<double>(carried[l]);
    }
    size_t k = 0;
    for (auto [stats, sums] : all_stats(*this))
        m_batch[k++].close(*sums, carried);
    m_carried_before_batch = m_carried;
}

void IncidenceTally::add(const PathOutcome& o) {
    ++m_rays;
    m_segments += o.segments;
    const int to = o.kind == ExitKind::Top      ? 0
                   : o.kind == ExitKind::Bottom ? 1
                   : o.kind == ExitKind::Lost   ? 2
                                                : -1;
    std::vector<RunningStats>* left_to = to == 0 ? &m_r : to == 1 ? &m_t : to == 2 ? &m_l : nullptr;
    const bool batched = !m_batch[0].empty();
    // A ray brings energy 1 to each wavelength it carries (all of them, or one of a dispersive
    // model's); each wavelength's estimates are means over the rays that carried it.
    for (int i = 0; i < o.wavelength_count; ++i) {
        const size_t l = static_cast<size_t>(o.first_wavelength + i);
        ++m_carried[l];
        const double left = left_to ? o.weight[static_cast<size_t>(i)] : 0.0;
        if (left_to && left != 0) {
            (*left_to)[l].add(left);
            if (batched) m_batch[static_cast<size_t>(to)].add(l, left);
        }
        const double absorbed = 1.0 - left;
        if (absorbed != 0) {
            m_a[l].add(absorbed);
            if (batched) m_batch[3].add(l, absorbed);
        }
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
            const size_t e = static_cast<size_t>(leaf) * static_cast<size_t>(m_wavelengths) +
                             static_cast<size_t>(o.first_wavelength + i);
            t.stats[e].add(w);
            if (batched) m_batch[o.kind == ExitKind::Top ? 4 : 5].add(e, w);
        }
    }
}

void IncidenceTally::merge(const IncidenceTally& other) {
    m_rays += other.m_rays;
    m_segments += other.m_segments;
    for (size_t l = 0; l < m_carried.size() && l < other.m_carried.size(); ++l)
        m_carried[l] += other.m_carried[l];
    const auto mine = all_stats(*this);
    const auto theirs = all_stats(other);
    for (size_t v = 0; v < mine.size(); ++v) {
        std::vector<RunningStats>& a = *mine[v].first;
        const std::vector<RunningStats>& b = *theirs[v].first;
        for (size_t i = 0; i < a.size() && i < b.size(); ++i)
            a[i].merge(b[i]);
        // Closed batches add up; a tally merged into holds no open batch of its own.
        std::vector<BatchSums>& sa = *mine[v].second;
        const std::vector<BatchSums>& sb = *theirs[v].second;
        if (sa.size() < sb.size()) sa.resize(sb.size());
        for (size_t i = 0; i < sb.size(); ++i)
            sa[i].merge(sb[i]);
    }
    if (!other.batched()) return;
    if (m_counts.size() < other.m_counts.size()) m_counts.resize(other.m_counts.size());
    for (size_t l = 0; l < other.m_counts.size(); ++l)
        m_counts[l].merge(other.m_counts[l]);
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

void put_sums(std::vector<uint8_t>& out, const std::vector<BatchSums>& v) {
    put_value<uint64_t>(out, v.size());
    for (const BatchSums& s : v) {
        put_value<double>(out, s.s2);
        put_value<double>(out, s.sn);
    }
}

bool get_sums(ByteReader& r, std::vector<BatchSums>& v, size_t expected) {
    uint64_t n = 0;
    if (!r.get(n) || n != expected) return false;
    v.resize(expected);
    for (BatchSums& s : v)
        if (!r.get(s.s2) || !r.get(s.sn)) return false;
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
    // Closed batches only: a tally is saved between chunks, never inside a batch.
    put_value<uint8_t>(out, batched() ? 1 : 0);
    if (!batched()) return;
    for (const auto* v : {&m_rb, &m_tb, &m_lb, &m_ab, &m_dome_top.batch_sums, &m_dome_bottom.batch_sums})
        put_sums(out, *v);
    for (const BatchCount& c : m_counts) {
        put_value<int64_t>(out, c.batches);
        put_value<double>(out, c.n2);
    }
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
    uint8_t batched = 0;
    if (!r.get(batched) || batched > 1) return false;
    if (batched) {
        for (auto [stats, sums] : all_stats(*this))
            if (!get_sums(r, *sums, stats->size())) return false;
        m_counts.assign(m_carried.size(), BatchCount{});
        for (BatchCount& c : m_counts)
            if (!r.get(c.batches) || !r.get(c.n2)) return false;
    }
    return r.remaining() == 0;
}

Estimate IncidenceTally::of(const std::vector<RunningStats>& v, const std::vector<BatchSums>& b,
                            int l) const {
    const size_t i = static_cast<size_t>(l);
    if (batched()) return batch_estimate(v[i], rays_carrying(l), rays_carrying(l), b[i], m_counts[i]);
    return estimate(v[i], rays_carrying(l), rays_carrying(l));
}
Estimate IncidenceTally::reflectance(int l) const {
    return of(m_r, m_rb, l);
}
Estimate IncidenceTally::transmittance(int l) const {
    return of(m_t, m_tb, l);
}
Estimate IncidenceTally::absorptance(int l) const {
    return of(m_a, m_ab, l);
}
Estimate IncidenceTally::lost(int l) const {
    return of(m_l, m_lb, l);
}

}  // namespace folio
