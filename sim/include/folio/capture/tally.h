#pragma once
// Accumulators of one incidence: each ray's contribution per wavelength in numerically stable
// running statistics (running_stats.h), so every estimate has its Monte Carlo standard error,
// and -- when a table is captured -- the exits tallied on the shared dome in the incidence's
// specular-aligned frame.
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "folio/batch_means.h"
#include "folio/frame.h"
#include "folio/geodesic_dome.h"
#include "folio/running_stats.h"
#include "folio/table_builder.h"
#include "folio/transport/path_tracer.h"

namespace folio {

/// A dome to tally exits on, and the frame the exit directions are turned into first.
struct DomeCapture {
    const GeodesicDome* dome = nullptr;
    SpecularFrame frame;
};

class IncidenceTally {
  public:
    IncidenceTally() = default;
    IncidenceTally(int wavelengths, DomeCapture top = {}, DomeCapture bottom = {});

    /// Books one ray: its exit (or loss) on the wavelengths it carried, and its absorbed energy
    /// (what it brought minus what left) on those wavelengths only.
    void add(const PathOutcome& outcome);
    /// Adds another tally of the same incidence (rays of later chunks).
    void merge(const IncidenceTally& other);
    /// The rays from now on come in batches whose rays are not independent (quasi-random
    /// points, ray_points.h): every close_batch() ends one, and the standard errors come from
    /// the spread between batches (batch_means.h) instead of between rays.
    void start_batches();
    void close_batch();
    bool batched() const { return !m_counts.empty(); }
    /// Per wavelength, the closed batches (empty unless batched).
    const std::vector<BatchCount>& batch_counts() const { return m_counts; }
    /// Its counters and statistics, little-endian (a checkpoint's; checkpoint.h).
    void save(std::vector<uint8_t>& out) const;
    /// The counters and statistics saved by save() into this tally, which has the saved one's
    /// wavelengths and domes (sizes checked); false when the bytes do not fit it.
    bool load(const uint8_t* data, size_t size);

    int64_t rays() const { return m_rays; }
    int64_t segments() const { return m_segments; }
    /// Rays that carried wavelength l (all rays unless the model is dispersive).
    int64_t rays_carrying(int wavelength) const { return m_carried[static_cast<size_t>(wavelength)]; }
    const std::vector<int64_t>& rays_per_wavelength() const { return m_carried; }
    Estimate reflectance(int wavelength) const;
    Estimate transmittance(int wavelength) const;
    Estimate absorptance(int wavelength) const;
    Estimate lost(int wavelength) const;
    const DomeTally& dome_top() const { return m_dome_top; }
    const DomeTally& dome_bottom() const { return m_dome_bottom; }
    int wavelengths() const { return m_wavelengths; }

  private:
    Estimate of(const std::vector<RunningStats>& v, const std::vector<BatchSums>& b, int wavelength) const;
    /// The six statistics vectors of t (R, T, lost, absorbed, top and bottom dome) with their
    /// batch sums, in one order for batches, merge and load.
    template <class Tally> static auto all_stats(Tally& t);

    int m_wavelengths = 0;
    DomeCapture m_top, m_bottom;
    int64_t m_rays = 0, m_segments = 0;
    std::vector<int64_t> m_carried;
    // Per wavelength, the non-zero contributions of rays: reflected, transmitted, lost, absorbed.
    std::vector<RunningStats> m_r, m_t, m_l, m_a;
    DomeTally m_dome_top, m_dome_bottom;
    // Batches (start_batches): sums over closed batches per statistic (the domes' in their
    // DomeTally), per wavelength the batch count, the open batch, the rays carried before it.
    std::vector<BatchSums> m_rb, m_tb, m_lb, m_ab;
    std::vector<BatchCount> m_counts;
    std::array<OpenBatch, 6> m_batch;
    std::vector<int64_t> m_carried_before_batch, m_carried_in_batch;
};

}  // namespace folio
