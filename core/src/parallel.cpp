#include "folio/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace folio {

int hardware_threads() {
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void parallel_for(int threads, int64_t count, const std::function<void(int64_t item, int thread)>& work) {
    std::atomic<int64_t> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    const auto worker = [&](int thread) {
        try {
            for (int64_t item = next.fetch_add(1); item < count; item = next.fetch_add(1))
                work(item, thread);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex);
            if (!failure) failure = std::current_exception();
            next = count;  // no new items
        }
    };
    const int n = static_cast<int>(std::clamp<int64_t>(threads, 1, std::max<int64_t>(1, count)));
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t)
        pool.emplace_back(worker, t);
    worker(0);
    for (std::thread& t : pool)
        t.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace folio
