#include "common/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "common/error.h"

extern char** environ;

namespace common {

namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point Deadline(double timeout_s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(timeout_s > 0 ? timeout_s : 0.0));
}

int StatusOf(int wait_status) {
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
}

/// The parent's environment with `overrides` ("NAME=value") set.
std::vector<std::string> MergeEnvironment(const std::vector<std::string>& overrides) {
  std::vector<std::string> env;
  auto name_of = [](const std::string& s) { return s.substr(0, s.find('=')); };
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const std::string& o : overrides) replaced = replaced || name_of(o) == name_of(entry);
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), overrides.begin(), overrides.end());
  return env;
}

/// posix_spawn file actions, destroyed with the object.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&fa_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&fa_); }
  posix_spawn_file_actions_t* get() { return &fa_; }

 private:
  posix_spawn_file_actions_t fa_;
};

}  // namespace

Process::Process(const ProcessOptions& o) {
  if (o.argv.empty() || o.argv[0].empty())
    throw std::invalid_argument("Process: argv is empty (argv[0] names the program)");
  program_ = o.argv[0];
  if (o.stderr_to == ProcessOutput::kPipe)
    throw std::invalid_argument("Process '" + program_ + "': stderr cannot go to a pipe; use kFile or kStdout");
  if (o.stdout_to == ProcessOutput::kStdout)
    throw std::invalid_argument("Process '" + program_ + "': stdout_to = kStdout is meaningless");
  if ((o.stdout_to == ProcessOutput::kFile && o.stdout_file.empty()) ||
      (o.stderr_to == ProcessOutput::kFile && o.stderr_file.empty()))
    throw std::invalid_argument("Process '" + program_ + "': kFile needs a file name");

  FileActions fa;
  int pipe_fds[2] = {-1, -1};
  if (o.stdin_null) posix_spawn_file_actions_addopen(fa.get(), 0, "/dev/null", O_RDONLY, 0);
  switch (o.stdout_to) {
    case ProcessOutput::kPipe:
      // Both ends close-on-exec: the write end reaches the child only as its fd 1 (dup2 clears
      // the flag), and no other child inherits either end.
      if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
        throw std::runtime_error("cannot start '" + program_ + "': pipe: " + std::strerror(errno));
      posix_spawn_file_actions_adddup2(fa.get(), pipe_fds[1], 1);
      break;
    case ProcessOutput::kFile:
      posix_spawn_file_actions_addopen(fa.get(), 1, o.stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      break;
    case ProcessOutput::kNull:
      posix_spawn_file_actions_addopen(fa.get(), 1, "/dev/null", O_WRONLY, 0);
      break;
    default:
      break;
  }
  switch (o.stderr_to) {
    case ProcessOutput::kFile:
      posix_spawn_file_actions_addopen(fa.get(), 2, o.stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      break;
    case ProcessOutput::kNull:
      posix_spawn_file_actions_addopen(fa.get(), 2, "/dev/null", O_WRONLY, 0);
      break;
    case ProcessOutput::kStdout:
      posix_spawn_file_actions_adddup2(fa.get(), 1, 2);
      break;
    default:
      break;
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  if (o.new_process_group) {
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
  }
  std::vector<std::string> args = o.argv;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = MergeEnvironment(o.environment);
  std::vector<char*> envp;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int rc = ::posix_spawnp(&pid_, program_.c_str(), fa.get(), &attr, argv.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  if (pipe_fds[1] >= 0) ::close(pipe_fds[1]);
  if (rc != 0) {
    if (pipe_fds[0] >= 0) ::close(pipe_fds[0]);
    pid_ = -1;
    const std::string why = "cannot start '" + program_ + "': " + std::strerror(rc);
    if (rc == ENOENT || rc == EACCES || rc == ENOEXEC || rc == ENOTDIR)
      throw InputError(why + (program_.find('/') == std::string::npos ? " (looked up in PATH)" : ""));
    throw std::runtime_error(why);
  }
  group_ = o.new_process_group;
  out_fd_ = pipe_fds[0];
  eof_ = out_fd_ < 0;
}

Process::~Process() {
  if (pid_ > 0 && !status_) Kill();
  if (out_fd_ >= 0) ::close(out_fd_);
}

bool Process::ReadMore(double timeout_s) {
  if (eof_) return false;
  const auto end = Deadline(timeout_s);
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
    pollfd p{out_fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left > 0 ? left : 0));
    if (ready < 0 && errno == EINTR) {
      if (left <= 0) return false;
      continue;
    }
    if (ready <= 0) return false;  // timed out
    char buf[4096];
    const ssize_t n = ::read(out_fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    buffer_.append(buf, static_cast<std::size_t>(n));
    return true;
  }
}

std::optional<std::string> Process::ReadLine(double timeout_s) {
  if (out_fd_ < 0 && buffer_.empty())
    throw std::logic_error("Process '" + program_ + "': ReadLine needs stdout_to = kPipe");
  const auto end = Deadline(timeout_s);
  while (true) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    const double left = std::chrono::duration<double>(end - Clock::now()).count();
    if (left <= 0 || !ReadMore(left)) return std::nullopt;
  }
}

std::string Process::ReadAll(double timeout_s) {
  if (out_fd_ < 0 && buffer_.empty())
    throw std::logic_error("Process '" + program_ + "': ReadAll needs stdout_to = kPipe");
  const auto end = Deadline(timeout_s);
  while (!eof_) {
    const double left = std::chrono::duration<double>(end - Clock::now()).count();
    if (left <= 0 || !ReadMore(left)) break;
  }
  std::string all;
  all.swap(buffer_);
  return all;
}

std::optional<int> Process::Wait(double timeout_s) {
  if (status_ || pid_ <= 0) return status_;
  const auto end = Deadline(timeout_s);
  while (true) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = StatusOf(st);
      return status_;
    }
    if (r < 0 && errno != EINTR)
      throw std::runtime_error("Process '" + program_ + "': waitpid failed: " + std::strerror(errno));
    if (Clock::now() >= end) return std::nullopt;
    // waitpid has no timeout; poll it at 10 ms (this waits for an exit, it does not
    // synchronise with the child).
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::optional<int> Process::WaitOrTerminate(double grace_s) {
  if (auto s = Wait(grace_s)) return s;
  Signal(SIGTERM);
  if (auto s = Wait(2.0)) return s;
  Signal(SIGKILL);
  return Wait(2.0);
}

void Process::Signal(int signal) {
  if (pid_ <= 0 || status_) return;
  ::kill(group_ ? -pid_ : pid_, signal);
}

void Process::Kill() {
  if (pid_ <= 0 || status_) return;
  Signal(SIGKILL);
  int st = 0;
  while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
  }
  status_ = StatusOf(st);
}

}  // namespace common
