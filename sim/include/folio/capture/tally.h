#pragma once
// Accumulators of one incidence: sums and sums of squares of each ray's contribution per
// wavelength, so every estimate has its Monte Carlo standard error, and -- when a table is
// captured -- the exits tallied on the shared dome in the incidence's specular-aligned frame.
#include <cstdint>
#include <vector>

#include "folio/frame.h"
#include "folio/geodesic_dome.h"
#include "folio/table_builder.h"
#include "folio/transport/path_tracer.h"

namespace folio {

/// Mean and standard error from n samples with sum s and sum of squares s2:
///   mean = s / n,  stderr = sqrt((s2 / n - mean^2) / (n - 1)).
struct Estimate {
    double mean = 0, stderr_ = 0;
};
Estimate estimate(double sum, double sum_sq, int64_t n);

/// A dome to tally exits on, and the frame the exit directions are turned into first.
struct DomeCapture {
    const GeodesicDome* dome = nullptr;
    SpecularFrame frame;
};

class IncidenceTally {
public:
    IncidenceTally() = default;
    IncidenceTally(int wavelengths, DomeCapture top = {}, DomeCapture bottom = {});

    void add(const PathOutcome& outcome);
    /// Adds another tally of the same incidence (rays of later chunks).
    void merge(const IncidenceTally& other);

    int64_t rays() const { return m_rays; }
    int64_t segments() const { return m_segments; }
    Estimate reflectance(int wavelength) const;
    Estimate transmittance(int wavelength) const;
    Estimate absorptance(int wavelength) const;
    Estimate lost(int wavelength) const;
    const DomeTally& dome_top() const { return m_dome_top; }
    const DomeTally& dome_bottom() const { return m_dome_bottom; }
    int wavelengths() const { return m_wavelengths; }

private:
    int m_wavelengths = 0;
    DomeCapture m_top, m_bottom;
    int64_t m_rays = 0, m_segments = 0;
    // Per wavelength: reflected, transmitted, lost, absorbed sums and squares.
    std::vector<double> m_r, m_r2, m_t, m_t2, m_l, m_l2, m_a, m_a2;
    DomeTally m_dome_top, m_dome_bottom;
};

}  // namespace folio
