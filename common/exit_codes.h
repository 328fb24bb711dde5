// The exit status of every program of the project: one map, documented in the README.
#pragma once

namespace common {

enum class ExitCode : int {
  kSuccess = 0,
  kFailure = 1,        ///< A runtime failure not listed below (I/O error, internal error).
  kBadInput = 2,       ///< A bad file, option or value; the message names it.
  kNotConverged = 3,   ///< A trim or solver missed its convergence target.
  kPeerRefused = 4,    ///< The coupling peer refused the session (version, aircraft, setup).
  kPeerLost = 5,       ///< The coupling peer vanished, hung or aborted the session.
  kNoPeer = 6,         ///< No coupling client connected before the deadline.
  kInterrupted = 130,  ///< Stopped by SIGINT or SIGTERM (128 + SIGINT, as shells report it).
};

constexpr int ToInt(ExitCode code) { return static_cast<int>(code); }

/// One line for --help texts and logs, e.g. "3 not converged".
inline const char* Describe(ExitCode code) {
  switch (code) {
    case ExitCode::kSuccess: return "0 success";
    case ExitCode::kFailure: return "1 failure";
    case ExitCode::kBadInput: return "2 bad input";
    case ExitCode::kNotConverged: return "3 not converged";
    case ExitCode::kPeerRefused: return "4 coupling peer refused the session";
    case ExitCode::kPeerLost: return "5 coupling peer lost";
    case ExitCode::kNoPeer: return "6 no coupling client connected";
    case ExitCode::kInterrupted: return "130 interrupted";
  }
  return "1 failure";
}

}  // namespace common
