#include "common/config_file.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <filesystem>

#include "common/file_io.h"
#include "common/text.h"

namespace common {

namespace {

constexpr int kMaxListDepth = 16;

bool IsIdentifierStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsIdentifierChar(char c) { return IsIdentifierStart(c) || (c >= '0' && c <= '9'); }

bool IsIdentifier(std::string_view s) {
  if (s.empty() || !IsIdentifierStart(s.front())) return false;
  return std::all_of(s.begin(), s.end(), IsIdentifierChar);
}

bool IsSectionName(std::string_view s) {
  while (true) {
    const std::size_t dot = s.find('.');
    if (!IsIdentifier(s.substr(0, dot))) return false;
    if (dot == std::string_view::npos) return true;
    s.remove_prefix(dot + 1);
  }
}

std::string Quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default: out += c;
    }
  }
  return out + "\"";
}

std::string ResolveAgainst(const std::string& base_dir, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (relative.empty() || p.is_absolute() || base_dir.empty()) return relative;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

std::string BaseDirOf(const std::string& path) {
  return std::filesystem::path(path).parent_path().string();
}

std::string JoinQuoted(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? " or " : ", ";
    out += "'" + items[i] + "'";
  }
  return out;
}

/// Character-level parser of one config text; builds the sections.
class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : t_(text), source_(source) {}

  std::vector<std::unique_ptr<ConfigSection>> Run(
      const std::function<std::unique_ptr<ConfigSection>(std::string, int)>& make_section,
      const std::function<void(ConfigSection&, std::string, ConfigValue, int)>& add_entry,
      const std::function<int(const ConfigSection&, const std::string&)>& find_key) {
    std::vector<std::unique_ptr<ConfigSection>> sections;
    while (!AtEnd()) {
      SkipSpaces();
      SkipComment();
      if (AtEnd()) break;
      if (Peek() == '\n') {
        NextLine();
        continue;
      }
      if (Peek() == '[') {
        const int line = line_;
        std::string name = ParseHeader();
        for (const auto& s : sections) {
          if (s->name() == name)
            Fail(line, "duplicate section [" + name + "] (first on line " +
                           std::to_string(s->line()) + "); merge the two into one");
        }
        sections.push_back(make_section(std::move(name), line));
      } else {
        const int line = line_;
        std::string key = ParseKey(sections.empty() ? nullptr : sections.back().get());
        ConfigSection& section = *sections.back();
        section_name_ = section.name();
        key_ = key;
        if (const int first = find_key(section, key); first > 0)
          Fail(line, "[" + section.name() + "] duplicate key '" + key + "' (first set on line " +
                         std::to_string(first) + "); remove one of them");
        SkipSpaces();
        if (AtLineEnd() || Peek() == '#')
          Fail(line, "[" + section.name() + "] " + key + " = : missing value after '='");
        ConfigValue value = ParseValue(0);
        SkipSpaces();
        SkipComment();
        if (!AtLineEnd()) {
          Fail(line_, "[" + section.name() + "] " + key + " = " + Abbreviate(value.ToText()) +
                          ": unexpected text '" + Abbreviate(RestOfLine()) +
                          "' after the value; quote a string that contains spaces, e.g. "
                          "\"a b\", and separate list entries with ','");
        }
        add_entry(section, std::move(key), std::move(value), line);
      }
      if (!AtEnd()) NextLine();  // at '\n'
    }
    return sections;
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(source_ + ":" + std::to_string(line) + ": " + message);
  }
  bool AtEnd() const { return pos_ >= t_.size(); }
  char Peek() const { return t_[pos_]; }
  bool AtLineEnd() const { return AtEnd() || Peek() == '\n'; }
  void NextLine() {
    ++pos_;
    ++line_;
  }
  void SkipSpaces() {
    while (!AtEnd() && (Peek() == ' ' || Peek() == '\t' || Peek() == '\r')) ++pos_;
  }
  void SkipComment() {
    if (!AtEnd() && Peek() == '#')
      while (!AtLineEnd()) ++pos_;
  }
  void SkipBlankSpace() {  // spaces, comments and newlines (inside lists)
    while (true) {
      SkipSpaces();
      SkipComment();
      if (!AtEnd() && Peek() == '\n') {
        NextLine();
        continue;
      }
      return;
    }
  }
  std::string RestOfLine() const {
    std::size_t end = t_.find('\n', pos_);
    if (end == std::string_view::npos) end = t_.size();
    std::string rest(t_.substr(pos_, end - pos_));
    while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\r' || rest.back() == '\t'))
      rest.pop_back();
    return rest;
  }
  std::string Context() const { return "[" + section_name_ + "] " + key_; }

  std::string ParseHeader() {
    const int line = line_;
    ++pos_;  // '['
    const std::size_t begin = pos_;
    while (!AtLineEnd() && Peek() != ']') ++pos_;
    if (AtLineEnd())
      Fail(line, "unterminated section header '[" + Abbreviate(t_.substr(begin, pos_ - begin)) +
                     "'; add the closing ']'");
    std::string name(t_.substr(begin, pos_ - begin));
    ++pos_;  // ']'
    const auto first = name.find_first_not_of(" \t");
    const auto last = name.find_last_not_of(" \t");
    name = first == std::string::npos ? std::string() : name.substr(first, last - first + 1);
    if (!IsSectionName(name))
      Fail(line, "invalid section name [" + name +
                     "]: expected names of letters, digits and '_' joined by '.', e.g. "
                     "[rotor.main]");
    SkipSpaces();
    SkipComment();
    if (!AtLineEnd())
      Fail(line, "unexpected text '" + Abbreviate(RestOfLine()) + "' after section header [" +
                     name + "]; put keys on their own lines");
    return name;
  }

  std::string ParseKey(const ConfigSection* section) {
    const int line = line_;
    const std::size_t begin = pos_;
    while (!AtLineEnd() && Peek() != '=' && Peek() != ' ' && Peek() != '\t' && Peek() != '#' &&
           Peek() != '\r')
      ++pos_;
    std::string key(t_.substr(begin, pos_ - begin));
    const std::string where = section ? "[" + section->name() + "] " : std::string();
    if (key.empty())
      Fail(line, where + "missing key before '='; write 'key = value'");
    if (!IsIdentifier(key))
      Fail(line, where + "invalid key '" + Abbreviate(key) +
                     "': expected letters, digits and '_', starting with a letter or '_' "
                     "(e.g. radius_m)");
    SkipSpaces();
    if (AtLineEnd() || Peek() != '=')
      Fail(line, where + "missing '=' after key '" + key + "'; write '" + key + " = value'");
    if (!section)
      Fail(line, "key '" + key + "' is outside any section; add a [section] header above it");
    ++pos_;  // '='
    return key;
  }

  ConfigValue ParseValue(int depth) {
    ConfigValue value;
    const char c = Peek();
    if (c == '"') {
      value.kind = ConfigValue::Kind::kString;
      const int line = line_;
      ++pos_;
      while (true) {
        if (AtLineEnd())
          Fail(line, Context() + ": unterminated string; add the closing '\"' on the same line");
        const char d = Peek();
        ++pos_;
        if (d == '"') break;
        if (d == '\\') {
          if (AtLineEnd())
            Fail(line, Context() + ": unterminated string; add the closing '\"' on the same line");
          const char e = Peek();
          ++pos_;
          switch (e) {
            case '"': value.text += '"'; break;
            case '\\': value.text += '\\'; break;
            case 'n': value.text += '\n'; break;
            case 't': value.text += '\t'; break;
            default:
              Fail(line, Context() + ": unknown escape '\\" + std::string(1, e) +
                             "' in string; use \\\\ for a backslash (escapes: \\\" \\\\ \\n \\t)");
          }
        } else {
          value.text += d;
        }
      }
      return value;
    }
    if (c == '[') {
      if (depth >= kMaxListDepth)
        Fail(line_, Context() + ": lists nested deeper than " + std::to_string(kMaxListDepth));
      value.kind = ConfigValue::Kind::kList;
      const int open_line = line_;
      ++pos_;
      SkipBlankSpace();
      if (!AtEnd() && Peek() == ']') {
        ++pos_;
        return value;
      }
      while (true) {
        if (AtEnd())
          Fail(open_line, Context() + ": unterminated list (opened on line " +
                              std::to_string(open_line) + "); add the closing ']'");
        if (Peek() == ']' || Peek() == ',')
          Fail(line_, Context() + ": expected a list entry before '" + std::string(1, Peek()) +
                          "'");
        value.items.push_back(ParseValue(depth + 1));
        SkipBlankSpace();
        if (AtEnd())
          Fail(open_line, Context() + ": unterminated list (opened on line " +
                              std::to_string(open_line) + "); add the closing ']'");
        if (Peek() == ']') {
          ++pos_;
          return value;
        }
        if (Peek() != ',')
          Fail(line_, Context() + ": expected ',' or ']' in the list opened on line " +
                          std::to_string(open_line) + ", got '" + Abbreviate(RestOfLine(), 20) +
                          "'");
        ++pos_;
        SkipBlankSpace();
      }
    }
    const std::size_t begin = pos_;
    while (!AtLineEnd()) {
      const char d = Peek();
      if (d == ' ' || d == '\t' || d == '\r' || d == ',' || d == '[' || d == ']' || d == '#' ||
          d == '"' || d == '=')
        break;
      ++pos_;
    }
    value.text = std::string(t_.substr(begin, pos_ - begin));
    if (value.text.empty())
      Fail(line_, Context() + ": expected a value, got '" + Abbreviate(RestOfLine(), 20) + "'");
    if (ParseFiniteDouble(value.text)) {
      value.kind = ConfigValue::Kind::kNumber;
      return value;
    }
    std::string lower = value.text;
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    std::string_view unsigned_lower = lower;
    if (!unsigned_lower.empty() && (unsigned_lower[0] == '+' || unsigned_lower[0] == '-'))
      unsigned_lower.remove_prefix(1);
    if (unsigned_lower == "nan" || unsigned_lower == "inf" || unsigned_lower == "infinity")
      Fail(line_, Context() + ": non-finite number '" + value.text +
                      "' is not allowed; expected a finite number");
    const bool numeric_chars =
        std::all_of(lower.begin(), lower.end(),
                    [](char ch) {
                      return (ch >= '0' && ch <= '9') || ch == '.' || ch == '+' || ch == '-' ||
                             ch == 'e';
                    }) &&
        std::any_of(lower.begin(), lower.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    if (numeric_chars)
      Fail(line_, Context() + ": '" + value.text +
                      "' is not a valid finite number (or is out of the range of a double)");
    value.kind = ConfigValue::Kind::kWord;
    return value;
  }

  std::string_view t_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::string section_name_;
  std::string key_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
std::string ConfigValue::ToText() const {
  switch (kind) {
    case Kind::kNumber:
    case Kind::kWord: return text;
    case Kind::kString: return Quote(text);
    case Kind::kList: {
      std::string out = "[";
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (i > 0) out += ", ";
        out += items[i].ToText();
      }
      return out + "]";
    }
  }
  return text;
}

// ---------------------------------------------------------------------------------------------
const ConfigSection::Entry* ConfigSection::Find(const std::string& key) const {
  if (std::find(queried_keys_.begin(), queried_keys_.end(), key) == queried_keys_.end())
    queried_keys_.push_back(key);
  for (const Entry& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

bool ConfigSection::Has(const std::string& key) const { return Find(key) != nullptr; }

std::vector<std::string> ConfigSection::Keys() const {
  std::vector<std::string> keys;
  for (const Entry& e : entries_) keys.push_back(e.key);
  return keys;
}

const ConfigSection::Entry& ConfigSection::Require(const std::string& key,
                                                   const std::string& expected) const {
  if (const Entry* e = Find(key)) {
    e->consumed = true;
    return *e;
  }
  std::vector<std::string> unread;
  for (const Entry& e : entries_)
    if (!e.consumed) unread.push_back(e.key);
  std::string hint;
  if (const auto best = SuggestClosest(key, unread)) {
    const auto it = std::find_if(entries_.begin(), entries_.end(),
                                 [&](const Entry& e) { return e.key == *best; });
    hint = "; did you mean '" + *best + "' on line " + std::to_string(it->line) + "?";
  } else {
    hint = "; add a line '" + key + " = ...' to the section";
  }
  throw InputError(source_name_ + ":" + std::to_string(line_) + ": [" + name_ +
                   "] missing key '" + key + "': expected " + expected + hint);
}

InputError ConfigSection::ValueError(const Entry& entry, const std::string& expected) const {
  return InputError(source_name_ + ":" + std::to_string(entry.line) + ": [" + name_ + "] " +
                    entry.key + " = " + Abbreviate(entry.value.ToText()) + ": expected " +
                    expected);
}

InputError ConfigSection::MakeError(const std::string& key, const std::string& message) const {
  for (const Entry& e : entries_) {
    if (e.key == key)
      return InputError(source_name_ + ":" + std::to_string(e.line) + ": [" + name_ + "] " +
                        key + " = " + Abbreviate(e.value.ToText()) + ": " + message);
  }
  return InputError(source_name_ + ":" + std::to_string(line_) + ": [" + name_ + "] " + key +
                    ": " + message);
}

InputError ConfigSection::MakeSectionError(const std::string& message) const {
  return InputError(source_name_ + ":" + std::to_string(line_) + ": [" + name_ + "] " + message);
}

double ConfigSection::ToDouble(const Entry& entry, const ConfigValue& value, const Range& range,
                               const std::string& expected) const {
  if (value.kind != ConfigValue::Kind::kNumber) throw ValueError(entry, expected);
  const auto x = ParseFiniteDouble(value.text);
  COMMON_ASSERT(x.has_value());  // checked by the parser
  if (!range.Contains(*x)) throw ValueError(entry, expected);
  return *x;
}

double ConfigSection::GetDouble(const std::string& key, const Range& range) const {
  const Entry& e = Require(key, range.Describe());
  return ToDouble(e, e.value, range, range.Describe());
}

std::optional<double> ConfigSection::GetOptionalDouble(const std::string& key,
                                                       const Range& range) const {
  if (!Find(key)) return std::nullopt;
  return GetDouble(key, range);
}

int ConfigSection::GetInt(const std::string& key, int min, int max) const {
  const std::string expected =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const Entry& e = Require(key, expected);
  if (e.value.kind != ConfigValue::Kind::kNumber) throw ValueError(e, expected);
  const auto x = ParseInt64(e.value.text);
  if (!x || *x < min || *x > max) throw ValueError(e, expected);
  return static_cast<int>(*x);
}

std::optional<int> ConfigSection::GetOptionalInt(const std::string& key, int min, int max) const {
  if (!Find(key)) return std::nullopt;
  return GetInt(key, min, max);
}

bool ConfigSection::GetBool(const std::string& key) const {
  const std::string expected = "true or false";
  const Entry& e = Require(key, expected);
  if (e.value.kind == ConfigValue::Kind::kWord) {
    if (e.value.text == "true") return true;
    if (e.value.text == "false") return false;
  }
  throw ValueError(e, expected);
}

std::optional<bool> ConfigSection::GetOptionalBool(const std::string& key) const {
  if (!Find(key)) return std::nullopt;
  return GetBool(key);
}

std::string ConfigSection::GetString(const std::string& key) const {
  const std::string expected = "a string";
  const Entry& e = Require(key, expected);
  if (e.value.kind == ConfigValue::Kind::kList) throw ValueError(e, expected);
  return e.value.text;
}

std::optional<std::string> ConfigSection::GetOptionalString(const std::string& key) const {
  if (!Find(key)) return std::nullopt;
  return GetString(key);
}

std::string ConfigSection::ToEnum(const Entry& e, const std::vector<std::string>& allowed) const {
  const std::string expected = "one of " + JoinQuoted(allowed);
  if (e.value.kind == ConfigValue::Kind::kList) throw ValueError(e, expected);
  if (std::find(allowed.begin(), allowed.end(), e.value.text) == allowed.end())
    throw ValueError(e, expected + DidYouMean(e.value.text, allowed));
  return e.value.text;
}

std::string ConfigSection::GetEnum(const std::string& key,
                                   const std::vector<std::string>& allowed) const {
  return ToEnum(Require(key, "one of " + JoinQuoted(allowed)), allowed);
}

std::optional<std::string> ConfigSection::GetOptionalEnum(
    const std::string& key, const std::vector<std::string>& allowed) const {
  if (!Find(key)) return std::nullopt;
  return GetEnum(key, allowed);
}

std::string ConfigSection::GetPath(const std::string& key) const {
  const std::string expected = "a file path";
  const Entry& e = Require(key, expected);
  if (e.value.kind == ConfigValue::Kind::kList || e.value.text.empty())
    throw ValueError(e, expected);
  return ResolveAgainst(base_dir_, e.value.text);
}

std::vector<double> ConfigSection::GetDoubleList(const std::string& key,
                                                 std::optional<std::size_t> size,
                                                 const Range& range) const {
  std::string expected = size ? "a list of " + std::to_string(*size) + " numbers"
                              : std::string("a list of numbers");
  if (!range.is_unbounded()) expected += " in " + range.ToString();
  const Entry& e = Require(key, expected);
  if (e.value.kind != ConfigValue::Kind::kList) throw ValueError(e, expected);
  if (size && e.value.items.size() != *size)
    throw ValueError(e, expected + ", got " + std::to_string(e.value.items.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < e.value.items.size(); ++i) {
    const ConfigValue& item = e.value.items[i];
    const auto x = item.kind == ConfigValue::Kind::kNumber ? ParseFiniteDouble(item.text)
                                                           : std::nullopt;
    if (!x || !range.Contains(*x))
      throw ValueError(e, expected + "; entry " + std::to_string(i + 1) + " is " +
                              Abbreviate(item.ToText(), 30));
    out.push_back(*x);
  }
  return out;
}

Eigen::Vector3d ConfigSection::GetVector3(const std::string& key, const Range& range) const {
  const std::vector<double> v = GetDoubleList(key, 3, range);
  return {v[0], v[1], v[2]};
}

std::vector<std::string> ConfigSection::GetStringList(const std::string& key,
                                                      std::optional<std::size_t> size) const {
  const std::string expected = size ? "a list of " + std::to_string(*size) + " strings"
                                    : std::string("a list of strings");
  const Entry& e = Require(key, expected);
  if (e.value.kind != ConfigValue::Kind::kList) throw ValueError(e, expected);
  if (size && e.value.items.size() != *size)
    throw ValueError(e, expected + ", got " + std::to_string(e.value.items.size()));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < e.value.items.size(); ++i) {
    const ConfigValue& item = e.value.items[i];
    if (item.kind == ConfigValue::Kind::kList)
      throw ValueError(e, expected + "; entry " + std::to_string(i + 1) + " is a list");
    out.push_back(item.text);
  }
  return out;
}

Eigen::MatrixXd ConfigSection::GetMatrix(const std::string& key, int rows, int cols) const {
  const std::string dims = rows >= 0 && cols >= 0
                               ? "a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix"
                           : rows >= 0 ? "a matrix of " + std::to_string(rows) + " rows"
                           : cols >= 0 ? "a matrix of " + std::to_string(cols) + " columns"
                                       : std::string("a matrix");
  const std::string expected = dims + " written as a list of rows, e.g. [[1, 2], [3, 4]]";
  const Entry& e = Require(key, expected);
  if (e.value.kind != ConfigValue::Kind::kList) throw ValueError(e, expected);
  const auto& row_values = e.value.items;
  const int num_rows = static_cast<int>(row_values.size());
  if (rows >= 0 && num_rows != rows)
    throw ValueError(e, expected + "; got " + std::to_string(num_rows) + " rows");
  int num_cols = cols;
  for (int i = 0; i < num_rows; ++i) {
    const ConfigValue& row = row_values[static_cast<std::size_t>(i)];
    if (row.kind != ConfigValue::Kind::kList)
      throw ValueError(e, expected + "; row " + std::to_string(i + 1) + " is not a list");
    const int n = static_cast<int>(row.items.size());
    if (num_cols < 0) num_cols = n;
    if (n != num_cols)
      throw ValueError(e, expected + "; row " + std::to_string(i + 1) + " has " +
                              std::to_string(n) + " entries, expected " +
                              std::to_string(num_cols));
  }
  Eigen::MatrixXd m(num_rows, std::max(num_cols, 0));
  for (int i = 0; i < num_rows; ++i) {
    const ConfigValue& row = row_values[static_cast<std::size_t>(i)];
    for (int j = 0; j < num_cols; ++j) {
      const ConfigValue& item = row.items[static_cast<std::size_t>(j)];
      const auto x = item.kind == ConfigValue::Kind::kNumber ? ParseFiniteDouble(item.text)
                                                             : std::nullopt;
      if (!x)
        throw ValueError(e, expected + "; row " + std::to_string(i + 1) + " entry " +
                                std::to_string(j + 1) + " is " + Abbreviate(item.ToText(), 30));
      m(i, j) = *x;
    }
  }
  return m;
}

const ConfigValue& ConfigSection::GetValue(const std::string& key) const {
  return Require(key, "a value").value;
}

// ---------------------------------------------------------------------------------------------
ConfigDocument ConfigDocument::ParseFile(const std::string& path) {
  return ParseString(ReadTextFile(path), path);
}

ConfigDocument ConfigDocument::ParseString(std::string_view text, std::string source_name) {
  ConfigDocument doc;
  doc.path_ = std::move(source_name);
  doc.base_dir_ = BaseDirOf(doc.path_);
  Parser parser(text, doc.path_);
  doc.sections_ = parser.Run(
      [&](std::string name, int line) {
        auto s = std::unique_ptr<ConfigSection>(new ConfigSection());
        s->name_ = std::move(name);
        s->line_ = line;
        s->source_name_ = doc.path_;
        s->base_dir_ = doc.base_dir_;
        return s;
      },
      [](ConfigSection& s, std::string key, ConfigValue value, int line) {
        s.entries_.push_back({std::move(key), std::move(value), line, false});
      },
      [](const ConfigSection& s, const std::string& key) {
        for (const auto& e : s.entries_)
          if (e.key == key) return e.line;
        return 0;
      });
  return doc;
}

std::string ConfigDocument::ResolvePath(const std::string& relative) const {
  return ResolveAgainst(base_dir_, relative);
}

bool ConfigDocument::HasSection(const std::string& name) const {
  if (std::find(queried_sections_.begin(), queried_sections_.end(), name) ==
      queried_sections_.end())
    queried_sections_.push_back(name);
  return std::any_of(sections_.begin(), sections_.end(),
                     [&](const auto& s) { return s->name() == name; });
}

const ConfigSection& ConfigDocument::Section(const std::string& name) const {
  HasSection(name);  // records the query
  for (const auto& s : sections_) {
    if (s->name() == name) {
      s->consumed_ = true;
      return *s;
    }
  }
  std::vector<std::string> unread;
  for (const auto& s : sections_)
    if (!s->consumed_) unread.push_back(s->name());
  std::string hint;
  if (const auto best = SuggestClosest(name, unread)) {
    for (const auto& s : sections_)
      if (s->name() == *best)
        hint = "; did you mean [" + *best + "] on line " + std::to_string(s->line()) + "?";
  } else {
    hint = "; add a line '[" + name + "]' followed by its keys";
  }
  throw InputError(path_ + ": missing section [" + name + "]" + hint);
}

std::vector<std::string> ConfigDocument::SectionNames(std::string_view prefix) const {
  std::vector<std::string> names;
  for (const auto& s : sections_)
    if (std::string_view(s->name()).substr(0, prefix.size()) == prefix) names.push_back(s->name());
  return names;
}

void ConfigDocument::CheckAllConsumed() const {
  std::vector<std::string> problems;
  std::vector<std::string> missing_sections;  // asked for but absent: typo candidates
  for (const std::string& q : queried_sections_)
    if (std::none_of(sections_.begin(), sections_.end(),
                     [&](const auto& s) { return s->name() == q; }))
      missing_sections.push_back(q);
  for (const auto& s : sections_) {
    const std::string where = path_ + ":" + std::to_string(s->line()) + ": ";
    if (!s->consumed_) {
      std::string hint = DidYouMean(s->name(), missing_sections, "[", "]");
      if (hint.empty()) hint = "; this program does not use it: remove it or check its name";
      problems.push_back(where + "unknown section [" + s->name() + "]" + hint);
      continue;
    }
    std::vector<std::string> missing_keys;
    for (const std::string& q : s->queried_keys_)
      if (std::none_of(s->entries_.begin(), s->entries_.end(),
                       [&](const auto& e) { return e.key == q; }))
        missing_keys.push_back(q);
    for (const auto& e : s->entries_) {
      if (e.consumed) continue;
      std::string hint = DidYouMean(e.key, missing_keys);
      if (hint.empty() && !s->queried_keys_.empty()) {
        std::string known;
        for (const std::string& q : s->queried_keys_) known += (known.empty() ? "" : ", ") + q;
        hint = "; known keys: " + Abbreviate(known, 200);
      }
      problems.push_back(path_ + ":" + std::to_string(e.line) + ": [" + s->name() +
                         "] unknown key '" + e.key + "'" + hint);
    }
  }
  if (problems.empty()) return;
  std::string message;
  for (const std::string& p : problems) message += (message.empty() ? "" : "\n") + p;
  throw InputError(message);
}

}  // namespace common
