// A child process for the two-process tests (common::Process, the project's one spawner):
// stdout piped back (so the test can wait for the "LISTENING <endpoint>" line instead of
// sleeping), stderr captured to a file, killed and reaped by the destructor.
#pragma once

#include <signal.h>  // the tests signal their children
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/process.h"

namespace coupling::testing {

class ChildProcess {
 public:
  explicit ChildProcess(std::vector<std::string> argv)
      : stderr_path_(MakeStderrPath()), process_(MakeOptions(std::move(argv), stderr_path_)) {}
  ~ChildProcess() { ::unlink(stderr_path_.c_str()); }
  pid_t pid() const { return process_.pid(); }

  /// Next stdout line, or nullopt after `timeout_s` / at EOF.
  std::optional<std::string> ReadLine(double timeout_s = 20.0) { return process_.ReadLine(timeout_s); }
  /// Waits for the line "LISTENING <endpoint>" (skipping any lines before it, e.g. a
  /// program's banner) and returns the endpoint.
  std::string WaitListening(double timeout_s = 60.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::string seen;
    while (true) {
      const double left = std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
      auto line = left > 0 ? ReadLine(left) : std::nullopt;
      if (!line)
        throw std::runtime_error("child did not report LISTENING; stdout: " + seen + "; stderr: " + Stderr());
      if (line->rfind("LISTENING ", 0) == 0) return line->substr(10);
      seen += *line + "\n";
    }
  }
  /// Exit code (or 128 + signal) once the child ends within timeout_s; nullopt if still running.
  std::optional<int> Wait(double timeout_s) { return process_.Wait(timeout_s); }
  std::string Stderr() const {
    std::ifstream f(stderr_path_);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }

 private:
  static std::string MakeStderrPath() {
    static int counter = 0;
    return "/tmp/coupling_test_child_" + std::to_string(::getpid()) + "_" + std::to_string(++counter) + ".err";
  }
  static common::ProcessOptions MakeOptions(std::vector<std::string> argv, const std::string& err) {
    common::ProcessOptions o;
    o.argv = std::move(argv);
    o.stdout_to = common::ProcessOutput::kPipe;
    o.stderr_to = common::ProcessOutput::kFile;
    o.stderr_file = err;
    return o;
  }
  std::string stderr_path_;
  common::Process process_;
};

}  // namespace coupling::testing
