// Benchmark (prints figures; not a test): round-trip latency per coupling step, p50/p99,
// over TCP and IPC loopback, with a realistic request (state + 2 rotors x 5 blades x 20
// elements of forces) and a reply with 8 components, against a raw ZeroMQ DEALER/ROUTER
// round trip of the same byte sizes measured in the same run, and the codec alone in process
// (where the session's own time goes). The server is a forked process; the session is measured
// with inline step execution (the default) and with the worker thread.
//
// Usage: coupling_bench [--steps 2000]   (--help)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli/cli.h"
#include "coupling/client_session.h"
#include "coupling/server_session.h"

using namespace coupling;
using Clock = std::chrono::steady_clock;

namespace {

SessionAgreement Agreement() {
  SessionAgreement a;
  a.dt = 0.0005;
  a.nondim = common::MakeHmbEarthFixedReference(9.45, 21.0, 1.225);
  a.grid_frame = common::MakeHmbGridFrameZUp();
  a.components = {"main_rotor", "tail_rotor", "fuselage", "tailplane", "fin", "c6", "c7", "c8"};
  a.aircraft_hash = "bench";
  return a;
}

StepInput Input(int64_t i) {
  StepInput in;
  in.step_index = i;
  in.time = i * 0.0005;
  in.dt = 0.0005;
  in.body.v_EB_B = {30, 1, -2};
  for (const char* name : {"main_rotor", "tail_rotor"}) {
    RotorState r;
    r.name = name;
    r.shaft_speed = 21;
    r.blade_pitch.assign(5, 0.1);
    r.blade_flap.assign(5, 0.05);
    r.blade_flap_rate.assign(5, 0.0);
    for (int k = 0; k < 5 * 20; ++k)
      r.element_forces.push_back({Eigen::Vector3d(0.1 * k, 0.2, -1.0), Eigen::Vector3d(k, -2.0 * k, 300.0)});
    in.rotors.push_back(r);
  }
  return in;
}

class Handler final : public StepHandler {
 public:
  StepOutput CalcStep(const StepInput& in, ProgressReporter&) override {
    StepOutput out;
    for (const auto& c : Agreement().components)
      out.loads.push_back(MakeGridNondimLoad(c, {1e3, 2e2, -8e4}, {1e3, -2e3, 5e2}, in.body, a_));
    return out;
  }
  std::string WriteCheckpoint(const std::string&, int64_t, double) override { return ""; }
  void ReadCheckpoint(const std::string&, int64_t, double) override {}
  SessionAgreement a_ = Agreement();
};

void Report(const char* what, std::vector<double> us) {
  std::sort(us.begin(), us.end());
  auto q = [&](double p) { return us[static_cast<size_t>(p * (us.size() - 1))]; };
  std::printf("  %-34s p50 %8.1f us   p99 %8.1f us   min %8.1f us\n", what, q(0.5), q(0.99), us.front());
}

pid_t ForkServer(const std::string& endpoint, bool raw, size_t reply_bytes, int pipe_w,
                 StepExecution execution = StepExecution::kInline) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (raw) {
    Transport t(Transport::Role::kRouterBind, endpoint, TransportConfig{});
    const std::string ep = t.endpoint() + "\n";
    (void)!::write(pipe_w, ep.data(), ep.size());
    const std::string reply(reply_bytes, 'r');
    for (;;) {
      Polled p = t.Poll(std::chrono::milliseconds(5000));
      if (p.kind == Polled::Kind::kTimeout) break;
      if (p.kind != Polled::Kind::kMessage) continue;
      if (p.payload == "quit") break;
      t.Send(reply, p.routing_id);
    }
    std::_Exit(0);
  }
  ServerConfig cfg;
  cfg.endpoint = endpoint;
  cfg.agreement = Agreement();
  cfg.identity = "bench server";
  cfg.step_execution = execution;
  ServerSession s(cfg);
  const std::string ep = s.endpoint() + "\n";
  (void)!::write(pipe_w, ep.data(), ep.size());
  Handler h;
  std::fclose(stderr);  // keep the figures readable
  s.Run(h);
  std::_Exit(0);
}

std::string ReadEndpoint(int fd) {
  std::string s;
  char c;
  while (::read(fd, &c, 1) == 1 && c != '\n') s += c;
  return s;
}

}  // namespace

int Bench(const int n) {
  const SessionAgreement a = Agreement();
  v1::Envelope req_env;
  *req_env.mutable_step_request() = MakeStepRequest(Input(0), a);
  Handler h;
  ProgressReporter pr;
  v1::Envelope rep_env;
  *rep_env.mutable_step_reply() = MakeStepReply(0, h.CalcStep(Input(0), pr), 1);
  const size_t req_bytes = req_env.ByteSizeLong(), rep_bytes = rep_env.ByteSizeLong();
  std::printf("coupling_bench: %d steps; request %zu bytes (2 rotors x 5 blades x 20 elements), reply %zu bytes "
              "(8 components)\n", n, req_bytes, rep_bytes);
  {  // codec alone, in process: what each side spends on one step besides the transport
    std::vector<double> enc_req, dec_req, enc_rep, dec_rep;
    for (int i = 0; i < n + 100; ++i) {
      const StepInput in = Input(i);
      auto t0 = Clock::now();
      v1::Envelope e;
      e.set_protocol_version(kProtocolVersion);
      *e.mutable_step_request() = MakeStepRequest(in, a);
      const std::string req = SerializeEnvelope(e, 64 << 20);
      auto t1 = Clock::now();
      const v1::Envelope e2 = ParseEnvelope(req, "bench");
      const StepInput in2 = ReadStepRequest(e2.step_request(), a);
      auto t2 = Clock::now();
      v1::Envelope r;
      r.set_protocol_version(kProtocolVersion);
      *r.mutable_step_reply() = MakeStepReply(in2.step_index, h.CalcStep(in2, pr), 1);
      const std::string rep = SerializeEnvelope(r, 64 << 20);
      auto t3 = Clock::now();
      const v1::Envelope r2 = ParseEnvelope(rep, "bench");
      (void)ReadStepReply(r2.step_reply(), in, a);
      auto t4 = Clock::now();
      if (i < 100) continue;
      auto us = [](auto d) { return std::chrono::duration<double, std::micro>(d).count(); };
      enc_req.push_back(us(t1 - t0));
      dec_req.push_back(us(t2 - t1));
      enc_rep.push_back(us(t3 - t2));
      dec_rep.push_back(us(t4 - t3));
    }
    std::printf("codec, in process (no transport):\n");
    Report("client: build + encode request", enc_req);
    Report("server: decode + validate request", dec_req);
    Report("server: loads + encode reply", enc_rep);
    Report("client: decode + validate reply", dec_rep);
  }
  for (const std::string& base : {std::string("tcp://127.0.0.1:*"), "ipc:///tmp/coupling_bench_" + std::to_string(::getpid())}) {
    const bool tcp = base.rfind("tcp", 0) == 0;
    std::printf("%s loopback:\n", tcp ? "TCP" : "IPC");
    {  // raw ZeroMQ
      int fds[2];
      (void)!::pipe(fds);
      const pid_t pid = ForkServer(tcp ? base : base + "_raw", true, rep_bytes, fds[1]);
      const std::string ep = ReadEndpoint(fds[0]);
      Transport t(Transport::Role::kDealerConnect, ep, TransportConfig{}, "bench");
      t.WaitConnected(std::chrono::milliseconds(5000));
      const std::string msg(req_bytes, 'q');
      std::vector<double> us;
      for (int i = 0; i < n + 100; ++i) {
        const auto t0 = Clock::now();
        t.Send(msg);
        while (t.Poll(std::chrono::milliseconds(5000)).kind != Polled::Kind::kMessage) {
        }
        if (i >= 100) us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      }
      t.Send("quit");
      ::waitpid(pid, nullptr, 0);
      Report("raw ZeroMQ DEALER/ROUTER", us);
    }
    for (const StepExecution execution : {StepExecution::kInline, StepExecution::kWorkerThread}) {  // full session
      const bool inline_steps = execution == StepExecution::kInline;
      int fds[2];
      (void)!::pipe(fds);
      const pid_t pid = ForkServer(tcp ? base : base + "_session", false, 0, fds[1], execution);
      ClientConfig cfg;
      cfg.endpoint = ReadEndpoint(fds[0]);
      cfg.agreement = a;
      ClientSession c(cfg);
      c.Connect();
      std::vector<double> us;
      for (int i = 0; i < n + 100; ++i) {
        const StepInput in = Input(i);
        const auto t0 = Clock::now();
        (void)c.Step(in);
        if (i >= 100) us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      }
      c.Shutdown();
      ::waitpid(pid, nullptr, 0);
      Report(inline_steps ? "session Step(), inline steps" : "session Step(), worker-thread steps", us);
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  int n = 2000;
  CLI::App app{"coupling_bench: round-trip latency per coupling step (prints figures; not a test)",
               "coupling_bench"};
  cli::AddInteger(app, "--steps", n, "measured round trips per case (after 100 warm-up ones)", 1,
                  100000000);
  app.footer(cli::ExitCodeHelp());
  return cli::Run(app, argc, argv, [&] {
    Bench(n);
    return common::ExitCode::kSuccess;
  });
}
