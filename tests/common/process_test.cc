#include "common/process.h"

#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "common/error.h"
#include "common/file_io.h"
#include "support/temp_dir.h"

using common::Process;
using common::ProcessOptions;
using common::ProcessOutput;
using Catch::Matchers::Contains;

namespace {

ProcessOptions Shell(const std::string& script) {
  ProcessOptions o;
  o.argv = {"/bin/sh", "-c", script};
  return o;
}

}  // namespace

TEST_CASE("a child's exit code and its death by a signal are its status", "[process]") {
  Process ok(Shell("exit 0"));
  CHECK(ok.Wait(10.0) == 0);
  Process three(Shell("exit 3"));
  CHECK(three.Wait(10.0) == 3);
  CHECK(three.status() == 3);
  Process killed(Shell("kill -9 $$"));
  CHECK(killed.Wait(10.0) == 128 + SIGKILL);
}

TEST_CASE("stdout through a pipe, line by line and to its end; stderr to a file", "[process]") {
  hfm::testing::TempDir dir("process_test");
  const std::string err = dir / "err.txt";
  ProcessOptions o = Shell("echo first; echo second; echo oops >&2; printf 'no newline'");
  o.stdout_to = ProcessOutput::kPipe;
  o.stderr_to = ProcessOutput::kFile;
  o.stderr_file = err;
  Process p(o);
  CHECK(p.ReadLine(10.0) == std::optional<std::string>("first"));
  CHECK(p.ReadLine(10.0) == std::optional<std::string>("second"));
  CHECK(p.ReadAll(10.0) == "no newline");
  CHECK(p.at_end_of_output());
  CHECK_FALSE(p.ReadLine(1.0));
  CHECK(p.Wait(10.0) == 0);
  CHECK(common::ReadTextFile(err) == "oops\n");
}

TEST_CASE("stdout to a file with stderr merged into it, and the environment set", "[process]") {
  hfm::testing::TempDir dir("process_test");
  const std::string out = dir / "out.txt";
  ProcessOptions o = Shell("echo \"$SKDI_PROCESS_TEST\"; echo to-stderr >&2");
  o.stdout_to = ProcessOutput::kFile;
  o.stdout_file = out;
  o.stderr_to = ProcessOutput::kStdout;
  o.environment = {"SKDI_PROCESS_TEST=set by the parent"};
  Process p(o);
  REQUIRE(p.Wait(10.0) == 0);
  CHECK(common::ReadTextFile(out) == "set by the parent\nto-stderr\n");
}

TEST_CASE("a child that does not end in time is still running, then terminated", "[process]") {
  // The shell waits for a sleep of its own: SIGTERM must reach the whole group.
  ProcessOptions o = Shell("sleep 30 & echo $!; wait");
  o.stdout_to = ProcessOutput::kPipe;
  o.new_process_group = true;
  Process p(o);
  const auto line = p.ReadLine(10.0);
  REQUIRE(line);
  const pid_t sleep_pid = static_cast<pid_t>(std::stol(*line));
  {
    std::ifstream f("/proc/" + std::to_string(sleep_pid) + "/stat");
    std::string stat;
    std::getline(f, stat);
    const auto close = stat.rfind(')');
    REQUIRE(close != std::string::npos);  // the probe below sees the live process
    REQUIRE(stat.substr(close + 2, 1) != "Z");
  }
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_FALSE(p.Wait(0.2));
  CHECK_FALSE(p.status());
  CHECK(p.WaitOrTerminate(0.1) == 128 + SIGTERM);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20));
  // The sleep got SIGTERM too: within 5 s it is gone or a zombie (waiting for init).
  bool sleep_ended = false;
  for (int i = 0; i < 500 && !sleep_ended; ++i) {
    std::ifstream f("/proc/" + std::to_string(sleep_pid) + "/stat");
    std::string stat;
    std::getline(f, stat);  // "pid (comm) state ...": empty once the pid is gone
    const auto close = stat.rfind(')');
    sleep_ended = stat.empty() || (close != std::string::npos && stat.substr(close + 2, 1) == "Z");
    if (!sleep_ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(sleep_ended);
}

TEST_CASE("a child that ignores SIGTERM is killed", "[process]") {
  ProcessOptions o = Shell("trap '' TERM; echo ready; while :; do sleep 0.05; done");
  o.stdout_to = ProcessOutput::kPipe;
  o.new_process_group = true;
  Process p(o);
  REQUIRE(p.ReadLine(10.0) == std::optional<std::string>("ready"));  // the trap is set
  CHECK(p.WaitOrTerminate(0.1) == 128 + SIGKILL);
}

TEST_CASE("the destructor kills and reaps a running child", "[process]") {
  pid_t pid = 0;
  {
    Process p(Shell("sleep 30"));
    pid = p.pid();
    REQUIRE(::kill(pid, 0) == 0);
  }
  CHECK(::kill(pid, 0) != 0);  // reaped: the pid no longer exists
}

TEST_CASE("a missing program is an error naming it", "[process]") {
  ProcessOptions o;
  o.argv = {"/nonexistent/skdi_no_such_program", "--flag"};
  try {
    Process p(o);
    FAIL("no error");
  } catch (const common::InputError& e) {
    CHECK(std::string(e.what()) ==
          "cannot start '/nonexistent/skdi_no_such_program': No such file or directory");
  }
  o.argv = {"skdi_no_such_program_in_path"};
  CHECK_THROWS_WITH(Process(o), "cannot start 'skdi_no_such_program_in_path': No such file or "
                                "directory (looked up in PATH)");
  o.argv = {};
  CHECK_THROWS_WITH(Process(o), Contains("argv is empty"));
  ProcessOptions no_name = Shell("true");
  no_name.stderr_to = ProcessOutput::kFile;
  CHECK_THROWS_WITH(Process(no_name), "Process '/bin/sh': kFile needs a file name");
}
