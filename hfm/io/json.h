// A small JSON value type with a strict RFC 8259 parser and a writer whose numbers round-trip
// exactly. For linear-model files and other data exchanged with MATLAB and Python.
//
//   const JsonValue model = ReadJsonFile("linear_model.json");
//   const Eigen::MatrixXd A = model.At("A").AsMatrix(n, n);
//   ...
//   JsonValue out = JsonValue::MakeObject();
//   out.Set("A", JsonValue::FromMatrix(A));
//   WriteJsonFileAtomically("linear_model.json", out);
//
// Parse errors are common::InputError "source:line:column: <what was expected>"; columns count
// characters (UTF-8 code points) from 1. Values read from a file remember where they were, so
// the typed accessors (AsDouble, At, AsMatrix, ...) report "model.json:3:7: expected a number,
// got a string". Objects keep their members in file order; duplicate names are rejected.
// NaN and Infinity are not JSON: the parser rejects them, the writer throws on them.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "common/error.h"

namespace hfm::io {

struct JsonMember;

class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  using Array = std::vector<JsonValue>;
  using Object = std::vector<JsonMember>;

  JsonValue() = default;  ///< null
  JsonValue(std::nullptr_t) {}
  JsonValue(bool value);
  JsonValue(double value);
  /// Any integer type (not bool), stored as a double.
  template <typename T>
    requires std::is_integral_v<T> && (!std::is_same_v<T, bool>)
  JsonValue(T value) : type_(Type::kNumber), number_(static_cast<double>(value)) {}
  JsonValue(const char* value);
  JsonValue(std::string value);
  JsonValue(Array value);
  JsonValue(Object value);
  static JsonValue MakeArray();
  static JsonValue MakeObject();
  /// [x0, x1, ...]
  static JsonValue FromVector(const Eigen::VectorXd& v);
  static JsonValue FromVector(const std::vector<double>& v);
  /// [[row 0], [row 1], ...]
  static JsonValue FromMatrix(const Eigen::MatrixXd& m);
  static JsonValue FromStrings(const std::vector<std::string>& v);

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_bool() const { return type_ == Type::kBool; }
  bool is_number() const { return type_ == Type::kNumber; }
  bool is_string() const { return type_ == Type::kString; }
  bool is_array() const { return type_ == Type::kArray; }
  bool is_object() const { return type_ == Type::kObject; }

  // Typed access; a wrong type throws common::InputError naming the location and both types.
  bool AsBool() const;
  double AsDouble() const;
  /// A number with an integral value that fits an int.
  int AsInt() const;
  const std::string& AsString() const;
  const Array& AsArray() const;
  Array& AsArray();
  const Object& AsObject() const;
  Object& AsObject();
  /// An array of numbers, of exactly `size` entries if given.
  Eigen::VectorXd AsVector(std::optional<int> size = std::nullopt) const;
  std::vector<double> AsDoubleList(std::optional<int> size = std::nullopt) const;
  std::vector<std::string> AsStringList(std::optional<int> size = std::nullopt) const;
  /// An array of rows, each an array of numbers; -1 accepts any size. [] is 0x0 (or 0 x cols).
  Eigen::MatrixXd AsMatrix(int rows = -1, int cols = -1) const;

  // Objects.
  bool Has(std::string_view key) const;  ///< False for non-objects.
  /// The member `key`; common::InputError (with "did you mean") if absent or not an object.
  const JsonValue& At(std::string_view key) const;
  /// The member `key`, or nullptr.
  const JsonValue* Find(std::string_view key) const;
  /// Adds or replaces member `key` (keeps its position when replacing). Requires an object.
  JsonValue& Set(std::string key, JsonValue value);

  // Arrays (size() is also the number of members of an object; 0 for scalars).
  std::size_t size() const;
  const JsonValue& At(std::size_t index) const;
  void PushBack(JsonValue value);  ///< Requires an array.

  /// "source:line:column" of a parsed value; "<json>" for values built in code.
  std::string Where() const;
  /// Deep equality of type and content (locations are ignored).
  bool operator==(const JsonValue& other) const;

 private:
  friend class JsonParser;
  [[noreturn]] void ThrowType(const char* expected) const;

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  Array array_;
  Object object_;
  std::shared_ptr<const std::string> source_;
  int line_ = 0;
  int column_ = 0;
};

struct JsonMember {
  std::string key;
  JsonValue value;
  bool operator==(const JsonMember& other) const = default;
};

/// Parses one JSON text (RFC 8259; a UTF-8 byte-order mark is skipped).
JsonValue ParseJson(std::string_view text, const std::string& source_name = "<json>");
/// Reads and parses a file; errors are "path:line:column: ...".
JsonValue ReadJsonFile(const std::string& path);

/// JSON text. indent > 0: pretty-printed with that many spaces per level, arrays of scalars on
/// one line; indent == 0: compact. Numbers use the shortest text that reads back as the same
/// double (never more than max_digits10 = 17 significant digits). Throws
/// std::invalid_argument on a non-finite number, naming its path (e.g. "$.A[2][0]").
std::string WriteJson(const JsonValue& value, int indent = 2);
/// WriteJson + common::WriteFileAtomically, with a final newline.
void WriteJsonFileAtomically(const std::string& path, const JsonValue& value, int indent = 2);

}  // namespace hfm::io
