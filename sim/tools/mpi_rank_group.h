#pragma once
// folio-sim under mpirun: the ranks of MPI_COMM_WORLD as the RankGroup a capture is shared
// over (rank_group.h). Built with FOLIO_WITH_MPI; without it, a folio-sim started as one of
// several MPI processes refuses to run instead of writing one table per process.
#include <memory>

#include "folio/run/rank_group.h"

namespace folio::cli {

/// The processes of this launch when an MPI launcher started more than one (it sets
/// OMPI_COMM_WORLD_SIZE or PMI_SIZE); nullptr for a single process. MPI is initialised here and
/// finalised when the group is destroyed.
std::unique_ptr<RankGroup> join_mpi_ranks(int& argc, char**& argv);
/// This machine's hardware threads shared by the ranks on it (at least 1).
int threads_per_rank(const RankGroup& ranks);
/// Ends every rank after an error on one (the others would wait for it forever).
void abort_ranks(const RankGroup& ranks, int code);

}  // namespace folio::cli
