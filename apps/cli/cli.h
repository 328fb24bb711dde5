// Command-line handling shared by every program (CLI11): strict, range-checked numbers with
// the unit in the option name, the one azimuth-step option, and one way to run a program's
// body so that every program maps errors to the same exit codes (common/exit_codes.h).
//
//   CLI::App app{"hfm: helicopter flight mechanics"};
//   double speed_m_per_s = 0.0;
//   cli::AddNumber(app, "--speed-m-per-s", speed_m_per_s, "true airspeed [m/s]",
//                  common::Range::Closed(0, 100));
//   return cli::Run(app, argc, argv, [&] { ...; return common::ExitCode::kSuccess; });
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/exit_codes.h"
#include "common/range.h"
#include "hfm/sim/azimuth_step.h"

namespace cli {

/// A validator that accepts only a finite decimal number (common::ParseFiniteDouble: no
/// "nan", "inf", hex or trailing characters such as "1abc") within `range`.
CLI::Validator Number(const common::Range& range = common::Range::Any());
/// A validator for a decimal integer in [min, max].
CLI::Validator Integer(long long min, long long max);
/// option->check(Number(range)) with the range as its --help type ("NUMBER in (0, 50]").
CLI::Option* CheckNumber(CLI::Option* option, const common::Range& range = common::Range::Any());
/// option->check(Integer(min, max)) with the range as its --help type ("INT in [0, 10]").
CLI::Option* CheckInteger(CLI::Option* option, long long min, long long max);

/// Adds a double option checked by Number(range); the default (if the option is not given)
/// is the value `target` holds and is shown in --help.
CLI::Option* AddNumber(CLI::App& app, const std::string& name, double& target,
                       const std::string& description,
                       const common::Range& range = common::Range::Any());
/// Adds an int option checked by Integer(min, max).
CLI::Option* AddInteger(CLI::App& app, const std::string& name, int& target,
                        const std::string& description, int min, int max);

/// Adds a string option that accepts exactly one of `choices` (e.g. --integrator rk4|heun2|ab2);
/// anything else is refused with the list and the closest choice ("did you mean 'rk4'?").
CLI::Option* AddChoice(CLI::App& app, const std::string& name, std::string& target,
                       const std::string& description, const std::vector<std::string>& choices);

/// Adds an option holding a comma-separated list of numbers ("5,10,15"), each checked like
/// Number(range); an empty list, an empty item ("5,,10") or a bad item is refused naming the
/// item. The default (the list `target` holds) is shown in --help.
CLI::Option* AddNumberList(CLI::App& app, const std::string& name, std::vector<double>& target,
                           const std::string& description,
                           const common::Range& range = common::Range::Any());

/// Adds --azimuth-step-deg, the main-rotor azimuth per time step (seed Table 2), validated by
/// hfm::sim::AzimuthStep (one allowed range for trim, simulation, linearisation and coupling).
CLI::Option* AddAzimuthStep(CLI::App& app, hfm::sim::AzimuthStep& target);

/// Parses argv into `app` and runs `body`. Returns the process exit status:
///   --help: the help text on stdout, 0;  a bad command line: the message and a hint on
///   stderr, 2 (ExitCode::kBadInput);  common::InputError from the body: "<program>: error:
///   <message>", 2;  with a bad command line, each unknown option (or command) is named with
///   the closest known one of the (sub)command ("did you mean '--speed-m-per-s'?");  any other exception: "<program>: error: <message>", 1;  otherwise the
///   body's ExitCode.
int Run(CLI::App& app, int argc, char** argv, const std::function<common::ExitCode()>& body);

/// The exit-code table for --help footers.
std::string ExitCodeHelp();

}  // namespace cli
