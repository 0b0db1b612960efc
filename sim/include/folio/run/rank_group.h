#pragma once
// The processes one capture is shared out to (mpirun -np N folio-sim run ...; docs/tools.md).
// simulate() sees them through this interface alone, so the simulator builds and is tested
// without MPI: folio-sim's MPI build implements it over MPI_COMM_WORLD (mpi_rank_group.h), the
// tests also over threads (tests/support/thread_rank_group.h).
#include <cstdint>
#include <vector>

namespace folio {

class RankGroup {
  public:
    virtual ~RankGroup() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    /// Every rank's bytes, in rank order, on every rank (all ranks call it).
    virtual std::vector<std::vector<uint8_t>> all_gather(const std::vector<uint8_t>& mine) = 0;
    /// One message to one rank; messages between two ranks arrive in the order they were sent.
    virtual void send(int to, const std::vector<uint8_t>& bytes) = 0;
    virtual std::vector<uint8_t> receive(int from) = 0;
    /// Rank 0's `bytes` on every rank (all ranks call it; elsewhere `bytes` is replaced).
    virtual void broadcast(std::vector<uint8_t>& bytes) = 0;
};

}  // namespace folio
