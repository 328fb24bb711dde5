#include "hmb/parallel/abort.h"

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "common/error.h"

namespace hmb::parallel {

void Abort(MPI_Comm comm, const std::string& message, int exit_code) {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (!initialised || finalised) {
    std::fprintf(stderr, "hmb: fatal error: %s\n", message.c_str());
    std::fflush(stderr);
    std::abort();
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::fprintf(stderr, "hmb: fatal error on rank %d of %d: %s\n", rank, size, message.c_str());
  std::fflush(stderr);
  MPI_Abort(comm, exit_code);
  std::abort();  // MPI_Abort should not return
}

bool AllRanksOk(MPI_Comm comm, bool local_ok) {
  int ok = local_ok ? 1 : 0, all = 0;
  MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, comm);
  return all == 1;
}

void ThrowIfAnyRankFailed(MPI_Comm comm, const std::string& local_error) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const int mine = local_error.empty() ? -1 : rank;
  int first = -1;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MAX, comm);
  if (first < 0) return;
  // Lowest failing rank: reduce with MIN over failing ranks only.
  const int cand = local_error.empty() ? 1 << 30 : rank;
  int lowest = 0;
  MPI_Allreduce(&cand, &lowest, 1, MPI_INT, MPI_MIN, comm);
  int len = rank == lowest ? static_cast<int>(local_error.size()) : 0;
  MPI_Bcast(&len, 1, MPI_INT, lowest, comm);
  std::vector<char> buf(static_cast<std::size_t>(len) + 1, '\0');
  if (rank == lowest) local_error.copy(buf.data(), local_error.size());
  MPI_Bcast(buf.data(), len, MPI_CHAR, lowest, comm);
  throw common::InputError("rank " + std::to_string(lowest) + ": " + std::string(buf.data(), static_cast<std::size_t>(len)));
}

}  // namespace hmb::parallel
