// The project's typed config format (aircraft files, hmb case files, trajectories, gains).
//
//   # comment to end of line (also after values)
//   [rotor.main]                      # section; dotted names allowed
//   radius_m = 9.4488                 # number (finite only; "nan"/"inf" rejected)
//   p_BH_B_m = [0.31, 0.0, -2.58]     # list
//   name = "Sea King"                 # quoted string (escapes \" \\ \n \t), or a bare word
//   aerofoil = data/naca0012.csv      # bare word: no spaces, quotes, brackets, '#', ',' or '='
//   teetering = false                 # true / false
//   A = [[1, 2],                      # nested lists (matrices); a list may span lines
//        [3, 4]]
//
// Keys are [A-Za-z_][A-Za-z0-9_]*, section names are such identifiers joined by '.'; every key
// belongs to a section. Duplicate keys or sections are errors.
//
// Usage: parse once at the edge, read every value through a typed getter that validates it,
// then call CheckAllConsumed() so that a misspelt or unknown key is an error, not silently
// ignored:
//
//   const auto doc = ConfigDocument::ParseFile(path);
//   const auto& rotor = doc.Section("rotor.main");
//   cfg.radius = rotor.GetDouble("radius_m", Range::OpenClosed(0, 50));
//   ...
//   doc.CheckAllConsumed();
//
// Errors are InputError; every message starts with "file:line: " and names the section,
// the key, the value and what was expected, e.g.
//   sea_king.cfg:12: [rotor.main] radius_m = -3: expected a number in (0, 50]
// The getters are const: the record of what has been read is bookkeeping, not content.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/error.h"
#include "common/range.h"

namespace common {

/// One parsed value: a scalar (number or bare word), a quoted string, or a list of values.
struct ConfigValue {
  enum class Kind { kNumber, kWord, kString, kList };
  Kind kind = Kind::kWord;
  std::string text;                ///< Token text (kNumber, kWord) or unescaped string (kString).
  std::vector<ConfigValue> items;  ///< Elements (kList).

  /// The value as it would be written in a file, e.g. `[1, 2]`, `"a b"`.
  std::string ToText() const;
};

class ConfigSection {
 public:
  const std::string& name() const { return name_; }
  /// Line of the section header [name].
  int line() const { return line_; }
  /// The name of the file (or string) the section was read from.
  const std::string& source_name() const { return source_name_; }

  /// True if the section has `key`. Does not mark it read.
  bool Has(const std::string& key) const;
  /// The keys in file order. Does not mark them read.
  std::vector<std::string> Keys() const;

  /// A finite number within `range`.
  double GetDouble(const std::string& key, const Range& range = Range::Any()) const;
  std::optional<double> GetOptionalDouble(const std::string& key,
                                          const Range& range = Range::Any()) const;
  /// An integer (no fraction, no exponent) in [min, max].
  int GetInt(const std::string& key, int min, int max) const;
  std::optional<int> GetOptionalInt(const std::string& key, int min, int max) const;
  /// `true` or `false`.
  bool GetBool(const std::string& key) const;
  std::optional<bool> GetOptionalBool(const std::string& key) const;
  /// A quoted string or a bare word (a number is accepted as its text).
  std::string GetString(const std::string& key) const;
  std::optional<std::string> GetOptionalString(const std::string& key) const;
  /// One of `allowed` (quoted or bare); the error lists them.
  std::string GetEnum(const std::string& key, const std::vector<std::string>& allowed) const;
  std::optional<std::string> GetOptionalEnum(const std::string& key,
                                             const std::vector<std::string>& allowed) const;
  /// A string naming a file, resolved relative to the folder of the config file.
  std::string GetPath(const std::string& key) const;
  /// A list of exactly three numbers, each within `range`.
  Eigen::Vector3d GetVector3(const std::string& key, const Range& range = Range::Any()) const;
  /// A list of numbers within `range`; of exactly `size` entries if given.
  std::vector<double> GetDoubleList(const std::string& key,
                                    std::optional<std::size_t> size = std::nullopt,
                                    const Range& range = Range::Any()) const;
  /// A list of strings or bare words; of exactly `size` entries if given.
  std::vector<std::string> GetStringList(const std::string& key,
                                         std::optional<std::size_t> size = std::nullopt) const;
  /// A list of rows, each a list of numbers: [[1, 2], [3, 4]] is 2x2. `rows`/`cols` of -1
  /// accept any size. `[]` is a matrix with no rows (valid only if rows is 0 or -1).
  Eigen::MatrixXd GetMatrix(const std::string& key, int rows = -1, int cols = -1) const;

  /// The raw parsed value (marks the key read); for formats the typed getters do not cover.
  const ConfigValue& GetValue(const std::string& key) const;

  /// An error about `key` for cross-key checks in Validate():
  ///   "file:line: [section] key = value: <message>". Throw it: `throw s.MakeError(...)`.
  InputError MakeError(const std::string& key, const std::string& message) const;
  /// An error about the section as a whole: "file:line: [section] <message>".
  InputError MakeSectionError(const std::string& message) const;

 private:
  friend class ConfigDocument;
  struct Entry {
    std::string key;
    ConfigValue value;
    int line = 0;
    mutable bool consumed = false;
  };

  const Entry* Find(const std::string& key) const;  // records the query
  const Entry& Require(const std::string& key, const std::string& expected) const;
  InputError ValueError(const Entry& entry, const std::string& expected) const;
  double ToDouble(const Entry& entry, const ConfigValue& value, const Range& range,
                  const std::string& expected) const;
  std::string ToEnum(const Entry& entry, const std::vector<std::string>& allowed) const;

  std::string name_;
  std::string source_name_;
  std::string base_dir_;
  int line_ = 0;
  std::vector<Entry> entries_;
  mutable bool consumed_ = false;
  mutable std::vector<std::string> queried_keys_;  // for "did you mean" suggestions
};

class ConfigDocument {
 public:
  /// Reads and parses a file. Throws InputError ("path:line: ...") on a syntax error or if the
  /// file cannot be read.
  static ConfigDocument ParseFile(const std::string& path);
  /// Parses text; `source_name` is used in messages and, like a path, as the base for
  /// ResolvePath().
  static ConfigDocument ParseString(std::string_view text, std::string source_name);

  /// The path (or source name) given to ParseFile/ParseString.
  const std::string& path() const { return path_; }
  /// `relative` resolved against the folder of path(); absolute paths are returned unchanged.
  std::string ResolvePath(const std::string& relative) const;

  bool HasSection(const std::string& name) const;
  /// The section; throws InputError naming the file and the section if it is missing.
  /// Marks the section read.
  const ConfigSection& Section(const std::string& name) const;
  /// Section names in file order; with a prefix, only those starting with it (e.g.
  /// "surface." gives "surface.fin", "surface.tailplane"). Does not mark them read.
  std::vector<std::string> SectionNames(std::string_view prefix = {}) const;

  /// Throws InputError listing every section that was never accessed and every key of an
  /// accessed section that was never read, each with file:line and a "did you mean" where a
  /// key or section asked for by the program is close.
  void CheckAllConsumed() const;

 private:
  std::string path_;
  std::string base_dir_;
  std::vector<std::unique_ptr<ConfigSection>> sections_;
  mutable std::vector<std::string> queried_sections_;
};

}  // namespace common
