#include "apps/cli/cli.h"

#include <exception>
#include <iostream>
#include <optional>

#include "common/error.h"
#include "common/text.h"

namespace cli {

CLI::Validator Number(const common::Range& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        const std::optional<double> value = common::ParseFiniteDouble(text);
        if (!value || !range.Contains(*value))
          return "'" + common::Abbreviate(text) + "': expected " + range.Describe();
        return {};
      },
      range.is_unbounded() ? "NUMBER" : "NUMBER in " + range.ToString());
}

CLI::Validator Integer(long long min, long long max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        const auto value = common::ParseInt64(text);
        if (!value || *value < min || *value > max)
          return "'" + common::Abbreviate(text) + "': expected an integer in [" +
                 std::to_string(min) + ", " + std::to_string(max) + "]";
        return {};
      },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

CLI::Option* AddNumber(CLI::App& app, const std::string& name, double& target,
                       const std::string& description, const common::Range& range) {
  return app.add_option(name, target, description)->check(Number(range))->capture_default_str();
}

CLI::Option* AddInteger(CLI::App& app, const std::string& name, int& target,
                        const std::string& description, int min, int max) {
  return app.add_option(name, target, description)->check(Integer(min, max))->capture_default_str();
}

CLI::Option* AddAzimuthStep(CLI::App& app, hfm::sim::AzimuthStep& target) {
  auto* option = app.add_option_function<std::string>(
      "--azimuth-step-deg",
      [&target](const std::string& text) {
        const std::optional<double> deg = common::ParseFiniteDouble(text);
        if (!deg)
          throw CLI::ValidationError("--azimuth-step-deg", "'" + common::Abbreviate(text) +
                                                               "': expected " +
                                                               hfm::sim::AzimuthStep::Describe());
        try {
          target = hfm::sim::AzimuthStep::FromDegrees(*deg);
        } catch (const common::InputError& e) {
          throw CLI::ValidationError("--azimuth-step-deg", e.what());
        }
      },
      "main-rotor azimuth per time step [deg] (seed Table 2): " +
          hfm::sim::AzimuthStep::Describe());
  option->default_str(common::FormatDouble(target.deg()));
  return option;
}

std::string ExitCodeHelp() {
  using common::ExitCode;
  std::string text = "Exit codes:";
  for (ExitCode code : {ExitCode::kSuccess, ExitCode::kFailure, ExitCode::kBadInput,
                        ExitCode::kNotConverged, ExitCode::kPeerRefused, ExitCode::kPeerLost,
                        ExitCode::kNoPeer, ExitCode::kInterrupted})
    text += std::string("\n  ") + common::Describe(code);
  return text;
}

int Run(CLI::App& app, int argc, char** argv, const std::function<common::ExitCode()>& body) {
  const std::string program = app.get_name().empty() ? std::string(argv[0]) : app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << program << ": error: " << e.what() << "\n(run with --help for the options)\n";
    return common::ToInt(common::ExitCode::kBadInput);
  }
  try {
    return common::ToInt(body());
  } catch (const common::InputError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return common::ToInt(common::ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return common::ToInt(common::ExitCode::kFailure);
  }
}

}  // namespace cli
