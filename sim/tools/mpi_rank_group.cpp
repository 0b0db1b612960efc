#include "mpi_rank_group.h"

#include <climits>
#include <cstdlib>
#include <string>

#include <mpi.h>

#include "folio/error.h"
#include "folio/parallel.h"

namespace folio::cli {
namespace {

constexpr int kTag = 7;

int as_count(uint64_t bytes) {
    if (bytes > static_cast<uint64_t>(INT_MAX))
        throw Error("a message of " + std::to_string(bytes) +
                    " bytes between ranks is above MPI's 2 GiB count");
    return static_cast<int>(bytes);
}

class MpiRankGroup : public RankGroup {
  public:
    MpiRankGroup() {
        MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &m_size);
        MPI_Comm local;
        MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, m_rank, MPI_INFO_NULL, &local);
        MPI_Comm_size(local, &m_local_size);
        MPI_Comm_free(&local);
    }
    ~MpiRankGroup() override { MPI_Finalize(); }
    int rank() const override { return m_rank; }
    int size() const override { return m_size; }
    int local_size() const { return m_local_size; }

    std::vector<std::vector<uint8_t>> all_gather(const std::vector<uint8_t>& mine) override {
        std::vector<uint64_t> sizes(static_cast<size_t>(m_size));
        const uint64_t n = mine.size();
        MPI_Allgather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
        std::vector<int> counts, offsets;
        uint64_t total = 0;
        for (uint64_t s : sizes) {
            offsets.push_back(as_count(total));
            counts.push_back(as_count(s));
            total += s;
        }
        std::vector<uint8_t> all(static_cast<size_t>(as_count(total)));
        MPI_Allgatherv(mine.data(), as_count(n), MPI_BYTE, all.data(), counts.data(), offsets.data(),
                       MPI_BYTE, MPI_COMM_WORLD);
        std::vector<std::vector<uint8_t>> out;
        for (size_t r = 0; r < sizes.size(); ++r)
            out.emplace_back(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
        return out;
    }
    void send(int to, const std::vector<uint8_t>& bytes) override {
        MPI_Send(bytes.data(), as_count(bytes.size()), MPI_BYTE, to, kTag, MPI_COMM_WORLD);
    }
    std::vector<uint8_t> receive(int from) override {
        MPI_Status status;
        MPI_Probe(from, kTag, MPI_COMM_WORLD, &status);
        int n = 0;
        MPI_Get_count(&status, MPI_BYTE, &n);
        std::vector<uint8_t> bytes(static_cast<size_t>(n));
        MPI_Recv(bytes.data(), n, MPI_BYTE, from, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        return bytes;
    }
    void broadcast(std::vector<uint8_t>& bytes) override {
        uint64_t n = bytes.size();
        MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
        bytes.resize(static_cast<size_t>(n));
        MPI_Bcast(bytes.data(), as_count(n), MPI_BYTE, 0, MPI_COMM_WORLD);
    }

  private:
    int m_rank = 0, m_size = 1, m_local_size = 1;
};

}  // namespace

std::unique_ptr<RankGroup> join_mpi_ranks(int& argc, char**& argv) {
    const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
    if (!n) n = std::getenv("PMI_SIZE");
    if (!n || std::atoi(n) <= 1) return nullptr;
    MPI_Init(&argc, &argv);
    return std::make_unique<MpiRankGroup>();
}

int threads_per_rank(const RankGroup& ranks) {
    const auto& m = static_cast<const MpiRankGroup&>(ranks);
    return std::max(1, hardware_threads() / std::max(1, m.local_size()));
}

void abort_ranks(const RankGroup&, int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
}

}  // namespace folio::cli
