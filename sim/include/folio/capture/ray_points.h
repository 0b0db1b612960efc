#pragma once
// The quasi-random first draws of a capture's rays (capture.sampling "sobol").
//
// The rays of an incidence fall into batches of kBatchRays consecutive rays (a chunk holds
// eight). The rays of a batch that estimate the same thing -- one class per wavelength of a
// dispersive model, times s and p when unpolarised light is traced as both -- take consecutive
// points of one Owen-scrambled Sobol' net (sobol.h): the j-th ray of class c in the batch starts
// from point j. Its first two coordinates place the entry on the tile, the next six decide the
// first Fresnel branchings (PathDraws). Each point is uniform, so every estimate stays unbiased;
// the net spreads a class's entries and first decisions evenly, which is where the variance of
// a sheet whose structure is coarse next to the tile (spheres, fibres) comes from.
//
// Rays of one batch are no longer independent, so the spread of single rays overstates the
// error; batches are independent replicates (their scrambles are), and the standard errors come
// from the spread between batch sums (IncidenceTally::close_batch).
#include <cstdint>

#include "folio/rng.h"
#include "folio/sobol.h"
#include "folio/transport/path_tracer.h"

namespace folio {

class RayPoints {
  public:
    static constexpr int64_t kBatchRays = 512;
    /// Entry point plus the first six Fresnel decisions: all the net's dimensions (on the
    /// stack of plates 1.44x less variance than with the first two decisions' 1.13x).
    static constexpr int kDraws = OwenSobol::kDimensions;
    static_assert(kDraws <= PathDraws::kMax, "a path takes at most PathDraws::kMax draws");

    /// classes: the interleaved estimators of the rays (ray r is of class r mod classes);
    /// seed and stream: the run's seed and the incidence's chunk stream family (one per pass).
    RayPoints(int64_t classes, uint64_t seed, uint64_t stream)
        : m_classes(classes < 1 ? 1 : classes), m_key(splitmix64(seed) ^ splitmix64(stream ^ 0x0E5B01ull)) {}

    /// The first draws of ray `ray` of the incidence.
    void draws(int64_t ray, PathDraws& out) const {
        const int64_t batch = ray / kBatchRays;
        const int64_t batch_first = batch * kBatchRays;
        const auto j = static_cast<uint32_t>(ray / m_classes - batch_first / m_classes);
        const OwenSobol net(m_key ^ splitmix64(static_cast<uint64_t>(batch)));
        out.count = kDraws;
        for (int d = 0; d < kDraws; ++d)
            out.u[static_cast<size_t>(d)] = net.at(j, d);
    }

  private:
    int64_t m_classes;
    uint64_t m_key;
};

}  // namespace folio
