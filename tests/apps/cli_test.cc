// apps/cli: the command-line rules every program shares (strict numbers and lists, choices,
// did-you-mean for unknown options and commands, one exit-code map), on a small CLI11 app.
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "apps/cli/cli.h"
#include "common/error.h"

namespace {

struct Outcome {
  int code{};
  std::string err;
  bool ran{false};
};

struct Program {
  CLI::App app{"test program", "prog"};
  CLI::App* trim{};
  double speed_m_per_s{0.0};
  std::string integrator{"rk4"};
  std::vector<double> speeds_m_per_s{10.0};
  hfm::sim::AzimuthStep azimuth_step{hfm::sim::AzimuthStep::FromDegrees(1.0)};

  Program() {
    app.require_subcommand(1);
    trim = app.add_subcommand("trim", "trim");
    cli::AddNumber(*trim, "--speed-m-per-s", speed_m_per_s, "speed [m/s]",
                   common::Range::Closed(0, 90));
    cli::AddChoice(*trim, "--integrator", integrator, "method", {"rk4", "heun2", "ab2"});
    cli::AddNumberList(*trim, "--schedule-speeds-m-per-s", speeds_m_per_s, "speeds [m/s]",
                       common::Range::Closed(0, 90));
    cli::AddAzimuthStep(*trim, azimuth_step);
  }

  Outcome Run(std::vector<std::string> args,
              common::ExitCode body_code = common::ExitCode::kSuccess) {
    args.insert(args.begin(), "prog");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    std::ostringstream err;
    std::streambuf* old = std::cerr.rdbuf(err.rdbuf());
    Outcome o;
    o.code = cli::Run(app, static_cast<int>(argv.size()), argv.data(), [&] {
      o.ran = true;
      return body_code;
    });
    std::cerr.rdbuf(old);
    o.err = err.str();
    return o;
  }
};

}  // namespace

TEST_CASE("cli: valid options are parsed into typed values and the body's code returned",
          "[cli]") {
  Program p;
  const Outcome o = p.Run({"trim", "--speed-m-per-s", "12.5", "--integrator", "ab2",
                           "--schedule-speeds-m-per-s", "5,10,15.5", "--azimuth-step-deg", "5"},
                          common::ExitCode::kNotConverged);
  CHECK(o.ran);
  CHECK(o.code == 3);
  CHECK(p.speed_m_per_s == 12.5);
  CHECK(p.integrator == "ab2");
  CHECK(p.speeds_m_per_s == std::vector<double>{5.0, 10.0, 15.5});
  CHECK(p.azimuth_step.steps_per_revolution() == 72);
}

TEST_CASE("cli: defaults stay when options are absent; negative numbers are values", "[cli]") {
  Program p;
  cli::AddNumber(*p.trim, "--climb-rate-m-per-s", p.speed_m_per_s, "climb [m/s]",
                 common::Range::Closed(-15, 15));
  const Outcome o = p.Run({"trim", "--climb-rate-m-per-s", "-2.5"});
  CHECK(o.code == 0);
  CHECK(p.speed_m_per_s == -2.5);
  CHECK(p.speeds_m_per_s == std::vector<double>{10.0});
  CHECK(p.integrator == "rk4");
}

TEST_CASE("cli: bad values exit 2 naming the option and the value", "[cli]") {
  using Catch::Matchers::Contains;
  Program p;
  for (const char* bad : {"1abc", "nan", "inf", "0x10", "91", "-1", ""}) {
    const Outcome o = p.Run({"trim", "--speed-m-per-s", bad});
    INFO(o.err);
    CHECK_FALSE(o.ran);
    CHECK(o.code == 2);
    CHECK_THAT(o.err, Contains("prog: error: --speed-m-per-s: '" + std::string(bad) +
                               "': expected a number in [0, 90]"));
  }
  Outcome o = p.Run({"trim", "--integrator", "rk45"});
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Contains("--integrator: 'rk45': expected one of rk4|heun2|ab2; did you mean "
                             "'rk4'?"));
  o = p.Run({"trim", "--schedule-speeds-m-per-s", "5,x,10"});
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Contains("--schedule-speeds-m-per-s: '5,x,10': item 'x' is not a number in "
                             "[0, 90]"));
  for (const char* bad : {"", "5,", ",5", "5,,10", "5,100", "5;10"}) {
    o = p.Run({"trim", "--schedule-speeds-m-per-s", bad});
    INFO(bad << ": " << o.err);
    CHECK(o.code == 2);
    CHECK_THAT(o.err, Contains("--schedule-speeds-m-per-s: '" + std::string(bad) + "'"));
  }
  o = p.Run({"trim", "--azimuth-step-deg", "7"});
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Contains("--azimuth-step-deg") && Contains("7 deg") &&
                        Contains("divides 360 deg"));
}

TEST_CASE("cli: unknown options and commands get a suggestion; exit 2", "[cli]") {
  using Catch::Matchers::Contains;
  Program p;
  Outcome o = p.Run({"trim", "--sped-m-per-s", "3"});
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Contains("--sped-m-per-s") &&
                        Contains("unknown option '--sped-m-per-s'; did you mean "
                                 "'--speed-m-per-s'?") &&
                        Contains("(run with --help for the options)"));
  o = p.Run({"trim", "--integrator=rk4", "--intgrator=ab2"});
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Contains("unknown option '--intgrator'; did you mean '--integrator'?"));
  o = p.Run({"tirm"});
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Contains("unknown command 'tirm'; did you mean 'trim'?"));
  o = p.Run({});
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Contains("A subcommand is required"));
}

TEST_CASE("cli: --help exits 0; exceptions from the body map to 2 and 1", "[cli]") {
  using Catch::Matchers::Contains;
  {
    Program p;
    std::ostringstream out;
    std::streambuf* old = std::cout.rdbuf(out.rdbuf());
    const Outcome o = p.Run({"trim", "--help"});
    std::cout.rdbuf(old);
    CHECK(o.code == 0);
    CHECK_FALSE(o.ran);
    CHECK_THAT(out.str(), Contains("--speed-m-per-s") && Contains("NUMBER in [0, 90]") &&
                              Contains("--schedule-speeds-m-per-s") && Contains("=10"));
  }
  const auto run_throwing = [](auto thrower) {
    Program p;
    std::vector<std::string> args = {"prog", "trim"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    std::ostringstream err;
    std::streambuf* old = std::cerr.rdbuf(err.rdbuf());
    const int code = cli::Run(p.app, 2, argv.data(), [&]() -> common::ExitCode {
      thrower();
      return common::ExitCode::kSuccess;
    });
    std::cerr.rdbuf(old);
    return std::make_pair(code, err.str());
  };
  const auto bad = run_throwing([] { throw common::InputError("a.toml:3: key 'x': bad"); });
  CHECK(bad.first == 2);
  CHECK(bad.second == "prog: error: a.toml:3: key 'x': bad\n");
  const auto other = run_throwing([] { throw std::runtime_error("disk full"); });
  CHECK(other.first == 1);
  CHECK(other.second == "prog: error: disk full\n");
}

TEST_CASE("cli: the exit-code help lists the one map", "[cli]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(cli::ExitCodeHelp(), Contains("Exit codes:") && Contains("0 success") &&
                                      Contains("2 bad input") && Contains("3 not converged") &&
                                      Contains("130 interrupted"));
}
