// Internal helpers for the project's JSON files (the linear-model file, hfm/linear, and the
// LQR result file, hfm/control/lqr_file): nlohmann::json underneath, with the project's rules
// on top. Not part of libhfm's API: nlohmann_json is a private dependency of hfm, only hfm's
// own .cc files include this header, and no other hfm header includes it (it is installed
// with the others and compiles on its own where nlohmann_json is installed).
//
// Rules shared by every reader:
//  - syntax errors: common::InputError "<source>: line L, column C: <nlohmann's reason>"
//    (L and C from nlohmann's parse_error byte position; C counts bytes from 1);
//  - duplicate keys in one object are errors (nlohmann would keep the last silently);
//  - unknown keys are errors, with "did you mean" and the list of allowed keys;
//  - missing keys, wrong types and wrong sizes ("expected 12 x 12 (states x states), got 11
//    rows") are errors naming the source and the key; a number that overflows a double
//    ("1e999") is an error naming the source and the number (nlohmann gives no position).
// Writers: numbers are written by nlohmann (shortest text that reads back as the same double),
// objects keep their insertion order (ordered_json); Dump() only arranges the lines.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hfm/core/vector_layout.h"

namespace hfm::linear::json_support {

using Json = nlohmann::ordered_json;

/// Parses one JSON text; errors as described above. `source` names it in messages (a path).
Json Parse(const std::string& text, const std::string& source);

/// Text of `value`, indented by 2; arrays of scalars (vectors, matrix rows) and objects of
/// scalars below the top level ({"name": "u", "unit": "m/s"}) on one line; ends with a newline.
std::string Dump(const Json& value);

/// Reads JSON values with `source` (the file name) in every error message.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  [[noreturn]] void Fail(const std::string& message) const;

  /// `obj` must be an object whose keys are all in `allowed`; `what` names it in messages
  /// ("the linear model", "\"trim\"").
  void CheckKeys(const Json& obj, const std::vector<std::string>& allowed,
                 const std::string& what) const;
  /// "format" == `format` and "version" == `version`.
  void CheckFormat(const Json& root, const std::string& format, int version) const;

  const Json& Member(const Json& obj, const std::string& key, const std::string& what) const;
  std::string String(const Json& obj, const std::string& key, const std::string& what) const;
  /// A finite number; `name` says where it is ("\"A\" row 2, column 3").
  double Number(const Json& value, const std::string& name) const;
  double Number(const Json& obj, const std::string& key, const std::string& what) const;
  /// An array of `size` finite numbers ("\"controls\" has 2 entries, expected 1 (one per
  /// control)").
  /// `what` names `obj` if the key is missing.
  Eigen::VectorXd Vector(const Json& obj, const std::string& key, int size, const std::string& per,
                         const std::string& what = "the file") const;
  /// An array of `rows` rows of `cols` finite numbers; [] is accepted when rows or cols is 0.
  /// `shape` names rows and columns: "\"A\": expected 12 x 12 (states x states), got 11 rows".
  Eigen::MatrixXd Matrix(const Json& obj, const std::string& key, int rows, int cols,
                         const std::string& shape) const;
  /// [{"name": ..., "unit": ..., "description": ... (optional)}, ...], names non-empty and
  /// unique.
  VectorLayout Layout(const Json& obj, const std::string& key) const;

 private:
  std::string source_;
};

/// [x0, x1, ...]; std::invalid_argument on a non-finite entry (JSON has no NaN/inf).
Json VectorJson(const Eigen::VectorXd& v, const std::string& name);
/// [[row 0], [row 1], ...] ([] for a matrix with no rows); non-finite entries as above.
Json MatrixJson(const Eigen::MatrixXd& m, const std::string& name);
/// [{"name", "unit"[, "description"]}, ...]
Json LayoutJson(const VectorLayout& layout);

}  // namespace hfm::linear::json_support
