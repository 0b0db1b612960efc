#pragma once
// Folio's one way to use several cores: work items shared out to a fixed number of threads, the
// calling thread among them, and a worker's exception carried back to the caller.
#include <cstdint>
#include <functional>

namespace folio {

/// The machine's hardware threads (at least 1).
int hardware_threads();

/// Runs work(item, thread) for every item in [0, count) on `threads` threads (thread 0 is the
/// caller; ids are < threads, for per-thread scratch). Each thread takes the next item not yet
/// taken, so the order of completion is free; whatever must not depend on it (sums) is the
/// caller's to order. The first exception a worker throws stops new items from being taken and
/// is rethrown here once every thread has finished.
void parallel_for(int threads, int64_t count, const std::function<void(int64_t item, int thread)>& work);

}  // namespace folio
