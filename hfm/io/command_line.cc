#include "hfm/io/command_line.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "common/error.h"
#include "common/text.h"

namespace hfm::io {

namespace {

bool IsOptionName(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-';
  });
}

std::string JoinQuoted(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? " or " : ", ";
    out += "'" + items[i] + "'";
  }
  return out;
}

std::string Columns(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.first.size());
  std::string out;
  for (const auto& r : rows)
    out += "  " + r.first + std::string(width - r.first.size() + 2, ' ') + r.second + "\n";
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
const std::string* ParsedArgs::Lookup(const std::string& name) const {
  if (std::find(declared_.begin(), declared_.end(), name) == declared_.end())
    throw std::logic_error("ParsedArgs: no option or argument named '" + name +
                           "' was declared" + (command_.empty() ? "" : " for '" + command_ + "'"));
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

bool ParsedArgs::Has(const std::string& name) const { return Lookup(name) != nullptr; }

std::optional<std::string> ParsedArgs::GetOptionalString(const std::string& name) const {
  if (const std::string* v = Lookup(name)) return *v;
  return std::nullopt;
}

std::string ParsedArgs::GetString(const std::string& name) const {
  if (const std::string* v = Lookup(name)) return *v;
  throw std::logic_error("ParsedArgs: '" + name +
                         "' was not given and has no default; use GetOptional...() or Has()");
}

std::optional<double> ParsedArgs::GetOptionalDouble(const std::string& name) const {
  const std::string* v = Lookup(name);
  if (!v) return std::nullopt;
  const auto x = common::ParseFiniteDouble(*v);
  if (!x) throw std::logic_error("ParsedArgs: '" + name + "' is not a number option");
  return *x;
}

double ParsedArgs::GetDouble(const std::string& name) const {
  const auto x = GetOptionalDouble(name);
  if (!x)
    throw std::logic_error("ParsedArgs: '" + name +
                           "' was not given and has no default; use GetOptionalDouble() or Has()");
  return *x;
}

std::optional<int> ParsedArgs::GetOptionalInt(const std::string& name) const {
  const std::string* v = Lookup(name);
  if (!v) return std::nullopt;
  const auto x = common::ParseInt64(*v);
  if (!x) throw std::logic_error("ParsedArgs: '" + name + "' is not an integer option");
  return static_cast<int>(*x);
}

int ParsedArgs::GetInt(const std::string& name) const {
  const auto x = GetOptionalInt(name);
  if (!x)
    throw std::logic_error("ParsedArgs: '" + name +
                           "' was not given and has no default; use GetOptionalInt() or Has()");
  return *x;
}

bool ParsedArgs::GetFlag(const std::string& name) const { return Lookup(name) != nullptr; }

// ---------------------------------------------------------------------------------------------
Command::Command(std::string usage_name, std::string summary)
    : usage_name_(std::move(usage_name)), summary_(std::move(summary)) {}

Command& Command::AddOption(Option option) {
  if (!IsOptionName(option.name) || option.name == "help")
    throw std::logic_error("Command '" + usage_name_ + "': invalid option name '" + option.name +
                           "' (lower-case letters, digits and '-'; not 'help')");
  const bool taken =
      std::any_of(options_.begin(), options_.end(), [&](const Option& o) { return o.name == option.name; }) ||
      std::any_of(positionals_.begin(), positionals_.end(),
                  [&](const Positional& p) { return p.name == option.name; });
  if (taken)
    throw std::logic_error("Command '" + usage_name_ + "': option '" + option.name +
                           "' declared twice");
  options_.push_back(std::move(option));
  return *this;
}

Command& Command::AddString(const std::string& name, const std::string& help,
                            std::optional<std::string> default_value) {
  return AddOption({name, Type::kString, help, {}, 0, 0, {}, std::move(default_value), false});
}

Command& Command::AddPath(const std::string& name, const std::string& help,
                          std::optional<std::string> default_value) {
  return AddOption({name, Type::kPath, help, {}, 0, 0, {}, std::move(default_value), false});
}

Command& Command::AddDouble(const std::string& name, const std::string& help, const common::Range& range,
                            std::optional<double> default_value) {
  if (default_value && !range.Contains(*default_value))
    throw std::logic_error("Command '" + usage_name_ + "': default of --" + name +
                           " is outside " + range.ToString());
  std::optional<std::string> text;
  if (default_value) text = common::FormatDouble(*default_value);
  return AddOption({name, Type::kDouble, help, range, 0, 0, {}, text, false});
}

Command& Command::AddInt(const std::string& name, const std::string& help, int min, int max,
                         std::optional<int> default_value) {
  if (default_value && (*default_value < min || *default_value > max))
    throw std::logic_error("Command '" + usage_name_ + "': default of --" + name +
                           " is outside [" + std::to_string(min) + ", " + std::to_string(max) +
                           "]");
  std::optional<std::string> text;
  if (default_value) text = std::to_string(*default_value);
  return AddOption({name, Type::kInt, help, {}, min, max, {}, text, false});
}

Command& Command::AddEnum(const std::string& name, const std::string& help,
                          std::vector<std::string> allowed,
                          std::optional<std::string> default_value) {
  if (default_value && std::find(allowed.begin(), allowed.end(), *default_value) == allowed.end())
    throw std::logic_error("Command '" + usage_name_ + "': default of --" + name +
                           " is not one of the allowed values");
  return AddOption({name, Type::kEnum, help, {}, 0, 0, std::move(allowed),
                    std::move(default_value), false});
}

Command& Command::AddFlag(const std::string& name, const std::string& help) {
  return AddOption({name, Type::kFlag, help, {}, 0, 0, {}, std::nullopt, false});
}

Command& Command::Required() {
  if (options_.empty() || options_.back().type == Type::kFlag || options_.back().default_text)
    throw std::logic_error("Command '" + usage_name_ +
                           "': Required() must follow an option without a default (not a flag)");
  options_.back().required = true;
  return *this;
}

Command& Command::AddPositional(const std::string& name, const std::string& help, bool required) {
  if (!IsOptionName(name))
    throw std::logic_error("Command '" + usage_name_ + "': invalid argument name '" + name + "'");
  if (required && !positionals_.empty() && !positionals_.back().required)
    throw std::logic_error("Command '" + usage_name_ +
                           "': a required positional argument cannot follow an optional one");
  for (const auto& o : options_)
    if (o.name == name)
      throw std::logic_error("Command '" + usage_name_ + "': '" + name + "' declared twice");
  positionals_.push_back({name, help, required});
  return *this;
}

std::string Command::Expected(const Option& o) const {
  switch (o.type) {
    case Type::kString: return "a value";
    case Type::kPath: return "a path";
    case Type::kDouble: return o.range.Describe();
    case Type::kInt:
      return "an integer in [" + std::to_string(o.int_min) + ", " + std::to_string(o.int_max) + "]";
    case Type::kEnum: return "one of " + JoinQuoted(o.allowed);
    case Type::kFlag: return "no value";
  }
  return {};
}

void Command::Fail(const std::string& message) const {
  throw common::InputError(usage_name_ + ": " + message + " (see '" + usage_name_ + " --help')");
}

void Command::CheckValue(const Option& o, const std::string& value) const {
  bool ok = true;
  std::string hint;
  switch (o.type) {
    case Type::kString:
    case Type::kPath: ok = !value.empty(); break;
    case Type::kDouble: {
      const auto x = common::ParseFiniteDouble(value);
      ok = x && o.range.Contains(*x);
      break;
    }
    case Type::kInt: {
      const auto x = common::ParseInt64(value);
      ok = x && *x >= o.int_min && *x <= o.int_max;
      break;
    }
    case Type::kEnum:
      ok = std::find(o.allowed.begin(), o.allowed.end(), value) != o.allowed.end();
      if (!ok) hint = common::DidYouMean(value, o.allowed);
      break;
    case Type::kFlag: break;
  }
  if (!ok) Fail("--" + o.name + " '" + value + "': expected " + Expected(o) + hint);
}

std::string Command::Usage() const {
  std::string line = "usage: " + usage_name_ + " [options]";
  for (const auto& p : positionals_) line += p.required ? " <" + p.name + ">" : " [<" + p.name + ">]";
  std::string out = line + "\n";
  if (!summary_.empty()) out += "\n" + summary_ + "\n";
  std::vector<std::pair<std::string, std::string>> rows;
  for (const auto& o : options_) {
    std::string left = "--" + o.name;
    switch (o.type) {
      case Type::kString: left += " VALUE"; break;
      case Type::kPath: left += " PATH"; break;
      case Type::kDouble: left += " NUMBER"; break;
      case Type::kInt: left += " N"; break;
      case Type::kEnum: left += " NAME"; break;
      case Type::kFlag: break;
    }
    std::string right = o.help;
    if (o.type == Type::kDouble && !o.range.is_unbounded()) right += "; in " + o.range.ToString();
    if (o.type == Type::kInt)
      right += "; in [" + std::to_string(o.int_min) + ", " + std::to_string(o.int_max) + "]";
    if (o.type == Type::kEnum) right += "; " + Expected(o);
    if (o.required) right += " (required)";
    if (o.default_text) right += " (default: " + *o.default_text + ")";
    rows.emplace_back(left, right);
  }
  rows.emplace_back("-h, --help", "show this help and exit");
  out += "\noptions:\n" + Columns(rows);
  if (!positionals_.empty()) {
    rows.clear();
    for (const auto& p : positionals_)
      rows.emplace_back(p.name, p.help + (p.required ? "" : " (optional)"));
    out += "\narguments:\n" + Columns(rows);
  }
  return out;
}

ParsedArgs Command::Parse(const std::vector<std::string>& args) const {
  ParsedArgs out;
  for (const auto& o : options_) out.declared_.push_back(o.name);
  for (const auto& p : positionals_) out.declared_.push_back(p.name);
  for (const std::string& a : args) {
    if (a == "--") break;
    if (a == "-h" || a == "--help") {
      out.help_requested_ = true;
      out.help_text_ = Usage();
      return out;
    }
  }
  std::vector<std::string> names;
  for (const auto& o : options_) names.push_back(o.name);
  std::set<std::string> given;
  bool options_done = false;
  std::size_t next_positional = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (!options_done && a == "--") {
      options_done = true;
      continue;
    }
    if (!options_done && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::optional<std::string> value;
      if (const auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      const auto it = std::find_if(options_.begin(), options_.end(),
                                   [&](const Option& o) { return o.name == name; });
      if (it == options_.end()) {
        std::string hint = common::DidYouMean(name, names, "'--", "'");
        Fail("unknown option '--" + name + "'" + hint);
      }
      const Option& o = *it;
      if (!given.insert(name).second) Fail("option --" + name + " given twice");
      if (o.type == Type::kFlag) {
        if (value) Fail("--" + name + " is a flag and takes no value (got '=" + *value + "')");
        out.values_[name] = "true";
        continue;
      }
      if (!value) {
        if (i + 1 >= args.size()) Fail("--" + name + " needs a value: " + Expected(o));
        value = args[++i];
      }
      CheckValue(o, *value);
      out.values_[name] = *value;
      continue;
    }
    if (!options_done && a.size() > 1 && a[0] == '-' && !common::ParseFiniteDouble(a)) {
      Fail("unknown option '" + a + "'; options start with '--'" +
           common::DidYouMean(a.substr(1), names, "'--", "'"));
    }
    if (next_positional >= positionals_.size()) {
      Fail("unexpected argument '" + a + "'" +
           (positionals_.empty() ? std::string("; this command takes no positional arguments")
                                 : std::string()));
    }
    out.values_[positionals_[next_positional].name] = a;
    out.positionals_.push_back(a);
    ++next_positional;
  }
  for (const auto& o : options_) {
    if (o.required && !given.count(o.name))
      Fail("missing required option --" + o.name + " (" + o.help + ")");
    if (o.default_text && !given.count(o.name)) out.values_[o.name] = *o.default_text;
  }
  for (std::size_t k = next_positional; k < positionals_.size(); ++k)
    if (positionals_[k].required)
      Fail("missing argument <" + positionals_[k].name + "> (" + positionals_[k].help + ")");
  return out;
}

// ---------------------------------------------------------------------------------------------
CommandSet::CommandSet(std::string program, std::string description)
    : program_(std::move(program)), description_(std::move(description)) {}

Command& CommandSet::Add(const std::string& name, const std::string& summary) {
  if (!IsOptionName(name) || std::find(names_.begin(), names_.end(), name) != names_.end())
    throw std::logic_error("CommandSet '" + program_ + "': invalid or duplicate command '" + name +
                           "'");
  names_.push_back(name);
  commands_.push_back(std::make_unique<Command>(program_ + " " + name, summary));
  return *commands_.back();
}

std::string CommandSet::Usage() const {
  std::string out = "usage: " + program_ + " <command> [options]\n";
  if (!description_.empty()) out += "\n" + description_ + "\n";
  std::vector<std::pair<std::string, std::string>> rows;
  for (std::size_t i = 0; i < names_.size(); ++i) rows.emplace_back(names_[i], commands_[i]->summary());
  out += "\ncommands:\n" + Columns(rows);
  out += "\nRun '" + program_ + " <command> --help' for the options of a command.\n";
  return out;
}

ParsedArgs CommandSet::Parse(int argc, const char* const argv[]) const {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return Parse(args);
}

ParsedArgs CommandSet::Parse(const std::vector<std::string>& args) const {
  std::string commands;
  for (const auto& n : names_) commands += (commands.empty() ? "" : ", ") + n;
  const std::string see = " (see '" + program_ + " --help')";
  if (args.empty())
    throw common::InputError(program_ + ": missing command; expected one of: " + commands + see);
  const std::string& first = args[0];
  if (first == "-h" || first == "--help" || first == "help") {
    ParsedArgs out;
    out.help_requested_ = true;
    out.help_text_ = Usage();
    return out;
  }
  const auto it = std::find(names_.begin(), names_.end(), first);
  if (it == names_.end()) {
    const std::string what = first.rfind("-", 0) == 0 ? "expected a command before '" + first + "'"
                                                      : "unknown command '" + first + "'";
    throw common::InputError(program_ + ": " + what + common::DidYouMean(first, names_) +
                     "; commands: " + commands + see);
  }
  const Command& command = *commands_[static_cast<std::size_t>(it - names_.begin())];
  ParsedArgs out = command.Parse(std::vector<std::string>(args.begin() + 1, args.end()));
  out.command_ = first;
  return out;
}

}  // namespace hfm::io
