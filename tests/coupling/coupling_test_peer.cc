// The second process of the coupling tests. Usage:
//   coupling_test_peer serve --endpoint E [--mode MODE] [--at-step K] [--step-ms MS]
//                            [--hash H] [--dt DT] [--hello-timeout-s S] [--dir D]
//                            [--execution inline|worker] [--report 1|0]
//   coupling_test_peer client --endpoint E --steps N [--vanish-after K] [--hash H]
// serve prints "LISTENING <endpoint>" on stdout once bound. MODE:
//   normal        ServerSession with the analytic loads of test_support.h
//   hang          like normal, but at step K the whole process stops (SIGSTOP): no heartbeats
//   die           like normal, but at step K the process kills itself (SIGKILL)
// --step-ms: each step sleeps this long, calling ProgressReporter::Report every 50 ms unless
// --report 0 (a step that cannot report progress); --execution: ServerConfig::step_execution.
//   nan | garbage | truncated | out-of-order | missing-load | version2
//                 a raw ROUTER that shakes hands correctly (version2: not even that) and then
//                 answers every StepRequest with the named fault
// Exit codes of serve (coupling::ToExitCode, common/exit_codes.h): 0 shutdown, 4 refused,
// 5 client lost or aborted, 6 no client.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <unistd.h>

#include "coupling/client_session.h"
#include "coupling/server_session.h"
#include "test_support.h"

namespace {

using namespace coupling;

std::map<std::string, std::string> ParseArgs(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 2; i + 1 < argc; i += 2) a[argv[i]] = argv[i + 1];
  return a;
}
std::string Get(const std::map<std::string, std::string>& a, const std::string& k, const std::string& def) {
  auto it = a.find(k);
  return it == a.end() ? def : it->second;
}

class TestHandler final : public StepHandler {
 public:
  TestHandler(SessionAgreement a, std::string mode, int64_t at_step, int step_ms, bool report, std::string dir)
      : a_(std::move(a)), mode_(std::move(mode)), at_step_(at_step), step_ms_(step_ms), report_(report),
        dir_(std::move(dir)) {}
  StepOutput CalcStep(const StepInput& in, ProgressReporter& progress) override {
    if (in.step_index == at_step_ && mode_ == "hang") ::kill(::getpid(), SIGSTOP);
    if (in.step_index == at_step_ && mode_ == "die") ::kill(::getpid(), SIGKILL);
    for (int t = 0; t < step_ms_; t += 50) {
      if (report_) progress.Report(static_cast<double>(t) / step_ms_, "sleeping");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    StepOutput out;
    for (size_t k = 0; k < a_.components.size(); ++k) {
      Eigen::Vector3d F, M;
      testing::CalcTestLoad(in, k, &F, &M);
      out.loads.push_back(MakeGridNondimLoad(a_.components[k], F, M, in.body, a_));
    }
    for (size_t i = 0; i < in.flow_sample_points_B.size(); ++i)
      out.flow.push_back({WireFrame::kEarthNed, WireUnits::kSi, Eigen::Vector3d(1.0, 2.0, double(i))});
    return out;
  }
  std::string WriteCheckpoint(const std::string& tag, int64_t step, double) override {
    const std::string path = dir_ + "/" + tag + ".peer";
    std::ofstream(path) << step << "\n";
    return path;
  }
  void ReadCheckpoint(const std::string& tag, int64_t, double) override {
    const std::string path = dir_ + "/" + tag + ".peer";
    if (!std::ifstream(path)) throw common::InputError("no checkpoint file '" + path + "'");
  }

 private:
  SessionAgreement a_;
  std::string mode_;
  int64_t at_step_;
  int step_ms_;
  bool report_;
  std::string dir_;
};

int ServeRaw(const std::string& endpoint, const std::string& mode, const SessionAgreement& a) {
  Transport t(Transport::Role::kRouterBind, endpoint, TransportConfig{});
  std::cout << "LISTENING " << t.endpoint() << std::endl;
  const uint32_t version = mode == "version2" ? 2 : kProtocolVersion;
  for (;;) {
    Polled p = t.Poll(std::chrono::milliseconds(30000));
    if (p.kind == Polled::Kind::kTimeout) return 6;
    if (p.kind != Polled::Kind::kMessage) continue;
    v1::Envelope req;
    if (!req.ParseFromString(p.payload)) continue;
    v1::Envelope r;
    r.set_protocol_version(version);
    r.set_in_reply_to(req.seq());
    r.set_session_id(77);
    if (req.has_hello()) {
      r.mutable_hello_accept()->set_protocol_version(version);
      r.mutable_hello_accept()->set_session_id(77);
      r.mutable_hello_accept()->set_identity("raw test peer");
    } else if (req.has_step_request()) {
      StepInput in = ReadStepRequest(req.step_request(), a);
      StepOutput out;
      for (size_t k = 0; k < a.components.size(); ++k) {
        if (mode == "missing-load" && a.components[k] == "fuselage") continue;
        Eigen::Vector3d F, M;
        testing::CalcTestLoad(in, k, &F, &M);
        out.loads.push_back(MakeGridNondimLoad(a.components[k], F, M, in.body, a));
      }
      if (mode == "nan") out.loads[1].moment.y() = std::numeric_limits<double>::quiet_NaN();
      *r.mutable_step_reply() = MakeStepReply(in.step_index, out, 1);
      if (mode == "out-of-order") {
        r.clear_step_reply();
        r.mutable_checkpoint_reply()->set_tag("unexpected");
      }
    } else if (req.has_abort() || req.has_shutdown()) {
      return 5;
    } else {
      continue;
    }
    std::string bytes = r.SerializeAsString();
    if (req.has_step_request() && mode == "garbage") bytes = "\xff\xfe this is not protobuf \x01\x02";
    if (req.has_step_request() && mode == "truncated") bytes.resize(bytes.size() / 2);
    t.Send(bytes, p.routing_id);
  }
}

int Serve(const std::map<std::string, std::string>& args) {
  const std::string mode = Get(args, "--mode", "normal");
  const SessionAgreement a = testing::MakeTestAgreement(Get(args, "--hash", "sk-test-hash"),
                                                        std::stod(Get(args, "--dt", "0.01")));
  const std::string endpoint = Get(args, "--endpoint", "tcp://127.0.0.1:*");
  if (mode != "normal" && mode != "hang" && mode != "die") return ServeRaw(endpoint, mode, a);
  ServerConfig cfg;
  cfg.endpoint = endpoint;
  cfg.identity = "coupling_test_peer";
  cfg.capabilities = {"checkpoint", "flow_samples"};
  cfg.agreement = a;
  cfg.hello_timeout_s = std::stod(Get(args, "--hello-timeout-s", "30"));
  cfg.reconnect_grace_s = 0.5;
  cfg.step_execution = Get(args, "--execution", "inline") == "worker" ? StepExecution::kWorkerThread
                                                                      : StepExecution::kInline;
  ServerSession server(cfg);
  std::cout << "LISTENING " << server.endpoint() << std::endl;
  TestHandler h(a, mode, std::stoll(Get(args, "--at-step", "-1")), std::stoi(Get(args, "--step-ms", "0")),
                Get(args, "--report", "1") == "1",
                Get(args, "--dir", "/tmp"));
  return common::ToInt(ToExitCode(server.Run(h)));
}

int Client(const std::map<std::string, std::string>& args) {
  ClientConfig cfg;
  cfg.endpoint = Get(args, "--endpoint", "");
  cfg.identity = "coupling_test_peer client";
  cfg.agreement = testing::MakeTestAgreement(Get(args, "--hash", "sk-test-hash"));
  ClientSession c(cfg);
  c.Connect();
  const int steps = std::stoi(Get(args, "--steps", "3"));
  const int vanish = std::stoi(Get(args, "--vanish-after", "-1"));
  for (int i = 0; i < steps; ++i) {
    if (i == vanish) {
      std::cout << "VANISHING after " << i << " steps" << std::endl;
      std::_Exit(0);  // no destructors: no Abort, no Shutdown, the socket just closes
    }
    c.Step(testing::MakeTestInput(i));
  }
  c.Shutdown();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: coupling_test_peer serve|client [--key value ...]\n");
    return 2;
  }
  try {
    const auto args = ParseArgs(argc, argv);
    if (std::strcmp(argv[1], "serve") == 0) return Serve(args);
    if (std::strcmp(argv[1], "client") == 0) return Client(args);
    std::fprintf(stderr, "coupling_test_peer: unknown command '%s'; use serve or client\n", argv[1]);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coupling_test_peer: %s\n", e.what());
    return 1;
  }
}
