#include "folio/capture/tally.h"

#include <cmath>

namespace folio {

Estimate estimate(double sum, double sum_sq, int64_t n) {
    Estimate e;
    if (n <= 0) return e;
    const double nd = static_cast<double>(n);
    e.mean = sum / nd;
    if (n > 1) e.stderr_ = std::sqrt(std::max(0.0, (sum_sq / nd - e.mean * e.mean) / (nd - 1)));
    return e;
}

IncidenceTally::IncidenceTally(int wavelengths, DomeCapture top, DomeCapture bottom)
    : m_wavelengths(wavelengths), m_top(top), m_bottom(bottom) {
    for (auto* v : {&m_r, &m_r2, &m_t, &m_t2, &m_l, &m_l2, &m_a, &m_a2}) v->assign(wavelengths, 0.0);
    for (auto [capture, tally] : {std::pair{&m_top, &m_dome_top}, std::pair{&m_bottom, &m_dome_bottom}}) {
        if (!capture->dome) continue;
        const size_t n = static_cast<size_t>(capture->dome->leaf_count()) * wavelengths;
        tally->sum.assign(n, 0.0);
        tally->sum_sq.assign(n, 0.0);
    }
}

void IncidenceTally::add(const PathOutcome& o) {
    ++m_rays;
    m_segments += o.segments;
    std::vector<double>* sum = nullptr;
    std::vector<double>* sq = nullptr;
    if (o.kind == ExitKind::Top) { sum = &m_r; sq = &m_r2; }
    else if (o.kind == ExitKind::Bottom) { sum = &m_t; sq = &m_t2; }
    else if (o.kind == ExitKind::Lost) { sum = &m_l; sq = &m_l2; }
    // Absorbed energy of this ray per wavelength: what it brought in minus what left or was
    // lost. A ray carrying one wavelength of a dispersive model brings `wavelengths` to it.
    const bool single = o.wavelength_count == 1 && m_wavelengths > 1;
    for (int l = 0; l < m_wavelengths; ++l) {
        const double brought = !single ? 1.0 : (l == o.first_wavelength ? static_cast<double>(m_wavelengths) : 0.0);
        const int i = l - o.first_wavelength;
        double left = 0;
        if (sum && i >= 0 && i < o.wavelength_count) {
            left = o.weight[i];
            (*sum)[l] += left;
            (*sq)[l] += left * left;
        }
        const double absorbed = brought - left;
        m_a[l] += absorbed;
        m_a2[l] += absorbed * absorbed;
    }
    const DomeCapture* capture = o.kind == ExitKind::Top ? &m_top : o.kind == ExitKind::Bottom ? &m_bottom : nullptr;
    if (capture && capture->dome) {
        DomeTally& t = o.kind == ExitKind::Top ? m_dome_top : m_dome_bottom;
        const int32_t leaf = capture->dome->locate(capture->frame.to_frame(o.direction));
        for (int i = 0; i < o.wavelength_count; ++i) {
            const size_t k = static_cast<size_t>(leaf) * m_wavelengths + o.first_wavelength + i;
            t.sum[k] += o.weight[i];
            t.sum_sq[k] += o.weight[i] * o.weight[i];
        }
    }
}

void IncidenceTally::merge(const IncidenceTally& other) {
    m_rays += other.m_rays;
    m_segments += other.m_segments;
    const auto add = [](std::vector<double>& a, const std::vector<double>& b) {
        for (size_t i = 0; i < a.size() && i < b.size(); ++i) a[i] += b[i];
    };
    add(m_r, other.m_r); add(m_r2, other.m_r2);
    add(m_t, other.m_t); add(m_t2, other.m_t2);
    add(m_l, other.m_l); add(m_l2, other.m_l2);
    add(m_a, other.m_a); add(m_a2, other.m_a2);
    add(m_dome_top.sum, other.m_dome_top.sum);
    add(m_dome_top.sum_sq, other.m_dome_top.sum_sq);
    add(m_dome_bottom.sum, other.m_dome_bottom.sum);
    add(m_dome_bottom.sum_sq, other.m_dome_bottom.sum_sq);
}

Estimate IncidenceTally::reflectance(int l) const { return estimate(m_r[l], m_r2[l], m_rays); }
Estimate IncidenceTally::transmittance(int l) const { return estimate(m_t[l], m_t2[l], m_rays); }
Estimate IncidenceTally::absorptance(int l) const { return estimate(m_a[l], m_a2[l], m_rays); }
Estimate IncidenceTally::lost(int l) const { return estimate(m_l[l], m_l2[l], m_rays); }

}  // namespace folio
