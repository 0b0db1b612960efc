#pragma once
// Standard errors from the spread between independent batches of samples, for estimates whose
// samples within a batch are not independent (randomised quasi-Monte Carlo: each batch one
// scrambled net, ray_points.h).
//
// Batch b holds n_b samples summing to S_b; the estimate is mu = sum S_b / N with N = sum n_b.
// With B independent, identically randomised batches its variance is estimated by the
// batch-means (ratio) form
//   Var(mu) ~ B / (B - 1) * sum_b (S_b - mu n_b)^2 / N^2
//           = B / (B - 1) * (sum S_b^2 - 2 mu sum S_b n_b + mu^2 sum n_b^2) / N^2,
// which for equal batches is the sample variance of the batch means over B (Owen 2013, "Monte
// Carlo theory, methods and examples", ch. 17, replicated RQMC). Sums over batches merge by
// addition, so the estimate does not depend on how batches were grouped into chunks.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "folio/running_stats.h"

namespace folio {

/// Of one statistic: sum over closed batches of S_b^2 and of S_b n_b.
struct BatchSums {
    double s2 = 0, sn = 0;
    void merge(const BatchSums& o) {
        s2 += o.s2;
        sn += o.sn;
    }
};

/// Of one wavelength: the batches that carried it and sum over them of n_b^2.
struct BatchCount {
    int64_t batches = 0;
    double n2 = 0;
    void merge(const BatchCount& o) {
        batches += o.batches;
        n2 += o.n2;
    }
};

/// The standard error of sum / total from the batch sums (0 below two batches).
inline double batch_stderr(double sum, int64_t total, const BatchSums& s, const BatchCount& c) {
    if (c.batches < 2 || total <= 0) return 0;
    const double n = static_cast<double>(total), mu = sum / n;
    const double spread = std::max(0.0, s.s2 - 2 * mu * s.sn + mu * mu * c.n2);
    const double b = static_cast<double>(c.batches);
    return std::sqrt(b / (b - 1) * spread) / n;
}

/// estimate() with the standard error from the batches; where they showed no spread (or fewer
/// than two batches), the rule-of-three bound over `trials` as estimate() gives it.
inline Estimate batch_estimate(const RunningStats& stats, int64_t total, int64_t trials, const BatchSums& s,
                               const BatchCount& c) {
    Estimate e = estimate(stats, total, trials);
    if (total <= 0) return e;
    const double se = batch_stderr(stats.sum(), total, s, c);
    if (se > 0) {
        e.stderr_ = se;
        e.bounded = false;
    } else {
        e.stderr_ = unseen_outcome_bound(trials);
        e.bounded = true;
    }
    return e;
}

/// The open batch of a vector of statistics (index i of wavelength i mod W): its sums so far,
/// kept only where it added something, closed into BatchSums at the batch's end.
class OpenBatch {
  public:
    void resize(size_t stats) {
        m_pending.assign(stats, 0.0);
        m_seen.assign(stats, 0);
        m_touched.clear();
    }
    bool empty() const { return m_pending.empty(); }
    void add(size_t i, double x) {
        if (!m_seen[i]) {
            m_seen[i] = 1;
            m_touched.push_back(static_cast<uint32_t>(i));
        }
        m_pending[i] += x;
    }
    /// Books the batch into `sums`: carried[w] is the batch's samples of wavelength w.
    void close(std::vector<BatchSums>& sums, const std::vector<int64_t>& carried) {
        const size_t W = carried.size();
        for (uint32_t i : m_touched) {
            const double s = m_pending[i];
            sums[i].s2 += s * s;
            sums[i].sn += s * static_cast<double>(carried[i % W]);
            m_pending[i] = 0;
            m_seen[i] = 0;
        }
        m_touched.clear();
    }

  private:
    std::vector<double> m_pending;
    std::vector<uint8_t> m_seen;
    std::vector<uint32_t> m_touched;
};

}  // namespace folio
