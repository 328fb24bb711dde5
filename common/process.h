// The one process spawner of the project (posix_spawn): the coupled_run launcher, the
// two-process tests and the gnuplot call all start their children through it.
//
//   common::ProcessOptions o;
//   o.argv = {"hfm_loads_server", "--aircraft", path};
//   o.stdout_to = common::ProcessOutput::kPipe;     // read it with ReadLine
//   o.new_process_group = true;                     // Ctrl-C reaches only the parent
//   common::Process server(o);
//   const std::optional<std::string> line = server.ReadLine(60.0);
//   const std::optional<int> status = server.WaitOrTerminate(10.0);
//
// A child's status is its exit code, or 128 + the signal that ended it (as shells report it).
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace common {

/// Where a child's stdout or stderr goes.
enum class ProcessOutput {
  kInherit,  ///< The parent's stream.
  kPipe,     ///< stdout only: a pipe the parent reads with Process::ReadLine / ReadAll.
  kFile,     ///< The file given (created or truncated).
  kNull,     ///< /dev/null.
  kStdout,   ///< stderr only: wherever stdout goes.
};

struct ProcessOptions {
  /// argv[0] is the program: a path, or a name looked up in PATH (posix_spawnp). Not empty.
  std::vector<std::string> argv;
  bool stdin_null{false};  ///< Read stdin from /dev/null instead of the parent's.
  ProcessOutput stdout_to{ProcessOutput::kInherit};
  std::string stdout_file;  ///< With stdout_to = kFile.
  ProcessOutput stderr_to{ProcessOutput::kInherit};
  std::string stderr_file;  ///< With stderr_to = kFile.
  /// Start the child in a new process group of its own, so that a terminal's Ctrl-C reaches
  /// only the parent; Signal, Kill and WaitOrTerminate then address the whole group (e.g.
  /// mpirun and its ranks).
  bool new_process_group{false};
  /// Variables set (or replaced) in the child's environment, "NAME=value"; the rest is the
  /// parent's.
  std::vector<std::string> environment;
};

/// A running child. Non-copyable; the destructor kills (SIGKILL, the group with
/// new_process_group) and reaps a child that is still running.
class Process {
 public:
  /// Starts the child. Throws common::InputError "cannot start '<program>': <reason>" if the
  /// program does not exist or is not executable, std::runtime_error for other failures,
  /// std::invalid_argument for inconsistent options (empty argv, kPipe for stderr, kFile
  /// without a file name).
  explicit Process(const ProcessOptions& options);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& program() const { return program_; }

  /// The next line of the child's stdout (kPipe), without the newline; nullopt after
  /// timeout_s or at the end of the output (then at_end_of_output() is true).
  std::optional<std::string> ReadLine(double timeout_s);
  /// All of stdout (kPipe) up to its end, or what arrived within timeout_s.
  std::string ReadAll(double timeout_s);
  bool at_end_of_output() const { return eof_; }

  /// The child's status once it has ended within timeout_s (0: only look); nullopt if it is
  /// still running.
  std::optional<int> Wait(double timeout_s);
  /// Waits up to grace_s for the child to end; then SIGTERM, 2 s more, then SIGKILL (to the
  /// group with new_process_group). Returns the status (nullopt only if it would not die).
  std::optional<int> WaitOrTerminate(double grace_s);
  /// Sends a signal to the child (its group with new_process_group) if it is still running.
  void Signal(int signal);
  /// SIGKILL and reap.
  void Kill();
  /// The status, if the child has been reaped.
  const std::optional<int>& status() const { return status_; }

 private:
  bool ReadMore(double timeout_s);
  pid_t pid_{-1};
  bool group_{false};
  std::string program_;
  int out_fd_{-1};
  bool eof_{false};
  std::string buffer_;
  std::optional<int> status_;
};

}  // namespace common
