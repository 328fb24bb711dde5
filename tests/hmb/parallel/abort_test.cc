// Collective error helpers (Abort itself ends the process and is exercised by hand).
#include <mpi.h>

#include <catch2/catch.hpp>

#include "common/error.h"
#include "hmb/parallel/abort.h"

TEST_CASE("ThrowIfAnyRankFailed throws on every rank with the failing rank's message",
          "[hmb][parallel][mpi]") {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int bad = size - 1;
  const std::string err = rank == bad ? "grid file 'x.p3d' block 2: truncated" : "";
  CHECK_THROWS_WITH(hmb::parallel::ThrowIfAnyRankFailed(MPI_COMM_WORLD, err),
                    "rank " + std::to_string(bad) + ": grid file 'x.p3d' block 2: truncated");
  CHECK_NOTHROW(hmb::parallel::ThrowIfAnyRankFailed(MPI_COMM_WORLD, ""));
  CHECK(hmb::parallel::AllRanksOk(MPI_COMM_WORLD, true));
  CHECK_FALSE(hmb::parallel::AllRanksOk(MPI_COMM_WORLD, rank != bad));
}
