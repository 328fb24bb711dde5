#include "hfm/io/command_line.h"

#include <catch2/catch.hpp>

#include "support/error_of.h"

#include "common/error.h"

using common::InputError;
using hfm::io::CommandSet;
using hfm::io::ParsedArgs;
using common::Range;
using Catch::Matchers::Contains;

namespace {

using hfm::testing::ErrorOf;

CommandSet MakeHfm() {
  CommandSet hfm("hfm", "Sea King flight mechanics.");
  hfm.Add("trim", "Trim the aircraft at a flight condition.")
      .AddPath("aircraft", "aircraft config file")
      .Required()
      .AddDouble("speed-mps", "true airspeed [m/s]", Range::Closed(0, 100), 0.0)
      .AddInt("max-iterations", "Newton iterations", 1, 1000, 50)
      .AddEnum("inflow", "inflow model", {"uniform", "peters-he"}, "peters-he")
      .AddDouble("climb-rate-mps", "climb rate [m/s], positive up")
      .AddPath("out", "trim result (CSV)", "trim.csv")
      .AddFlag("verbose", "print the Newton iterations");
  hfm.Add("simulate", "Run a time history.")
      .AddDouble("duration-s", "simulated time [s]", Range::Positive())
      .Required()
      .AddPositional("case", "case file")
      .AddPositional("extra", "extra file", false);
  return hfm;
}

}  // namespace

TEST_CASE("command line: options, defaults, '=' form and negative values", "[command_line]") {
  const CommandSet hfm = MakeHfm();
  const ParsedArgs a = hfm.Parse({"trim", "--aircraft", "sea_king.cfg", "--speed-mps=10",
                                  "--climb-rate-mps", "-2.5", "--verbose"});
  CHECK(a.command() == "trim");
  CHECK_FALSE(a.help_requested());
  CHECK(a.GetString("aircraft") == "sea_king.cfg");
  CHECK(a.GetDouble("speed-mps") == 10.0);
  CHECK(a.GetDouble("climb-rate-mps") == -2.5);
  CHECK(a.GetInt("max-iterations") == 50);
  CHECK(a.GetString("inflow") == "peters-he");
  CHECK(a.GetString("out") == "trim.csv");
  CHECK(a.GetFlag("verbose"));

  const ParsedArgs b = hfm.Parse({"trim", "--aircraft", "x.cfg"});
  CHECK(b.GetDouble("speed-mps") == 0.0);
  CHECK_FALSE(b.GetFlag("verbose"));
  CHECK_FALSE(b.GetOptionalDouble("climb-rate-mps"));
  CHECK_THROWS_AS(b.GetDouble("climb-rate-mps"), std::logic_error);  // absent, no default
  CHECK_THROWS_AS(b.GetDouble("speed-kt"), std::logic_error);        // never declared

  const char* argv[] = {"/usr/bin/hfm", "simulate", "--duration-s", "30", "ship.cfg", "--",
                        "-odd-name"};
  const ParsedArgs c = hfm.Parse(7, argv);
  CHECK(c.command() == "simulate");
  CHECK(c.GetDouble("duration-s") == 30.0);
  CHECK(c.GetString("case") == "ship.cfg");
  CHECK(c.GetString("extra") == "-odd-name");
  CHECK(c.positionals() == std::vector<std::string>{"ship.cfg", "-odd-name"});
}

TEST_CASE("command line: --help gives the usage of the command or of the program",
          "[command_line]") {
  const CommandSet hfm = MakeHfm();
  const ParsedArgs a = hfm.Parse({"trim", "--speed-mps", "oops", "--help"});
  REQUIRE(a.help_requested());
  const std::string& usage = a.help_text();
  CHECK_THAT(usage, Contains("usage: hfm trim [options]\n"));
  CHECK_THAT(usage, Contains("Trim the aircraft at a flight condition."));
  CHECK_THAT(usage, Contains("--aircraft PATH"));
  CHECK_THAT(usage, Contains("aircraft config file (required)"));
  CHECK_THAT(usage, Contains("  --speed-mps NUMBER  ") &&
                        Contains("  true airspeed [m/s]; in [0, 100] (default: 0)\n"));
  CHECK_THAT(usage, Contains("one of 'uniform' or 'peters-he' (default: peters-he)"));
  CHECK_THAT(usage, Contains("-h, --help"));
  CHECK_THAT(hfm.Parse({"simulate", "-h"}).help_text(),
             Contains("usage: hfm simulate [options] <case> [<extra>]") &&
                 Contains("arguments:\n  case "));
  const ParsedArgs top = hfm.Parse({"--help"});
  CHECK(top.help_requested());
  CHECK_THAT(top.help_text(), Contains("usage: hfm <command> [options]") &&
                                  Contains("  trim      Trim the aircraft") &&
                                  Contains("  simulate  Run a time history."));
}

TEST_CASE("command line: errors name the option, the value and what was expected",
          "[command_line]") {
  const CommandSet hfm = MakeHfm();
  auto parse = [&](std::vector<std::string> args) { return ErrorOf([&] { hfm.Parse(args); }); };
  CHECK(parse({"trim", "--aircraft", "a.cfg", "--sped-mps", "3"}) ==
        "hfm trim: unknown option '--sped-mps'; did you mean '--speed-mps'? (see 'hfm trim "
        "--help')");
  CHECK(parse({"trim", "--aircraft", "a.cfg", "--speed-mps", "fast"}) ==
        "hfm trim: --speed-mps 'fast': expected a number in [0, 100] (see 'hfm trim --help')");
  CHECK(parse({"trim", "--aircraft", "a.cfg", "--speed-mps", "120"}) ==
        "hfm trim: --speed-mps '120': expected a number in [0, 100] (see 'hfm trim --help')");
  CHECK(parse({"trim", "--aircraft", "a.cfg", "--max-iterations", "2.5"}) ==
        "hfm trim: --max-iterations '2.5': expected an integer in [1, 1000] (see 'hfm trim "
        "--help')");
  CHECK(parse({"trim", "--aircraft", "a.cfg", "--inflow", "peters_he"}) ==
        "hfm trim: --inflow 'peters_he': expected one of 'uniform' or 'peters-he'; did you "
        "mean 'peters-he'? (see 'hfm trim --help')");
  CHECK(parse({"trim"}) == "hfm trim: missing required option --aircraft (aircraft config "
                           "file) (see 'hfm trim --help')");
  CHECK(parse({"trim", "--aircraft"}) ==
        "hfm trim: --aircraft needs a value: a path (see 'hfm trim --help')");
  CHECK(parse({"trim", "--aircraft", "a", "--aircraft", "b"}) ==
        "hfm trim: option --aircraft given twice (see 'hfm trim --help')");
  CHECK(parse({"trim", "--aircraft", "a", "--verbose=yes"}) ==
        "hfm trim: --verbose is a flag and takes no value (got '=yes') (see 'hfm trim --help')");
  CHECK(parse({"trim", "--aircraft", "a", "extra"}) ==
        "hfm trim: unexpected argument 'extra'; this command takes no positional arguments "
        "(see 'hfm trim --help')");
  CHECK(parse({"trim", "-aircraft", "a"}) ==
        "hfm trim: unknown option '-aircraft'; options start with '--'; did you mean "
        "'--aircraft'? (see 'hfm trim --help')");
  CHECK(parse({"simulate", "--duration-s", "1"}) ==
        "hfm simulate: missing argument <case> (case file) (see 'hfm simulate --help')");
  CHECK(parse({"simulate", "--duration-s", "0", "c"}) ==
        "hfm simulate: --duration-s '0': expected a number in (0, inf) (see 'hfm simulate "
        "--help')");
  CHECK(parse({"trmi"}) == "hfm: unknown command 'trmi'; did you mean 'trim'?; commands: "
                           "trim, simulate (see 'hfm --help')");
  CHECK(parse({}) == "hfm: missing command; expected one of: trim, simulate (see 'hfm --help')");
  CHECK_THAT(parse({"--speed-mps", "3"}), Contains("hfm: expected a command before "
                                                   "'--speed-mps'"));
}

TEST_CASE("command line: declaration mistakes are logic errors", "[command_line]") {
  CommandSet hfm("hfm", "");
  auto& trim = hfm.Add("trim", "");
  trim.AddDouble("speed-mps", "");
  CHECK_THROWS_AS(trim.AddDouble("speed-mps", ""), std::logic_error);
  CHECK_THROWS_AS(trim.AddDouble("Speed", ""), std::logic_error);
  CHECK_THROWS_AS(trim.AddDouble("x-m", "", Range::Positive(), -1.0), std::logic_error);
  CHECK_THROWS_AS(trim.AddFlag("quiet", "").Required(), std::logic_error);
  CHECK_THROWS_AS(hfm.Add("trim", ""), std::logic_error);
}
