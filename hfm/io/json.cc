#include "hfm/io/json.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/file_io.h"
#include "common/text.h"

namespace hfm::io {

namespace {

constexpr int kMaxDepth = 512;

const char* TypeName(JsonValue::Type t) {
  switch (t) {
    case JsonValue::Type::kNull: return "null";
    case JsonValue::Type::kBool: return "a boolean";
    case JsonValue::Type::kNumber: return "a number";
    case JsonValue::Type::kString: return "a string";
    case JsonValue::Type::kArray: return "an array";
    case JsonValue::Type::kObject: return "an object";
  }
  return "?";
}

void AppendUtf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
class JsonParser {
 public:
  JsonParser(std::string_view text, const std::string& source)
      : t_(text), source_(std::make_shared<const std::string>(source)) {}

  JsonValue Run() {
    if (t_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = line_start_ = 3;
    SkipWhitespace();
    JsonValue v = ParseValue(0);
    SkipWhitespace();
    if (pos_ < t_.size())
      Fail("unexpected " + Describe() + " after the JSON value; expected end of input");
    return v;
  }

 private:
  int Column(std::size_t pos) const {
    int col = 1;
    for (std::size_t i = line_start_; i < pos && i < t_.size(); ++i)
      if ((static_cast<unsigned char>(t_[i]) & 0xC0) != 0x80) ++col;
    return col;
  }
  [[noreturn]] void FailAt(std::size_t pos, const std::string& message) const {
    throw common::InputError(*source_ + ":" + std::to_string(line_) + ":" + std::to_string(Column(pos)) +
                     ": " + message);
  }
  [[noreturn]] void Fail(const std::string& message) const { FailAt(pos_, message); }

  /// The next character, for messages: "'x'" or "end of input".
  std::string Describe() const {
    if (pos_ >= t_.size()) return "end of input";
    const unsigned char c = static_cast<unsigned char>(t_[pos_]);
    if (c < 0x20) {
      char buf[16];
      std::snprintf(buf, sizeof(buf), "U+%04X", c);
      return std::string("control character ") + buf;
    }
    std::size_t n = 1;
    while (pos_ + n < t_.size() && (static_cast<unsigned char>(t_[pos_ + n]) & 0xC0) == 0x80) ++n;
    return "'" + std::string(t_.substr(pos_, n)) + "'";
  }

  void SkipWhitespace() {
    while (pos_ < t_.size()) {
      const char c = t_[pos_];
      if (c == '\n') {
        ++pos_;
        ++line_;
        line_start_ = pos_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++pos_;
      } else {
        return;
      }
    }
  }

  JsonValue Located(JsonValue v, int line, int column) const {
    v.source_ = source_;
    v.line_ = line;
    v.column_ = column;
    return v;
  }

  JsonValue ParseValue(int depth) {
    if (depth > kMaxDepth) Fail("arrays/objects nested deeper than " + std::to_string(kMaxDepth));
    const int line = line_;
    const int column = Column(pos_);
    if (pos_ >= t_.size())
      Fail("expected a JSON value (object, array, string, number, true, false or null), got "
           "end of input");
    const char c = t_[pos_];
    if (c == '{') return Located(ParseObject(depth), line, column);
    if (c == '[') return Located(ParseArray(depth), line, column);
    if (c == '"') return Located(JsonValue(ParseString()), line, column);
    if (c == '-' || (c >= '0' && c <= '9')) return Located(JsonValue(ParseNumber()), line, column);
    if (c >= 'a' && c <= 'z') {
      std::size_t end = pos_;
      while (end < t_.size() && std::isalnum(static_cast<unsigned char>(t_[end]))) ++end;
      const std::string_view word = t_.substr(pos_, end - pos_);
      if (word == "true" || word == "false" || word == "null") {
        pos_ = end;
        if (word == "null") return Located(JsonValue(), line, column);
        return Located(JsonValue(word == "true"), line, column);
      }
      Fail("invalid literal '" + common::Abbreviate(word, 20) + "'; expected true, false or null");
    }
    if (c == 'N' || c == 'I') {
      std::size_t end = pos_;
      while (end < t_.size() && std::isalpha(static_cast<unsigned char>(t_[end]))) ++end;
      const std::string_view word = t_.substr(pos_, end - pos_);
      if (word == "NaN" || word == "Infinity")
        Fail("'" + std::string(word) +
             "' is not valid JSON: JSON has no NaN or Infinity; write null or a finite number");
    }
    Fail("expected a JSON value (object, array, string, number, true, false or null), got " +
         Describe());
  }

  JsonValue ParseObject(int depth) {
    ++pos_;  // '{'
    JsonValue obj = JsonValue::MakeObject();
    std::vector<std::pair<int, int>> key_locations;
    SkipWhitespace();
    if (pos_ < t_.size() && t_[pos_] == '}') {
      ++pos_;
      return obj;
    }
    while (true) {
      SkipWhitespace();
      if (pos_ >= t_.size() || t_[pos_] != '"') {
        if (pos_ < t_.size() && t_[pos_] == '}' && !obj.object_.empty())
          Fail("expected a member name (a string) after ','; JSON allows no trailing comma");
        Fail("expected a member name (a string in double quotes), got " + Describe());
      }
      const int key_line = line_;
      const int key_column = Column(pos_);
      std::string key = ParseString();
      for (std::size_t i = 0; i < obj.object_.size(); ++i) {
        if (obj.object_[i].key == key) {
          line_ = key_line;  // report at the duplicate
          throw common::InputError(*source_ + ":" + std::to_string(key_line) + ":" +
                           std::to_string(key_column) + ": duplicate object member \"" + key +
                           "\" (first at " + std::to_string(key_locations[i].first) + ":" +
                           std::to_string(key_locations[i].second) + ")");
        }
      }
      key_locations.emplace_back(key_line, key_column);
      SkipWhitespace();
      if (pos_ >= t_.size() || t_[pos_] != ':')
        Fail("expected ':' after member name \"" + common::Abbreviate(key, 40) + "\", got " + Describe());
      ++pos_;
      SkipWhitespace();
      JsonValue value = ParseValue(depth + 1);
      obj.object_.push_back({std::move(key), std::move(value)});
      SkipWhitespace();
      if (pos_ < t_.size() && t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < t_.size() && t_[pos_] == '}') {
        ++pos_;
        return obj;
      }
      Fail("expected ',' or '}' after an object member, got " + Describe());
    }
  }

  JsonValue ParseArray(int depth) {
    ++pos_;  // '['
    JsonValue arr = JsonValue::MakeArray();
    SkipWhitespace();
    if (pos_ < t_.size() && t_[pos_] == ']') {
      ++pos_;
      return arr;
    }
    while (true) {
      SkipWhitespace();
      if (pos_ < t_.size() && t_[pos_] == ']' && !arr.array_.empty())
        Fail("expected a value after ','; JSON allows no trailing comma");
      arr.array_.push_back(ParseValue(depth + 1));
      SkipWhitespace();
      if (pos_ < t_.size() && t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < t_.size() && t_[pos_] == ']') {
        ++pos_;
        return arr;
      }
      Fail("expected ',' or ']' after an array element, got " + Describe());
    }
  }

  static bool IsDigit(char c) { return c >= '0' && c <= '9'; }

  double ParseNumber() {
    const std::size_t begin = pos_;
    if (t_[pos_] == '-') ++pos_;
    if (pos_ >= t_.size() || !IsDigit(t_[pos_]))
      Fail("invalid number: expected a digit after '-', got " + Describe());
    if (t_[pos_] == '0') {
      ++pos_;
      if (pos_ < t_.size() && IsDigit(t_[pos_]))
        Fail("invalid number: leading zeros are not allowed in JSON");
    } else {
      while (pos_ < t_.size() && IsDigit(t_[pos_])) ++pos_;
    }
    if (pos_ < t_.size() && t_[pos_] == '.') {
      ++pos_;
      if (pos_ >= t_.size() || !IsDigit(t_[pos_]))
        Fail("invalid number: expected a digit after '.', got " + Describe());
      while (pos_ < t_.size() && IsDigit(t_[pos_])) ++pos_;
    }
    if (pos_ < t_.size() && (t_[pos_] == 'e' || t_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < t_.size() && (t_[pos_] == '+' || t_[pos_] == '-')) ++pos_;
      if (pos_ >= t_.size() || !IsDigit(t_[pos_]))
        Fail("invalid number: expected a digit in the exponent, got " + Describe());
      while (pos_ < t_.size() && IsDigit(t_[pos_])) ++pos_;
    }
    double value = 0.0;
    const auto result = std::from_chars(t_.data() + begin, t_.data() + pos_, value);
    if (result.ec != std::errc() || !std::isfinite(value))
      FailAt(begin, "number " + common::Abbreviate(t_.substr(begin, pos_ - begin), 40) +
                        " is out of the range of a double");
    return value;
  }

  unsigned ParseHex4(std::size_t escape_pos) {
    if (pos_ + 4 > t_.size()) FailAt(escape_pos, "invalid \\u escape: expected 4 hex digits");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = t_[pos_ + static_cast<std::size_t>(i)];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f') v |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= static_cast<unsigned>(c - 'A' + 10);
      else FailAt(escape_pos, "invalid \\u escape: expected 4 hex digits");
    }
    pos_ += 4;
    return v;
  }

  std::string ParseString() {
    const std::size_t open = pos_;
    ++pos_;  // '"'
    std::string out;
    while (true) {
      if (pos_ >= t_.size()) FailAt(open, "unterminated string; add the closing '\"'");
      const unsigned char c = static_cast<unsigned char>(t_[pos_]);
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c < 0x20) {
        if (c == '\n') FailAt(open, "unterminated string; add the closing '\"' on the same line");
        Fail(Describe() + " in string; control characters must be escaped (e.g. \\t, \\u0001)");
      }
      if (c == '\\') {
        const std::size_t escape_pos = pos_;
        ++pos_;
        if (pos_ >= t_.size()) FailAt(open, "unterminated string; add the closing '\"'");
        const char e = t_[pos_++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            std::uint32_t cp = ParseHex4(escape_pos);
            if (cp >= 0xDC00 && cp <= 0xDFFF)
              FailAt(escape_pos, "invalid \\u escape: lone low surrogate");
            if (cp >= 0xD800 && cp <= 0xDBFF) {
              if (t_.substr(pos_, 2) != "\\u")
                FailAt(escape_pos, "invalid \\u escape: high surrogate not followed by a low "
                                   "surrogate \\uDC00-\\uDFFF");
              pos_ += 2;
              const std::uint32_t low = ParseHex4(escape_pos);
              if (low < 0xDC00 || low > 0xDFFF)
                FailAt(escape_pos, "invalid \\u escape: high surrogate not followed by a low "
                                   "surrogate \\uDC00-\\uDFFF");
              cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
            }
            AppendUtf8(out, cp);
            break;
          }
          default:
            FailAt(escape_pos, "invalid escape '\\" + std::string(1, e) +
                                   "' in string; valid: \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX");
        }
        continue;
      }
      if (c < 0x80) {
        out += static_cast<char>(c);
        ++pos_;
        continue;
      }
      // Multi-byte UTF-8: validate (no overlongs, no surrogates, <= U+10FFFF).
      int n = 0;
      std::uint32_t cp = 0;
      if ((c & 0xE0) == 0xC0) n = 1, cp = c & 0x1F;
      else if ((c & 0xF0) == 0xE0) n = 2, cp = c & 0x0F;
      else if ((c & 0xF8) == 0xF0) n = 3, cp = c & 0x07;
      else Fail("invalid UTF-8 byte in string");
      if (pos_ + static_cast<std::size_t>(n) >= t_.size()) Fail("invalid UTF-8 sequence in string");
      for (int i = 1; i <= n; ++i) {
        const unsigned char d = static_cast<unsigned char>(t_[pos_ + static_cast<std::size_t>(i)]);
        if ((d & 0xC0) != 0x80) Fail("invalid UTF-8 sequence in string");
        cp = (cp << 6) | (d & 0x3F);
      }
      const std::uint32_t min_cp = n == 1 ? 0x80 : n == 2 ? 0x800 : 0x10000;
      if (cp < min_cp || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        Fail("invalid UTF-8 sequence in string");
      out.append(t_.substr(pos_, static_cast<std::size_t>(n) + 1));
      pos_ += static_cast<std::size_t>(n) + 1;
    }
  }

  std::string_view t_;
  std::shared_ptr<const std::string> source_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
};

// ---------------------------------------------------------------------------------------------
JsonValue::JsonValue(bool value) : type_(Type::kBool), bool_(value) {}
JsonValue::JsonValue(double value) : type_(Type::kNumber), number_(value) {}
JsonValue::JsonValue(const char* value) : type_(Type::kString), string_(value) {}
JsonValue::JsonValue(std::string value) : type_(Type::kString), string_(std::move(value)) {}
JsonValue::JsonValue(Array value) : type_(Type::kArray), array_(std::move(value)) {}
JsonValue::JsonValue(Object value) : type_(Type::kObject), object_(std::move(value)) {}

JsonValue JsonValue::MakeArray() { return JsonValue(Array{}); }
JsonValue JsonValue::MakeObject() { return JsonValue(Object{}); }

JsonValue JsonValue::FromVector(const Eigen::VectorXd& v) {
  Array a;
  for (Eigen::Index i = 0; i < v.size(); ++i) a.emplace_back(v[i]);
  return JsonValue(std::move(a));
}
JsonValue JsonValue::FromVector(const std::vector<double>& v) {
  Array a;
  for (double x : v) a.emplace_back(x);
  return JsonValue(std::move(a));
}
JsonValue JsonValue::FromMatrix(const Eigen::MatrixXd& m) {
  Array rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Array row;
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.emplace_back(m(i, j));
    rows.emplace_back(std::move(row));
  }
  return JsonValue(std::move(rows));
}
JsonValue JsonValue::FromStrings(const std::vector<std::string>& v) {
  Array a;
  for (const auto& s : v) a.emplace_back(s);
  return JsonValue(std::move(a));
}

std::string JsonValue::Where() const {
  if (!source_) return "<json>";
  return *source_ + ":" + std::to_string(line_) + ":" + std::to_string(column_);
}

void JsonValue::ThrowType(const char* expected) const {
  throw common::InputError(Where() + ": expected " + expected + ", got " + TypeName(type_));
}

bool JsonValue::AsBool() const {
  if (type_ != Type::kBool) ThrowType("a boolean");
  return bool_;
}
double JsonValue::AsDouble() const {
  if (type_ != Type::kNumber) ThrowType("a number");
  return number_;
}
int JsonValue::AsInt() const {
  if (type_ != Type::kNumber) ThrowType("an integer");
  if (number_ != std::floor(number_) || number_ < std::numeric_limits<int>::min() ||
      number_ > std::numeric_limits<int>::max())
    throw common::InputError(Where() + ": expected an integer, got " + common::FormatDouble(number_));
  return static_cast<int>(number_);
}
const std::string& JsonValue::AsString() const {
  if (type_ != Type::kString) ThrowType("a string");
  return string_;
}
const JsonValue::Array& JsonValue::AsArray() const {
  if (type_ != Type::kArray) ThrowType("an array");
  return array_;
}
JsonValue::Array& JsonValue::AsArray() {
  if (type_ != Type::kArray) ThrowType("an array");
  return array_;
}
const JsonValue::Object& JsonValue::AsObject() const {
  if (type_ != Type::kObject) ThrowType("an object");
  return object_;
}
JsonValue::Object& JsonValue::AsObject() {
  if (type_ != Type::kObject) ThrowType("an object");
  return object_;
}

std::vector<double> JsonValue::AsDoubleList(std::optional<int> size) const {
  const std::string expected =
      size ? "an array of " + std::to_string(*size) + " numbers" : std::string("an array of numbers");
  if (type_ != Type::kArray) ThrowType(expected.c_str());
  if (size && static_cast<int>(array_.size()) != *size)
    throw common::InputError(Where() + ": expected " + expected + ", got " +
                     std::to_string(array_.size()) + " entries");
  std::vector<double> out;
  for (const JsonValue& v : array_) out.push_back(v.AsDouble());
  return out;
}

Eigen::VectorXd JsonValue::AsVector(std::optional<int> size) const {
  const std::vector<double> v = AsDoubleList(size);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<std::string> JsonValue::AsStringList(std::optional<int> size) const {
  const std::string expected =
      size ? "an array of " + std::to_string(*size) + " strings" : std::string("an array of strings");
  if (type_ != Type::kArray) ThrowType(expected.c_str());
  if (size && static_cast<int>(array_.size()) != *size)
    throw common::InputError(Where() + ": expected " + expected + ", got " +
                     std::to_string(array_.size()) + " entries");
  std::vector<std::string> out;
  for (const JsonValue& v : array_) out.push_back(v.AsString());
  return out;
}

Eigen::MatrixXd JsonValue::AsMatrix(int rows, int cols) const {
  const std::string dims = rows >= 0 && cols >= 0
                               ? "a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix"
                               : std::string("a matrix");
  const std::string expected = dims + " (an array of rows, each an array of numbers)";
  if (type_ != Type::kArray) ThrowType(expected.c_str());
  const int num_rows = static_cast<int>(array_.size());
  if (rows >= 0 && num_rows != rows)
    throw common::InputError(Where() + ": expected " + expected + ", got " + std::to_string(num_rows) +
                     " rows");
  int num_cols = cols;
  for (int i = 0; i < num_rows; ++i) {
    const JsonValue& row = array_[static_cast<std::size_t>(i)];
    if (row.type_ != Type::kArray)
      throw common::InputError(row.Where() + ": expected row " + std::to_string(i + 1) + " of " + dims +
                       " to be an array of numbers, got " + TypeName(row.type_));
    const int n = static_cast<int>(row.array_.size());
    if (num_cols < 0) num_cols = n;
    if (n != num_cols)
      throw common::InputError(row.Where() + ": expected row " + std::to_string(i + 1) + " of " + dims +
                       " to have " + std::to_string(num_cols) + " entries, got " +
                       std::to_string(n));
  }
  Eigen::MatrixXd m(num_rows, std::max(num_cols, 0));
  for (int i = 0; i < num_rows; ++i)
    for (int j = 0; j < num_cols; ++j)
      m(i, j) = array_[static_cast<std::size_t>(i)].array_[static_cast<std::size_t>(j)].AsDouble();
  return m;
}

const JsonValue* JsonValue::Find(std::string_view key) const {
  if (type_ != Type::kObject) return nullptr;
  for (const JsonMember& m : object_)
    if (m.key == key) return &m.value;
  return nullptr;
}

bool JsonValue::Has(std::string_view key) const { return Find(key) != nullptr; }

const JsonValue& JsonValue::At(std::string_view key) const {
  if (type_ != Type::kObject)
    ThrowType(("an object with member \"" + std::string(key) + "\"").c_str());
  if (const JsonValue* v = Find(key)) return *v;
  std::vector<std::string> names;
  for (const JsonMember& m : object_) names.push_back(m.key);
  std::string hint = common::DidYouMean(key, names, "\"", "\"");
  throw common::InputError(Where() + ": object has no member \"" + std::string(key) + "\"" + hint);
}

JsonValue& JsonValue::Set(std::string key, JsonValue value) {
  if (type_ != Type::kObject) throw std::logic_error("JsonValue::Set on a non-object");
  for (JsonMember& m : object_) {
    if (m.key == key) {
      m.value = std::move(value);
      return m.value;
    }
  }
  object_.push_back({std::move(key), std::move(value)});
  return object_.back().value;
}

std::size_t JsonValue::size() const {
  if (type_ == Type::kArray) return array_.size();
  if (type_ == Type::kObject) return object_.size();
  return 0;
}

const JsonValue& JsonValue::At(std::size_t index) const {
  if (type_ != Type::kArray) ThrowType("an array");
  if (index >= array_.size())
    throw common::InputError(Where() + ": expected an array of at least " + std::to_string(index + 1) +
                     " entries, got " + std::to_string(array_.size()));
  return array_[index];
}

void JsonValue::PushBack(JsonValue value) {
  if (type_ != Type::kArray) throw std::logic_error("JsonValue::PushBack on a non-array");
  array_.push_back(std::move(value));
}

bool JsonValue::operator==(const JsonValue& other) const {
  if (type_ != other.type_) return false;
  switch (type_) {
    case Type::kNull: return true;
    case Type::kBool: return bool_ == other.bool_;
    case Type::kNumber: return number_ == other.number_;
    case Type::kString: return string_ == other.string_;
    case Type::kArray: return array_ == other.array_;
    case Type::kObject: return object_ == other.object_;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
JsonValue ParseJson(std::string_view text, const std::string& source_name) {
  return JsonParser(text, source_name).Run();
}

JsonValue ReadJsonFile(const std::string& path) { return ParseJson(common::ReadTextFile(path), path); }

namespace {

void WriteString(std::string& out, const std::string& s) {
  out += '"';
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

bool IsScalar(const JsonValue& v) { return !v.is_array() && !v.is_object(); }

void Write(std::string& out, const JsonValue& v, int indent, int level, const std::string& path) {
  const auto newline = [&](int lvl) {
    if (indent > 0) {
      out += '\n';
      out.append(static_cast<std::size_t>(indent * lvl), ' ');
    }
  };
  switch (v.type()) {
    case JsonValue::Type::kNull: out += "null"; return;
    case JsonValue::Type::kBool: out += v.AsBool() ? "true" : "false"; return;
    case JsonValue::Type::kNumber:
      if (!std::isfinite(v.AsDouble()))
        throw std::invalid_argument("WriteJson: non-finite number " + common::FormatDouble(v.AsDouble()) +
                                    " at " + path + "; JSON has no NaN or Infinity");
      out += common::FormatDouble(v.AsDouble());
      return;
    case JsonValue::Type::kString: WriteString(out, v.AsString()); return;
    case JsonValue::Type::kArray: {
      const auto& a = v.AsArray();
      if (a.empty()) {
        out += "[]";
        return;
      }
      const bool one_line = indent <= 0 || std::all_of(a.begin(), a.end(), IsScalar);
      out += '[';
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (i > 0) out += one_line && indent > 0 ? ", " : ",";
        if (!one_line) newline(level + 1);
        Write(out, a[i], indent, level + 1, path + "[" + std::to_string(i) + "]");
      }
      if (!one_line) newline(level);
      out += ']';
      return;
    }
    case JsonValue::Type::kObject: {
      const auto& o = v.AsObject();
      if (o.empty()) {
        out += "{}";
        return;
      }
      out += '{';
      for (std::size_t i = 0; i < o.size(); ++i) {
        if (i > 0) out += ',';
        newline(level + 1);
        WriteString(out, o[i].key);
        out += indent > 0 ? ": " : ":";
        Write(out, o[i].value, indent, level + 1, path + "." + o[i].key);
      }
      newline(level);
      out += '}';
      return;
    }
  }
}

}  // namespace

std::string WriteJson(const JsonValue& value, int indent) {
  std::string out;
  Write(out, value, indent, 0, "$");
  return out;
}

void WriteJsonFileAtomically(const std::string& path, const JsonValue& value, int indent) {
  common::WriteFileAtomically(path, WriteJson(value, indent) + "\n");
}

}  // namespace hfm::io
