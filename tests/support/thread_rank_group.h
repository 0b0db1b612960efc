#pragma once
// Ranks as threads of one test: the RankGroup of rank_group.h over in-process mailboxes, so the
// sharing of a capture over ranks is tested (under the sanitizers too) without MPI. Messages on
// each (from, to, kind) channel arrive in order; collectives use their own kinds, so they never
// mix with point-to-point messages.
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "folio/run/rank_group.h"

namespace folio::test {

class ThreadWorld {
  public:
    explicit ThreadWorld(int size) : m_size(size) {}
    int size() const { return m_size; }
    void post(int from, int to, int kind, std::vector<uint8_t> bytes) {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_mail[{from, to, kind}].push_back(std::move(bytes));
        m_ready.notify_all();
    }
    std::vector<uint8_t> take(int from, int to, int kind) {
        std::unique_lock<std::mutex> lock(m_mutex);
        auto& box = m_mail[{from, to, kind}];
        m_ready.wait(lock, [&] { return !box.empty(); });
        std::vector<uint8_t> b = std::move(box.front());
        box.pop_front();
        return b;
    }

  private:
    int m_size;
    std::mutex m_mutex;
    std::condition_variable m_ready;
    std::map<std::tuple<int, int, int>, std::deque<std::vector<uint8_t>>> m_mail;
};

class ThreadRankGroup : public RankGroup {
  public:
    ThreadRankGroup(ThreadWorld& world, int rank) : m_world(world), m_rank(rank) {}
    int rank() const override { return m_rank; }
    int size() const override { return m_world.size(); }
    std::vector<std::vector<uint8_t>> all_gather(const std::vector<uint8_t>& mine) override {
        for (int r = 0; r < size(); ++r)
            if (r != m_rank) m_world.post(m_rank, r, kGather, mine);
        std::vector<std::vector<uint8_t>> all(static_cast<size_t>(size()));
        for (int r = 0; r < size(); ++r)
            all[static_cast<size_t>(r)] = r == m_rank ? mine : m_world.take(r, m_rank, kGather);
        return all;
    }
    void send(int to, const std::vector<uint8_t>& bytes) override { m_world.post(m_rank, to, kPoint, bytes); }
    std::vector<uint8_t> receive(int from) override { return m_world.take(from, m_rank, kPoint); }
    void broadcast(std::vector<uint8_t>& bytes) override {
        if (m_rank == 0) {
            for (int r = 1; r < size(); ++r)
                m_world.post(0, r, kBroadcast, bytes);
        } else {
            bytes = m_world.take(0, m_rank, kBroadcast);
        }
    }

  private:
    enum { kPoint, kGather, kBroadcast };
    ThreadWorld& m_world;
    int m_rank;
};

/// Runs body(group) on `ranks` threads, one rank each, and returns what each returned.
template <class Result>
std::vector<Result> run_ranks(int ranks, const std::function<Result(RankGroup&)>& body) {
    ThreadWorld world(ranks);
    std::vector<Result> out(static_cast<size_t>(ranks));
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks; ++r)
        threads.emplace_back([&, r] {
            ThreadRankGroup g(world, r);
            out[static_cast<size_t>(r)] = body(g);
        });
    for (std::thread& t : threads)
        t.join();
    return out;
}

}  // namespace folio::test
