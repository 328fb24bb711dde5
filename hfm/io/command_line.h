// Subcommand-style command lines for the programs:
//
//   hfm trim --aircraft sea_king.cfg --speed-mps 10 --out trim.csv
//
//   CommandSet hfm("hfm", "Sea King flight mechanics");
//   hfm.Add("trim", "Trim the aircraft at a flight condition")
//       .AddPath("aircraft", "aircraft config file").Required()
//       .AddDouble("speed-mps", "true airspeed [m/s]", common::Range::Closed(0, 100), 0.0)
//       .AddPath("out", "trim result (CSV)", "trim.csv");
//   const ParsedArgs args = hfm.Parse(argc, argv);
//   if (args.help_requested()) { std::cout << args.help_text(); return 0; }
//   if (args.command() == "trim") RunTrim(args.GetString("aircraft"), args.GetDouble("speed-mps"));
//
// Options are "--name value" or "--name=value"; a value may start with '-' ("--z-m -3").
// Flags take no value. "--" ends the options. "-h"/"--help" anywhere asks for help. Option names
// carry their unit like config keys do (--speed-mps, --duration-s).
//
// Errors are common::InputError naming the program, the option, the value and what was expected,
// with "did you mean" for unknown options and commands; main() prints e.what() and exits 2.
// Declaring the same option twice, or asking for an undeclared one, is std::logic_error.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/range.h"

namespace hfm::io {

/// The result of parsing: which command, the option values (given or defaulted), positional
/// arguments, or a request for help with its text.
class ParsedArgs {
 public:
  /// The subcommand ("trim"); empty for a single Command parsed on its own.
  const std::string& command() const { return command_; }
  bool help_requested() const { return help_requested_; }
  /// Usage text of the command (or of the whole set) when help was requested.
  const std::string& help_text() const { return help_text_; }

  /// True if the option was given or has a default; flags: true if given.
  bool Has(const std::string& name) const;
  std::string GetString(const std::string& name) const;  ///< also paths and enums
  double GetDouble(const std::string& name) const;
  int GetInt(const std::string& name) const;
  bool GetFlag(const std::string& name) const;
  std::optional<std::string> GetOptionalString(const std::string& name) const;
  std::optional<double> GetOptionalDouble(const std::string& name) const;
  std::optional<int> GetOptionalInt(const std::string& name) const;
  /// Positional arguments by declared name (GetOptionalString works for them too).
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  friend class Command;
  friend class CommandSet;
  const std::string* Lookup(const std::string& name) const;  // logic_error if undeclared

  std::string command_;
  bool help_requested_ = false;
  std::string help_text_;
  std::vector<std::string> declared_;
  std::map<std::string, std::string> values_;  // option or positional name -> text
  std::vector<std::string> positionals_;
};

class Command {
 public:
  /// `usage_name` is what the usage line shows, e.g. "hfm trim".
  Command(std::string usage_name, std::string summary);

  // Option names are given without "--": lower-case letters, digits and '-'.
  Command& AddString(const std::string& name, const std::string& help,
                     std::optional<std::string> default_value = std::nullopt);
  /// Like AddString; shown as PATH in the usage.
  Command& AddPath(const std::string& name, const std::string& help,
                   std::optional<std::string> default_value = std::nullopt);
  Command& AddDouble(const std::string& name, const std::string& help,
                     const common::Range& range = common::Range::Any(),
                     std::optional<double> default_value = std::nullopt);
  Command& AddInt(const std::string& name, const std::string& help, int min, int max,
                  std::optional<int> default_value = std::nullopt);
  Command& AddEnum(const std::string& name, const std::string& help,
                   std::vector<std::string> allowed,
                   std::optional<std::string> default_value = std::nullopt);
  /// A switch without a value; false unless given.
  Command& AddFlag(const std::string& name, const std::string& help);
  /// Marks the option added last as required (an error if missing from the command line).
  Command& Required();
  /// A positional argument, in declaration order; required ones must come first.
  Command& AddPositional(const std::string& name, const std::string& help, bool required = true);

  const std::string& usage_name() const { return usage_name_; }
  const std::string& summary() const { return summary_; }
  /// The --help text.
  std::string Usage() const;
  /// Parses the arguments that follow the command name.
  ParsedArgs Parse(const std::vector<std::string>& args) const;

 private:
  enum class Type { kString, kPath, kDouble, kInt, kEnum, kFlag };
  struct Option {
    std::string name;
    Type type = Type::kString;
    std::string help;
    common::Range range;
    int int_min = 0;
    int int_max = 0;
    std::vector<std::string> allowed;
    std::optional<std::string> default_text;
    bool required = false;
  };
  struct Positional {
    std::string name;
    std::string help;
    bool required = true;
  };
  Command& AddOption(Option option);
  std::string Expected(const Option& option) const;
  void CheckValue(const Option& option, const std::string& value) const;
  [[noreturn]] void Fail(const std::string& message) const;

  std::string usage_name_;
  std::string summary_;
  std::vector<Option> options_;
  std::vector<Positional> positionals_;
};

/// A program with subcommands: "hfm <command> [options]".
class CommandSet {
 public:
  CommandSet(std::string program, std::string description);
  /// Adds a subcommand; the reference stays valid as more are added.
  Command& Add(const std::string& name, const std::string& summary);
  /// The program-level --help text, listing the commands.
  std::string Usage() const;
  /// argv[0] is the program path and is skipped.
  ParsedArgs Parse(int argc, const char* const argv[]) const;
  /// Arguments without the program name: {"trim", "--speed-mps", "10"}.
  ParsedArgs Parse(const std::vector<std::string>& args) const;

 private:
  std::string program_;
  std::string description_;
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<Command>> commands_;
};

}  // namespace hfm::io
