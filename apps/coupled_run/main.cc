// coupled_run: flies the Sea King collective pull-up with the aerodynamic loads from a server
// process over the coupling bridge (or --standalone, from the in-process model), writing the
// trajectory as CSV (one complete, flushed row per step, so a run that fails leaves a readable
// file). Starts the server itself (hfm_loads_server by default, --np N runs it under mpirun),
// waits for its "LISTENING" line, and shuts it down on success, error or Ctrl-C.
//
// Usage: coupled_run --aircraft FILE --out DIR [--steps N] [--speed-mps 10] [--standalone]
//          [--server PATH] [--np N] [--endpoint E] [--checkpoint-tag T] [--restart-from T]
//          [--step-deadline-s 60] [--heartbeat-timeout-s 5] [--hold-revolutions N]
// --hold-revolutions N: hold the body for N revolutions first, then cancel the residual loads
// (seed Section 3.3); the manoeuvre's step indices continue after the hold.
// Exit codes: 0 done, 1 error (coupling or model), 2 usage, 130 interrupted (SIGINT/SIGTERM).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "coupling/remote_loads_source.h"
#include "hfm/core/frames.h"
#include "common/units.h"
#include "hfm/sim/integrator.h"
#include "hfm/sim/residual_cancellation.h"
#include "hfm/sim/simulation.h"
#include "hfm/trim/trimmer.h"
#include "hfm/vehicle/helicopter.h"

extern char** environ;

namespace {

volatile sig_atomic_t g_signal = 0;
void OnSignal(int s) { g_signal = s; }

class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The server child: own process group (Ctrl-C reaches only us; we shut it down).
class ServerProcess {
 public:
  ServerProcess(const std::vector<std::string>& argv) {
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
    std::vector<char*> args;
    std::vector<std::string> copy = argv;
    for (auto& a : copy) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = ::posix_spawnp(&pid_, args[0], &fa, &attr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    ::close(out[1]);
    fd_ = out[0];
    if (rc != 0) throw common::InputError("coupled_run: cannot start server '" + argv[0] + "': " + std::strerror(rc));
    std::fprintf(stderr, "coupled_run: server pid %d: %s\n", static_cast<int>(pid_), argv[0].c_str());
  }
  ~ServerProcess() { Stop(5.0); if (fd_ >= 0) ::close(fd_); }
  pid_t pid() const { return pid_; }

  std::string WaitListening(double timeout_s) {
    std::string buf;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      const auto nl = buf.find('\n');
      if (nl != std::string::npos) {
        const std::string line = buf.substr(0, nl);
        if (line.rfind("LISTENING ", 0) == 0) return line.substr(10);
        buf.erase(0, nl + 1);
        continue;
      }
      const int left = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count());
      if (left <= 0 || g_signal) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, std::min(left, 200)) <= 0) continue;
      char tmp[1024];
      const ssize_t n = ::read(fd_, tmp, sizeof tmp);
      if (n <= 0) break;
      buf.append(tmp, static_cast<size_t>(n));
    }
    throw common::InputError("coupled_run: the server did not report 'LISTENING <endpoint>' within " +
                          std::to_string(timeout_s) + " s; see its messages above");
  }
  /// Waits for the server to exit; SIGTERM then SIGKILL its process group after timeout_s.
  std::optional<int> Stop(double timeout_s) {
    if (exit_code_ || pid_ <= 0) return exit_code_;
    for (int phase = 0; phase < 3; ++phase) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(phase == 0 ? timeout_s : 2.0);
      while (std::chrono::steady_clock::now() < end) {
        int st = 0;
        if (::waitpid(pid_, &st, WNOHANG) == pid_) {
          exit_code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
          return exit_code_;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      ::kill(-pid_, phase == 0 ? SIGTERM : SIGKILL);
    }
    return exit_code_;
  }

 private:
  pid_t pid_{-1};
  int fd_{-1};
  std::optional<int> exit_code_;
};

std::string Hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

struct ClientCheckpoint {
  int64_t next_step{};
  Eigen::VectorXd x;
  hfm::sim::IntegratorMemory memory;
};

void WriteCheckpoint(const std::string& path, const ClientCheckpoint& c) {
  std::ofstream f(path);
  f << "coupled_run checkpoint\nnext_step " << c.next_step << "\nx " << c.x.size();
  for (int i = 0; i < c.x.size(); ++i) f << " " << Hex(c.x[i]);
  f << "\nhas_previous " << (c.memory.has_previous ? 1 : 0) << "\nprevious_xDt " << c.memory.previous_xDt.size();
  for (int i = 0; i < c.memory.previous_xDt.size(); ++i) f << " " << Hex(c.memory.previous_xDt[i]);
  f << "\n";
  if (!f) throw common::InputError("coupled_run: cannot write checkpoint '" + path + "'");
}

ClientCheckpoint ReadCheckpoint(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw common::InputError("coupled_run: no checkpoint '" + path + "'; use the --out/--checkpoint-tag of the first run");
  ClientCheckpoint c;
  std::string header, key, v;
  std::getline(f, header);
  int n = 0, has = 0;
  f >> key >> c.next_step >> key >> n;
  c.x.resize(n);
  for (int i = 0; i < n; ++i) { f >> v; c.x[i] = std::strtod(v.c_str(), nullptr); }
  f >> key >> has >> key >> n;
  c.memory.has_previous = has != 0;
  c.memory.previous_xDt.resize(n);
  for (int i = 0; i < n; ++i) { f >> v; c.memory.previous_xDt[i] = std::strtod(v.c_str(), nullptr); }
  if (!f) throw common::InputError("coupled_run: checkpoint '" + path + "' is truncated or malformed");
  return c;
}

int Run(const std::map<std::string, std::string>& args) {
  auto get = [&](const std::string& k, const std::string& def) {
    auto it = args.find(k);
    return it == args.end() ? def : it->second;
  };
  const std::string aircraft = get("--aircraft", "");
  const std::string out_dir = get("--out", "");
  if (aircraft.empty() || out_dir.empty()) throw common::InputError("coupled_run: --aircraft FILE and --out DIR are required");
  const bool standalone = args.count("--standalone") != 0;
  const auto heli = hfm::vehicle::Helicopter::FromFile(aircraft);
  const hfm::vehicle::Environment env;
  const auto azimuth_step = hfm::sim::AzimuthStep::FromDegrees(std::stod(get("--azimuth-step-deg", "1")));
  const double dt = hfm::sim::CalcTimeStep(heli, azimuth_step);
  const int64_t steps = std::stoll(get("--steps", "360"));
  const double speed = std::stod(get("--speed-mps", "10"));

  // Initial condition: the trim guess at the given speed (cheap and repeatable); the pull-up
  // of the seed (Fig. 14) on top of its collective.
  hfm::trim::TrimCondition cond;
  cond.speed = speed;
  const auto guess = hfm::trim::MakeTrimGuess(heli, cond);
  const double theta = guess[3], phi = guess[4];
  const Eigen::Vector3d v_EB_B = hfm::CalcRotationEB(phi, theta, 0.0).transpose() * Eigen::Vector3d(speed, 0, 0);
  ClientCheckpoint state{0, heli.MakeInitialState(v_EB_B, phi, theta, 0.0, env), {}};
  Eigen::VectorXd u0(hfm::vehicle::kNumControls);
  u0 << guess[0], guess[1], guess[2], guess[5];
  const hfm::sim::CollectivePullup pullup;

  const std::string restart = get("--restart-from", "");
  if (!restart.empty()) state = ReadCheckpoint(out_dir + "/" + restart + ".client");

  std::unique_ptr<ServerProcess> server;
  std::unique_ptr<coupling::RemoteLoadsSource> remote;
  hfm::vehicle::ModelLoadsSource model(heli, env);
  hfm::loads::LoadsSource* source = &model;
  if (!standalone) {
    std::vector<std::string> argv;
    const int np = std::stoi(get("--np", "0"));
    if (np > 0) argv = {"mpirun", "-np", std::to_string(np), "--oversubscribe"};
    const std::string endpoint = get("--endpoint", "ipc:///tmp/coupled_run_" + std::to_string(::getpid()));
    for (const std::string& a : {get("--server", HFM_LOADS_SERVER_PATH), std::string("--aircraft"), aircraft,
                                 std::string("--endpoint"), endpoint, std::string("--checkpoint-dir"), out_dir,
                                 std::string("--azimuth-step-deg"), get("--azimuth-step-deg", "1")})
      argv.push_back(a);
    server = std::make_unique<ServerProcess>(argv);
    coupling::ClientConfig cfg;
    cfg.endpoint = server->WaitListening(60.0);
    cfg.identity = "coupled_run (libhfm)";
    cfg.capabilities = {"checkpoint"};
    cfg.step_deadline_s = std::stod(get("--step-deadline-s", "60"));
    cfg.heartbeat_timeout_s = std::stod(get("--heartbeat-timeout-s", "5"));
    remote = std::make_unique<coupling::RemoteLoadsSource>(heli, env, azimuth_step, cfg);
    std::fprintf(stderr, "coupled_run: coupled with %s\n", remote->session().server_identity().c_str());
    if (!restart.empty()) remote->session().Restart(state.next_step - 1, state.next_step * dt, restart);
    source = remote.get();
  }

  // CSV: one complete row per step, flushed.
  const std::string csv_path = out_dir + "/trajectory" + (restart.empty() ? "" : "_restart") + ".csv";
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (!csv) throw common::InputError("coupled_run: cannot write '" + csv_path + "'");
  std::fprintf(csv, "step,t_s");
  for (const auto& e : heli.state_layout().entries()) std::fprintf(csv, ",%s_%s", e.name.c_str(), e.unit.c_str());
  std::fprintf(csv, "\n");

  // Seed Section 3.3: hold the body while the rotor (and the CFD flow) settle, measure the
  // residual loads and cancel them for the manoeuvre that follows.
  const int hold_revolutions = std::stoi(get("--hold-revolutions", "0"));
  std::unique_ptr<hfm::sim::ResidualCancellingLoadsSource> cancelling;
  if (hold_revolutions > 0) {
    if (!restart.empty() || !get("--checkpoint-tag", "").empty())
      throw common::InputError("coupled_run: --hold-revolutions applies to a fresh start without "
                            "checkpoints (the cancelled residual is not part of a checkpoint); "
                            "drop --restart-from/--checkpoint-tag or the hold");
    hfm::sim::SimulationConfig hold_cfg;
    hold_cfg.azimuth_step = azimuth_step;
    const hfm::sim::HeldStart held = hfm::sim::HoldAndMeasureResidual(
        heli, env, state.x, u0, hold_cfg, hold_revolutions, *source, state.next_step);
    state.x = held.state;
    state.next_step += held.num_steps;
    std::fprintf(stderr, "coupled_run: held %d revolutions; residual F = (%.1f, %.1f, %.1f) N, "
                         "M = (%.1f, %.1f, %.1f) N m cancelled\n", hold_revolutions,
                 held.residual[0], held.residual[1], held.residual[2], held.residual[3],
                 held.residual[4], held.residual[5]);
    cancelling = std::make_unique<hfm::sim::ResidualCancellingLoadsSource>(*source, held.residual);
    source = cancelling.get();
  }

  hfm::sim::StateIntegrator integrator(heli, env, hfm::sim::IntegrationMethod::kRk4);
  Eigen::VectorXd u = u0;
  hfm::vehicle::Evaluation ev;
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t end = state.next_step + steps;
  const int64_t manoeuvre_start = hold_revolutions > 0 ? state.next_step : 0;
  for (int64_t n = state.next_step; n < end; ++n) {
    if (g_signal) {
      const std::string why = "coupled_run: interrupted by signal " + std::to_string(g_signal) + " at step " + std::to_string(n);
      if (remote) remote->session().Abort(why);
      throw Interrupted(why);
    }
    const double t = n * dt;
    u = u0;
    u[hfm::vehicle::kTheta0] += pullup.CalcDeltaCollective((n - manoeuvre_start) * dt);
    const hfm::loads::AircraftLoads loads = source->CalcLoads({n, t, dt, &state.x, &u});
    integrator.Step(dt, u, &state.x, &state.memory, &ev, &loads);
    std::fprintf(csv, "%lld,%.17g", static_cast<long long>(n + 1), (n + 1) * dt);
    for (int i = 0; i < state.x.size(); ++i) std::fprintf(csv, ",%.17g", state.x[i]);
    std::fprintf(csv, "\n");
    std::fflush(csv);
  }
  std::fclose(csv);
  state.next_step = end;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string tag = get("--checkpoint-tag", "");
  if (!tag.empty()) {
    WriteCheckpoint(out_dir + "/" + tag + ".client", state);
    if (remote) remote->session().Checkpoint(end - 1, end * dt, tag);
  }
  if (remote) {
    remote->Shutdown();
    const auto rc = server->Stop(10.0);
    if (rc != 0) throw common::InputError("coupled_run: the server exited with code " + std::to_string(rc.value_or(-1)));
  }
  std::printf("coupled_run: %lld steps (dt %.6g s) %s in %.3f s wall (%.1f us/step); trajectory %s\n",
              static_cast<long long>(steps), dt, standalone ? "standalone" : "coupled", wall, 1e6 * wall / std::max<int64_t>(steps, 1),
              csv_path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  try {
    std::map<std::string, std::string> args;
    for (int i = 1; i < argc; ++i) {
      const std::string k = argv[i];
      if (k == "--standalone") { args[k] = "1"; continue; }
      static const std::vector<std::string> known = {
          "--aircraft", "--out", "--steps", "--speed-mps", "--azimuth-step-deg", "--server",
          "--np", "--endpoint", "--checkpoint-tag", "--restart-from", "--step-deadline-s",
          "--heartbeat-timeout-s", "--hold-revolutions"};
      if (k.rfind("--", 0) == 0 && std::find(known.begin(), known.end(), k) == known.end())
        throw common::InputError("coupled_run: unknown option '" + k + "'; known options: --standalone, "
                              "--aircraft, --out, --steps, --speed-mps, --azimuth-step-deg, --server, --np, "
                              "--endpoint, --checkpoint-tag, --restart-from, --step-deadline-s, "
                              "--heartbeat-timeout-s, --hold-revolutions");
      if (k.rfind("--", 0) != 0 || i + 1 >= argc)
        throw common::InputError("coupled_run: bad argument '" + k + "'; usage: coupled_run --aircraft FILE --out DIR "
                              "[--steps N] [--speed-mps V] [--standalone] [--server PATH] [--np N] [--endpoint E] "
                              "[--checkpoint-tag T] [--restart-from T]");
      args[k] = argv[++i];
    }
    return Run(args);
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "%s; server shut down\n", e.what());
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coupled_run: error: %s\n", e.what());
    return 1;
  }
}
