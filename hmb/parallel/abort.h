// The one abort wrapper for unrecoverable errors in hmb, and collective validation helpers.
// One rank throwing alone deadlocks the others at the next collective; so validate on all
// ranks (AllRanksOk) before a collective, and abort through Abort when recovery is impossible.
#pragma once

#include <mpi.h>

#include <string>

namespace hmb::parallel {

/// Prints "hmb: fatal error on rank R of N: <message>" to stderr on the calling rank and
/// calls MPI_Abort(comm, exit_code). Never returns. Without MPI initialised, std::abort().
[[noreturn]] void Abort(MPI_Comm comm, const std::string& message, int exit_code = 1);

/// Collective: true iff local_ok is true on every rank of comm.
bool AllRanksOk(MPI_Comm comm, bool local_ok);

/// Collective: if any rank has a non-empty local_error, every rank throws common::InputError
/// with the message of the lowest failing rank (prefixed "rank R: "). Use after validating
/// input on all ranks so that all throw together instead of deadlocking.
void ThrowIfAnyRankFailed(MPI_Comm comm, const std::string& local_error);

/// Runs f(); an exception escaping it goes through Abort (use at the top of MPI programs).
template <class F>
void RunOrAbort(MPI_Comm comm, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    Abort(comm, e.what());
  }
}

}  // namespace hmb::parallel
