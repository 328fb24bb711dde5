#include "hfm/io/json.h"

#include <unistd.h>

#include <catch2/catch.hpp>

#include "support/error_of.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

using common::InputError;
using hfm::io::JsonValue;
using hfm::io::ParseJson;
using hfm::io::WriteJson;
using Catch::Matchers::Contains;

namespace {

using hfm::testing::ErrorOf;

std::string ParseError(const std::string& text) {
  return ErrorOf([&] { ParseJson(text, "m.json"); });
}

}  // namespace

TEST_CASE("json: doubles round-trip exactly through text", "[json]") {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                -0.0,
                                5e-324,
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                123456789012345678.0,
                                9.4488};
  while (values.size() < 2000) {
    const std::uint64_t b = bits(rng);
    double x;
    std::memcpy(&x, &b, sizeof(x));
    if (std::isfinite(x)) values.push_back(x);
  }
  const JsonValue array = JsonValue::FromVector(values);
  for (int indent : {0, 2}) {
    const JsonValue back = ParseJson(WriteJson(array, indent));
    REQUIRE(back.size() == values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double y = back.At(i).AsDouble();
      REQUIRE(std::memcmp(&y, &values[i], sizeof(y)) == 0);  // bit-exact, sign of zero too
    }
  }
  CHECK(WriteJson(JsonValue(0.1)) == "0.1");
  CHECK(WriteJson(JsonValue(3)) == "3");
  CHECK(WriteJson(JsonValue(std::size_t{42})) == "42");
  CHECK(WriteJson(JsonValue(true)) == "true");
  CHECK(WriteJson(JsonValue("s")) == "\"s\"");
}

TEST_CASE("json: nested structures parse, keep member order and write back equal", "[json]") {
  const std::string text = R"({
  "name": "sea_king_hover",
  "states": ["u_mps", "w_mps", "q_rad_per_s"],
  "A": [[-0.02, 0.01, 0.5], [0.1, -0.3, 0.0], [1e-3, 2E+2, -4.5e-7]],
  "meta": {"trimmed": true, "notes": null, "empty_obj": {}, "empty_arr": []}
})";
  const JsonValue v = ParseJson(text, "lin.json");
  CHECK(v.At("name").AsString() == "sea_king_hover");
  CHECK(v.At("states").AsStringList(3)[2] == "q_rad_per_s");
  const Eigen::MatrixXd A = v.At("A").AsMatrix(3, 3);
  CHECK(A(2, 1) == 200.0);
  CHECK(A(2, 2) == -4.5e-7);
  CHECK(v.At("meta").At("trimmed").AsBool());
  CHECK(v.At("meta").At("notes").is_null());
  CHECK(v.AsObject()[2].key == "A");
  for (int indent : {0, 2, 4}) CHECK(ParseJson(WriteJson(v, indent)) == v);
  CHECK(WriteJson(ParseJson(R"({"a":[1,2],"b":{"c":[[1],[2]]}})"), 2) ==
        "{\n  \"a\": [1, 2],\n  \"b\": {\n    \"c\": [\n      [1],\n      [2]\n    ]\n  }\n}");
  CHECK(WriteJson(ParseJson(R"({"a":[1,2],"b":{}})"), 0) == R"({"a":[1,2],"b":{}})");

  JsonValue built = JsonValue::MakeObject();
  built.Set("K", JsonValue::FromMatrix(Eigen::Matrix2d::Identity()));
  built.Set("x", 1.5);
  built.Set("x", 2.5);  // replaces
  CHECK(built.size() == 2);
  CHECK(ParseJson(WriteJson(built)).At("x").AsDouble() == 2.5);
  CHECK(ParseJson(WriteJson(built)).At("K").AsMatrix() == Eigen::Matrix2d::Identity());
}

TEST_CASE("json: strings, escapes and \\u escapes to UTF-8", "[json]") {
  CHECK(ParseJson(R"("a\"b\\c\/d\b\f\n\r\t")").AsString() == "a\"b\\c/d\b\f\n\r\t");
  CHECK(ParseJson(R"("\u0041\u00e9\u20AC")").AsString() == "A\xC3\xA9\xE2\x82\xAC");  // A é €
  CHECK(ParseJson(R"("\ud83d\ude00")").AsString() == "\xF0\x9F\x98\x80");            // U+1F600
  CHECK(ParseJson("\"\xC3\xA9t\xC3\xA9\"").AsString() == "\xC3\xA9t\xC3\xA9");
  const std::string tricky = std::string("quote\" back\\ nl\n tab\t ctl\x01 \xE2\x82\xAC");
  CHECK(ParseJson(WriteJson(JsonValue(tricky))).AsString() == tricky);
  CHECK(WriteJson(JsonValue(std::string("\x01"))) == "\"\\u0001\"");
}

TEST_CASE("json: malformed input is reported with line:column and what was expected",
          "[json]") {
  CHECK(ParseError("{\"a\": 1,\n \"b\" 2}") ==
        "m.json:2:6: expected ':' after member name \"b\", got '2'");
  CHECK(ParseError("[1, 2,]") == "m.json:1:7: expected a value after ','; JSON allows no "
                                 "trailing comma");
  CHECK(ParseError("{\"a\": 1,}") ==
        "m.json:1:9: expected a member name (a string) after ','; JSON allows no trailing comma");
  CHECK(ParseError("[1 2]") == "m.json:1:4: expected ',' or ']' after an array element, got '2'");
  CHECK(ParseError("{\"a\": 1 \"b\": 2}") ==
        "m.json:1:9: expected ',' or '}' after an object member, got '\"'");
  CHECK(ParseError("") == "m.json:1:1: expected a JSON value (object, array, string, number, "
                          "true, false or null), got end of input");
  CHECK(ParseError("[1,\n  NaN]") == "m.json:2:3: 'NaN' is not valid JSON: JSON has no NaN or "
                                     "Infinity; write null or a finite number");
  CHECK(ParseError("[tru]") == "m.json:1:2: invalid literal 'tru'; expected true, false or null");
  CHECK(ParseError("01") == "m.json:1:2: invalid number: leading zeros are not allowed in JSON");
  CHECK(ParseError("1.") == "m.json:1:3: invalid number: expected a digit after '.', got end "
                            "of input");
  CHECK(ParseError("-x") == "m.json:1:2: invalid number: expected a digit after '-', got 'x'");
  CHECK(ParseError("1e") == "m.json:1:3: invalid number: expected a digit in the exponent, got "
                            "end of input");
  CHECK(ParseError("[1e400]") == "m.json:1:2: number 1e400 is out of the range of a double");
  CHECK(ParseError("+1") == "m.json:1:1: expected a JSON value (object, array, string, number, "
                            "true, false or null), got '+'");
  CHECK(ParseError("{\"a\": 1, \"a\": 2}") ==
        "m.json:1:10: duplicate object member \"a\" (first at 1:2)");
  CHECK(ParseError("\"abc") == "m.json:1:1: unterminated string; add the closing '\"'");
  CHECK(ParseError("\"a\tb\"") == "m.json:1:3: control character U+0009 in string; control "
                                  "characters must be escaped (e.g. \\t, \\u0001)");
  CHECK(ParseError(R"("\x")") == "m.json:1:2: invalid escape '\\x' in string; valid: \\\" \\\\ "
                                 "\\/ \\b \\f \\n \\r \\t \\uXXXX");
  CHECK(ParseError(R"("\u12G4")") == "m.json:1:2: invalid \\u escape: expected 4 hex digits");
  CHECK(ParseError(R"("\udc00")") == "m.json:1:2: invalid \\u escape: lone low surrogate");
  CHECK_THAT(ParseError(R"("\ud800x")"), Contains("m.json:1:2: invalid \\u escape: high "
                                                  "surrogate"));
  CHECK(ParseError("\"\xC3\"") == "m.json:1:2: invalid UTF-8 sequence in string");
  CHECK(ParseError("{} x") == "m.json:1:4: unexpected 'x' after the JSON value; expected end "
                              "of input");
  CHECK(ParseError("\"\xC3\xA9\" x") == "m.json:1:5: unexpected 'x' after the JSON value; "
                                        "expected end of input");  // columns count characters
  CHECK(ParseError(std::string(600, '[')) ==
        "m.json:1:514: arrays/objects nested deeper than 512");
  CHECK_NOTHROW(ParseJson("\xEF\xBB\xBF{}"));  // UTF-8 byte-order mark
}

TEST_CASE("json: typed accessors report the location and the types", "[json]") {
  const JsonValue v = ParseJson("{\n  \"A\": [[1, 2], [3]],\n  \"n\": \"x\",\n  \"k\": 2.5\n}",
                                "lin.json");
  CHECK(ErrorOf([&] { v.At("n").AsDouble(); }) == "lin.json:3:8: expected a number, got a string");
  CHECK(ErrorOf([&] { v.At("k").AsInt(); }) == "lin.json:4:8: expected an integer, got 2.5");
  CHECK(ErrorOf([&] { v.At("B"); }) == "lin.json:1:1: object has no member \"B\"");
  CHECK(ErrorOf([&] { v.At("kk"); }) ==
        "lin.json:1:1: object has no member \"kk\"; did you mean \"k\"?");
  CHECK(ErrorOf([&] { v.At("A").AsMatrix(); }) ==
        "lin.json:2:17: expected row 2 of a matrix to have 2 entries, got 1");
  CHECK(ErrorOf([&] { v.At("A").AsMatrix(3, 2); }) ==
        "lin.json:2:8: expected a 3x2 matrix (an array of rows, each an array of numbers), got "
        "2 rows");
  CHECK_THROWS_AS(WriteJson(JsonValue::FromVector(std::vector<double>{
                      1.0, std::numeric_limits<double>::infinity()})),
                  std::invalid_argument);
}

TEST_CASE("json: atomic file write and read back", "[json]") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hfm_io_json_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "model.json").string();
  JsonValue v = JsonValue::MakeObject();
  v.Set("B", JsonValue::FromMatrix((Eigen::Matrix2d() << 0.1, 0.2, 0.3, 1.0 / 3.0).finished()));
  hfm::io::WriteJsonFileAtomically(path, v);
  CHECK(hfm::io::ReadJsonFile(path) == v);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) ++files, (void)entry;
  CHECK(files == 1);  // no temporary left behind
  CHECK_THAT(ErrorOf([&] { hfm::io::ReadJsonFile((dir / "nope.json").string()); }),
             Contains("nope.json"));
  std::filesystem::remove_all(dir);
}
